#ifndef ISUBD_FAR_LEVEL_COUNTS_H
#define ISUBD_FAR_LEVEL_COUNTS_H

// Counts of the levels of a refinement, without building them: what the memory estimates
// of the table factory and of one-shot refinement are made of. Internal (not installed).

#include "isubd/far/refiner.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/stencils/scheme.h"
#include "isubd/topology/quadTopology.h"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace isubd {
namespace far {
namespace internal {

// Counts of vertices, faces and edges of each direction class, level by level (doubles:
// deep levels overflow every integer).
struct Counts {
    double vertices, faces, edges[2];
};

// The counts of level 0.
inline Counts CountLevel0(const topology::QuadTopology& level0) {
    Counts c{static_cast<double>(level0.GetNumVertices()),
             static_cast<double>(level0.GetNumFaces()),
             {0, 0}};
    for (int e = 0; e < level0.GetNumEdges(); ++e) {
        c.edges[level0.GetEdgeDirection(e)] += 1;
    }
    return c;
}

// The counts of the level an n x m refinement makes of a level with counts `c`.
inline Counts CountChild(const Counts& c, double n, double m) {
    Counts next;
    next.vertices =
        c.vertices + c.faces * (n - 1) * (m - 1) + c.edges[0] * (n - 1) + c.edges[1] * (m - 1);
    next.faces = c.faces * n * m;
    next.edges[0] = c.edges[0] * n + c.faces * n * (m - 1);
    next.edges[1] = c.edges[1] * m + c.faces * m * (n - 1);
    return next;
}

// The bytes of a level's topology (faces, edges, adjacency, one-rings), the refinement's
// offsets and the temporaries of deriving the rings.
inline double TopologyBytes(const Counts& k) {
    return k.faces * 4 * sizeof(int) * 5 + (k.edges[0] + k.edges[1]) * 16 +
           k.vertices * sizeof(int) * 8;
}

// Whether StencilTableFactory::Create() composes the last level straight into the float
// table (which changes what the estimate counts).
inline bool IsDirect(const StencilTableFactory::Options& o) {
    return !o.generateIntermediateLevels && !o.generateDoubleTable && !o.generateControlVerts &&
           o.weightTolerance <= 0 && o.maxLevel >= 2;
}

/// Saturating conversion of a byte estimate (a double past 2^64 cast to an integer is
/// undefined).
inline std::uint64_t SaturateBytes(double bytes) {
    const double most = 1.8e19; // just below 2^64
    return bytes < most ? static_cast<std::uint64_t>(bytes) : UINT64_MAX;
}

/// The refusals of the table factory and of one-shot refinement, worded once: throws
/// std::length_error if maxLevel is more than any mesh can hold (GetDeepestLevelAllowed)...
inline void CheckLevelLimit(const stencils::Scheme& scheme, int maxLevel) {
    const int limit = GetDeepestLevelAllowed(scheme.GetArity(0), scheme.GetArity(1));
    if (maxLevel > limit) {
        throw std::length_error(std::to_string(maxLevel) + " levels of " + scheme.GetName() +
                                " are more than any mesh can hold (at most " +
                                std::to_string(limit) + ")");
    }
}

/// ... or if the estimate exceeds the limit (with both in the message).
inline void CheckEstimate(const stencils::Scheme& scheme, const topology::QuadTopology& level0,
                          int maxLevel, std::uint64_t estimate, std::uint64_t limit) {
    if (estimate > limit) {
        throw std::length_error(std::to_string(maxLevel) + " level(s) of " + scheme.GetName() +
                                " on " + std::to_string(level0.GetNumFaces()) +
                                " faces would need about " + FormatBytes(estimate) +
                                ", over the memory limit of " + FormatBytes(limit));
    }
}

} // namespace internal
} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_LEVEL_COUNTS_H
