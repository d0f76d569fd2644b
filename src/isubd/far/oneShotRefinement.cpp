#include "isubd/far/oneShotRefinement.h"

#include "isubd/far/levelCounts.h"
#include "isubd/far/primvarRefiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/stencils/scheme.h"

#include <algorithm>
#include <stdexcept>

namespace isubd {
namespace far {

std::uint64_t EstimateOneShotMemory(const Refiner& refiner, int maxLevel) {
    using internal::Counts;
    const stencils::Scheme& scheme = refiner.GetScheme();
    const topology::QuadTopology& level0 = internal::RefinerAccess::GetLevel(refiner, 0);
    const double n = scheme.GetArity(0), m = scheme.GetArity(1);
    const double pointBytes = sizeof(stencils::Point3d);
    Counts c = internal::CountLevel0(level0);
    // Level 0 is held until level 1's positions exist: it is part of the first peak.
    double peak = 0;
    for (int level = 1; level <= maxLevel; ++level) {
        const Counts next = internal::CountChild(c, n, m);
        // The last level gets its faces only (after its positions, in what the level
        // before it frees; counted on top, to be safe).
        const double child =
            level == maxLevel ? next.faces * 4 * sizeof(int) : internal::TopologyBytes(next);
        peak = std::max(peak, internal::TopologyBytes(c) + child +
                                  (c.vertices + next.vertices) * pointBytes);
        c = next;
    }
    // After the last level: its faces and positions, and the copy of both the writer gets.
    const double output =
        c.faces * (8 * sizeof(int) + 4 * sizeof(int)) + 2 * c.vertices * pointBytes;
    return internal::SaturateBytes(std::max(peak, output));
}

void CheckOneShotMemory(const Refiner& refiner, const OneShotOptions& o) {
    internal::CheckLevelLimit(refiner.GetScheme(), o.maxLevel);
    internal::CheckEstimate(refiner.GetScheme(), internal::RefinerAccess::GetLevel(refiner, 0),
                            o.maxLevel, EstimateOneShotMemory(refiner, o.maxLevel), o.memoryLimit);
}

std::vector<stencils::Point3d> RefineOneShot(Refiner& refiner,
                                             const std::vector<stencils::Point3d>& control,
                                             const OneShotOptions& o) {
    if (refiner.GetMaxLevel() != 0) {
        throw std::invalid_argument("one-shot refinement needs an unrefined refiner");
    }
    if (static_cast<int>(control.size()) != refiner.GetNumControlVertices()) {
        throw std::invalid_argument(std::to_string(control.size()) + " control points for " +
                                    std::to_string(refiner.GetNumControlVertices()) +
                                    " control vertices");
    }
    CheckOneShotMemory(refiner, o);
    const PrimvarRefiner primvar(refiner);
    std::vector<stencils::Point3d> points(refiner.GetLevel(0).GetNumVertices());
    primvar.InterpolateControl(control.data(), points.data());
    internal::RefinerAccess::ReleaseControlRows(refiner);
    for (int level = 1; level <= o.maxLevel; ++level) {
        if (o.progress) {
            o.progress(level, o.maxLevel);
        }
        // In full but for the last level, whose faces come after its positions, once the
        // level before it needs no more than its faces: completing a level later would
        // need the level before it, which is released.
        const bool deferFaces = level == o.maxLevel && !o.fullTopologyInLastLevel;
        if (deferFaces) {
            internal::RefinerAccess::RefineUniformDeferringLastFaces(refiner, level);
        } else {
            refiner.RefineUniform(level, true);
        }
        std::vector<stencils::Point3d> next(refiner.GetLevel(level).GetNumVertices());
        primvar.Interpolate(level, points.data(), next.data());
        points = std::move(next);
        if (deferFaces) {
            internal::RefinerAccess::FinishLastLevel(refiner);
        } else {
            internal::RefinerAccess::ReleaseLevel(refiner, level - 1);
        }
    }
    return points;
}

} // namespace far
} // namespace isubd
