#ifndef ISUBD_STENCILS_LAGRANGE_FOUR_POINT_BLEND_H
#define ISUBD_STENCILS_LAGRANGE_FOUR_POINT_BLEND_H

// What a LagrangeFourPoint level with fractional sharpness blends, per edge and face (its masks
// in lagrangeFourPoint.cpp answer LevelMasks::GetBlend from it). Internal: not part of the API.

#include "isubd/stencils/levelMasks.h"
#include "isubd/topology/quadRefinement.h"

#include <vector>

namespace isubd {
namespace stencils {
namespace internal {
namespace quad {

/// What a level with fractional elements blends (docs/kobbelt.md section 8): per edge
/// and face the largest fractional s among the elements its points' rules read (0 where
/// they read none, so that their two evaluations agree), and per edge the first slot of
/// its points in the two evaluations of the edge points that are blended (-1 for others).
struct Blend {
    std::vector<float> edge, face;
    std::vector<int> slot;
    int numSlots = 0;
};

/// An edge point (p, q) reads the edges at p and q and the corners p and q; a face point's
/// own rule reads its four edges. A face point with a fractional edge blends its two
/// evaluations, each from the edge points of the same evaluation; one without combines the
/// blended edge points (its rule is the same in both). Either way a level whose fractional
/// elements all have one s is (1 - s) smooth + s sharp at every point.
Blend MakeBlend(const topology::QuadRefinement& refinement);

} // namespace quad
} // namespace internal
} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_LAGRANGE_FOUR_POINT_BLEND_H
