#ifndef ISUBD_TOPOLOGY_PARALLEL_H
#define ISUBD_TOPOLOGY_PARALLEL_H

#include <exception>

namespace isubd {
namespace topology {

/// Loops over fewer items than this run on the calling thread (`#pragma omp parallel
/// if (...)`): a team's fork and barrier cost more than such a loop, and on a loaded machine
/// each barrier waits for the other threads' time slices. Measured on this 2-core VM while
/// another build ran: `isubd refine assets/cube.obj --levels 4` took 97 ms (median of 15,
/// 24-374) with a team for every loop, 26 ms (11-50) with OMP_WAIT_POLICY=passive.
constexpr int kMinParallelItems = 2048;

/// The first exception any thread of a parallel region threw: an exception must not leave
/// an OpenMP region, so each thread keeps it (Keep, in its catch block) and the caller
/// rethrows it once the region is done.
class FirstException {
public:
    /// Keeps std::current_exception() unless one is kept already (thread-safe).
    void Keep() noexcept;
    /// Rethrows the kept exception, if any.
    void Rethrow() const {
        if (_error) {
            std::rethrow_exception(_error);
        }
    }

private:
    std::exception_ptr _error;
};

} // namespace topology
} // namespace isubd

#endif // ISUBD_TOPOLOGY_PARALLEL_H
