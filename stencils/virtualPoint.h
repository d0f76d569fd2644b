#ifndef ISUBD_STENCILS_VIRTUAL_POINT_H
#define ISUBD_STENCILS_VIRTUAL_POINT_H

// Kobbelt's points behind a vertex (docs/kobbelt.md sections 2 and 3), over any ring
// accessors: written once for the quad levels (lagrangeFourPointBehind.cpp) and the split of other
// polygons (polygonSplit.cpp). Internal: not part of the API.

#include "isubd/stencils/terms.h"

#include <vector>

namespace isubd {
namespace stencils {
namespace internal {

/// The virtual point behind an interior vertex of valence n != 4, opposite q_k:
///   v_k = (4/n) sum q_i - (q_{k-1} + q_k + q_{k+1})
///         + c [(r_{k-2} + r_{k-1} + r_k + r_{k+1}) - (4/n) sum r_i],
/// q(i) the edge neighbours in cyclic order and r(i) the diagonal of the face between q(i)
/// and q(i + 1), both for any integer i (taken mod n); scaled by `scale` into `out`.
template <class Q, class R>
void AddVirtualPoint(int n, int k, double c, double scale, Q q, R r, Terms& out) {
    const double mean = 4.0 / n;
    // Sized once and written in place: a growing emplace_back per term cost more than the
    // terms (2 n + 7 of them, the same order).
    const std::size_t first = out.size();
    out.resize(first + 2 * static_cast<std::size_t>(n) + 7);
    std::pair<int, double>* t = out.data() + first;
    for (int i = 0; i < n; ++i) {
        *t++ = {q(i), scale * mean};
        *t++ = {r(i), -scale * c * mean};
    }
    for (int d = -1; d <= 1; ++d) {
        *t++ = {q(k + d), -scale};
    }
    for (int d = -2; d <= 1; ++d) {
        *t++ = {r(k + d), scale * c};
    }
}

/// 2p - m, m the mean of `neighbours` (p's neighbours across the interior edges of its
/// sector), scaled by `scale` into `out`.
inline void AddSectorReflection(int p, const std::vector<int>& neighbours, double scale,
                                Terms& out) {
    out.emplace_back(p, 2 * scale);
    for (int v : neighbours) {
        out.emplace_back(v, -scale / static_cast<double>(neighbours.size()));
    }
}

} // namespace internal
} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_VIRTUAL_POINT_H
