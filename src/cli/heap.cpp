// The isubd executable's heap policy. A one-shot refinement allocates each level's arrays
// once and frees the level before last, so with glibc's defaults every large block is a
// fresh mmap whose first touch faults once per 4 KiB page, and those faults cost more than
// the refinement itself on machines where a fault is dear (docs/performance.md, "One-shot
// refinement"). So the executable
// - keeps every block on the main heap and never gives it back (freed levels are reused
//   without faults), and
// - advises the heap to transparent huge pages as it grows (Debian leaves THP to
//   `madvise`): one fault per 2 MiB where the kernel has huge pages, else nothing changes.
// Only the executable does this; a program that embeds the library keeps its allocator (and
// can get the same with mallopt and GLIBC_TUNABLES=glibc.malloc.hugetlb=1). Sanitizers
// bring their own allocator, which must stay in place.

#include "isubd/far/heapAdvice.h"

#include <malloc.h>
#include <unistd.h>

#include <atomic>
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

#ifndef ISUBD_SANITIZED

namespace {

using isubd::far::internal::AdviseHugePages;
using isubd::far::internal::AlignDown;
using isubd::far::internal::AlignUp;

// The end of the part of the heap already advised (null until configured).
std::atomic<char*> gAdvisedEnd{nullptr};

bool ConfigureHeap() {
    // No mmap'd blocks (each would be fresh memory), no trimming, growth in large steps.
    if (mallopt(M_MMAP_MAX, 0) != 1 || mallopt(M_TRIM_THRESHOLD, 1 << 30) != 1 ||
        mallopt(M_TOP_PAD, 16 << 20) != 1) {
        return false;
    }
    gAdvisedEnd.store(AlignUp(static_cast<char*>(sbrk(0))));
    return true;
}

const bool gConfigured = ConfigureHeap();

// Advises the whole huge pages the heap has grown by since the last call. sbrk(0) reads
// glibc's cached break (no system call); two threads may advise the same range, which is
// harmless.
void AdviseHeapGrowth() {
    char* from = gAdvisedEnd.load(std::memory_order_relaxed);
    if (from == nullptr) {
        return;
    }
    char* const end = AlignDown(static_cast<char*>(sbrk(0)));
    if (end > from && gAdvisedEnd.compare_exchange_strong(from, end)) {
        AdviseHugePages(from, end);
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
    if (gConfigured) {
        AdviseHeapGrowth();
    }
    return block;
}

#endif
