#ifndef ISUBD_FAR_HEAP_ADVICE_H
#define ISUBD_FAR_HEAP_ADVICE_H

// Transparent huge pages for memory about to be written in full: page faults are most of
// the cost of first touching hundreds of megabytes, and huge pages make them 512 times
// fewer. Shared by the table factory (its large arrays) and the isubd executable's heap
// (src/cli/heap.cpp). Internal (not installed).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace isubd {
namespace far {
namespace internal {

constexpr std::uintptr_t kHugePage = std::uintptr_t(1) << 21;

// The huge-page boundary at or below (above) p, by pointer arithmetic on p.
inline char* AlignDown(char* p) {
    return p - reinterpret_cast<std::uintptr_t>(p) % kHugePage;
}
inline char* AlignUp(char* p) {
    return p + (kHugePage - reinterpret_cast<std::uintptr_t>(p) % kHugePage) % kHugePage;
}

// Advises [begin, end), huge-page boundaries both, to transparent huge pages (madvise on
// Linux, where the kernel may say no; nothing elsewhere). Allocates nothing: an operator
// new may call it.
void AdviseHugePages(char* begin, char* end);

// Reserves a large array that is about to be written in full, and asks for huge pages for
// the whole ones it spans when it is at least 8 MiB. Elsewhere than Linux, and when the
// kernel says no, it is a plain reserve.
template <class T>
void ReserveLarge(std::vector<T>& v, std::size_t n) {
    v.reserve(n);
    const std::size_t bytes = v.capacity() * sizeof(T);
    if (bytes >= 4 * kHugePage) {
        char* const data = reinterpret_cast<char*>(v.data());
        char* const begin = AlignUp(data);
        char* const end = AlignDown(data + bytes);
        if (end > begin) {
            AdviseHugePages(begin, end);
        }
    }
}

// Sizes a large array that is about to be written in full (ReserveLarge, then a resize).
template <class T>
void ResizeLarge(std::vector<T>& v, std::size_t n) {
    v.clear();
    ReserveLarge(v, n);
    v.resize(n);
}

} // namespace internal
} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_HEAP_ADVICE_H
