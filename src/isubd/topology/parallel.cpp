#include "isubd/topology/parallel.h"

namespace isubd {
namespace topology {

void FirstException::Keep() noexcept {
#pragma omp critical(isubdFirstException)
    if (!_error) {
        _error = std::current_exception();
    }
}

} // namespace topology
} // namespace isubd
