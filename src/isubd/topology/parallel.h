#ifndef ISUBD_TOPOLOGY_PARALLEL_H
#define ISUBD_TOPOLOGY_PARALLEL_H

namespace isubd {
namespace topology {

/// Loops over fewer items than this run on the calling thread (`#pragma omp parallel
/// if (...)`): a team's fork and barrier cost more than such a loop, and on a loaded machine
/// each barrier waits for the other threads' time slices. Measured on this 2-core VM while
/// another build ran: `isubd refine assets/cube.obj --levels 4` took 97 ms (median of 15,
/// 24-374) with a team for every loop, 26 ms (11-50) with OMP_WAIT_POLICY=passive.
constexpr int kMinParallelItems = 2048;

} // namespace topology
} // namespace isubd

#endif // ISUBD_TOPOLOGY_PARALLEL_H
