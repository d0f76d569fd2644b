// The isubd executable's operator new: large blocks (a refined level's arrays, the output's
// positions) are advised to transparent huge pages. On machines where the kernel leaves
// THP to `madvise` (Debian's default), first touches of fresh memory fault once per 4 KiB
// page, and those faults cost more than the refinement itself (docs/performance.md,
// "One-shot refinement"). Advice only: where THP is off or the call fails, nothing changes.
// Only the executable does this; a program that embeds the library keeps its allocator.

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) ||                         \
    __has_feature(memory_sanitizer)
#define ISUBD_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ISUBD_SANITIZED 1
#endif

// Sanitizers bring their own operator new, which must stay in place.
#ifndef ISUBD_SANITIZED

namespace {

constexpr std::size_t kHugePage = std::size_t(1) << 21;
constexpr std::size_t kAdviseFrom = std::size_t(8) << 20; // a few huge pages at least

// The whole huge pages inside the block, found by pointer arithmetic on the block.
void AdviseHugePages(void* block, std::size_t size) {
    const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(block);
    const std::size_t lead = (kHugePage - start % kHugePage) % kHugePage;
    if (size <= lead) {
        return;
    }
    const std::size_t length = (size - lead) / kHugePage * kHugePage;
    if (length > 0) {
        madvise(static_cast<char*>(block) + lead, length, MADV_HUGEPAGE);
    }
}

} // namespace

// Replaces the global operator new (the sized, array and nothrow forms of libstdc++ call
// it); delete stays the library's, which frees what malloc gave.
void* operator new(std::size_t size) {
    void* block = nullptr;
    while ((block = std::malloc(size == 0 ? 1 : size)) == nullptr) {
        const std::new_handler handler = std::get_new_handler();
        if (!handler) {
            throw std::bad_alloc();
        }
        handler();
    }
    if (size >= kAdviseFrom) {
        AdviseHugePages(block, size);
    }
    return block;
}

#endif
