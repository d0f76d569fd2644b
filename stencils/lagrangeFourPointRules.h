#ifndef ISUBD_STENCILS_LAGRANGE_FOUR_POINT_RULES_H
#define ISUBD_STENCILS_LAGRANGE_FOUR_POINT_RULES_H

// What LagrangeFourPoint's copies share: the curve rules and virtual-point weights its masks read
// (lagrangeFourPoint.cpp), the derivatives and fan masks its limit tangents read
// (lagrangeFourPointTangents.cpp). Internal: not part of the API.

#include "isubd/mask/lagrangeMask.h"
#include "isubd/stencils/endMode.h"
#include "isubd/stencils/lagrangeCurve.h"
#include "isubd/stencils/lagrangeFourPoint.h"
#include "isubd/stencils/limitTangents.h"

#include <map>
#include <memory>
#include <shared_mutex>
#include <utility>
#include <vector>

namespace isubd {
namespace stencils {

struct LagrangeFourPoint::Rules {
    Rules(const mask::LagrangeMask& maskU, const mask::LagrangeMask& maskV, EndMode ends);

    // The fan masks of one fan size, derived on first use (shared by the scheme's copies).
    // Asked once per vertex from parallel loops: lookups share the lock.
    const FanMasks& GetFan(const LagrangeFourPoint& scheme, int wedges, bool closed);

    mask::LagrangeMask masks[2];
    bool sameRules;
    LagrangeCurve<double> curves[2];
    // The curves' average factorized stencil sizes per level (memory estimates).
    std::unique_ptr<StencilSizeSeries> sizes[2];
    // The limit curves' derivative at a vertex, per direction class.
    std::vector<double> derivatives[2];
    // c_s per direction class, indexed by shift (entry 0 unused).
    std::vector<double> virtualWeights[2];
    std::shared_mutex fansMutex;
    std::map<std::pair<int, bool>, FanMasks> fans;
};

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_LAGRANGE_FOUR_POINT_RULES_H
