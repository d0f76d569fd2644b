#include "isubd/far/heapAdvice.h"

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace isubd {
namespace far {
namespace internal {

void AdviseHugePages(char* begin, char* end) {
#ifdef __linux__
    madvise(begin, static_cast<std::size_t>(end - begin), MADV_HUGEPAGE);
#else
    (void)begin;
    (void)end;
#endif
}

} // namespace internal
} // namespace far
} // namespace isubd
