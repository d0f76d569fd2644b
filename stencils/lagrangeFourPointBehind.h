#ifndef ISUBD_STENCILS_LAGRANGE_FOUR_POINT_BEHIND_H
#define ISUBD_STENCILS_LAGRANGE_FOUR_POINT_BEHIND_H

// How LagrangeFourPoint's rules see the tags (which edges carry the curve rule, where curves
// end) and the points behind a vertex that its edge points read: shared by its masks
// (lagrangeFourPoint.cpp) and its limit tangents (lagrangeFourPointTangents.cpp). Internal: not
// part of the API.

#include "isubd/stencils/terms.h"
#include "isubd/topology/quadTopology.h"

namespace isubd {
namespace stencils {
namespace internal {
namespace quad {

/// The other end of `edge` than `vertex`.
inline int Other(const topology::QuadTopology& mesh, int edge, int vertex) {
    const auto ev = mesh.GetEdgeVertices(edge);
    return ev[0] == vertex ? ev[1] : ev[0];
}

/// How one evaluation of a level's rules sees the tags: an element is sharp at s >= 1, and
/// in the sharp evaluation of a level with fractional elements (0 < s < 1) at any s > 0
/// (docs/kobbelt.md section 8).
struct TagView {
    const topology::QuadTopology& mesh;
    bool fractionalSharp;

    bool IsSharp(int edge) const {
        const float s = mesh.GetEdgeSharpness(edge);
        return s >= 1.0f || (fractionalSharp && s > 0.0f);
    }
    bool IsCorner(int vertex) const {
        const float s = mesh.GetVertexSharpness(vertex);
        return s >= 1.0f || (fractionalSharp && s > 0.0f);
    }
};

/// Boundary and sharp edges carry the curve rule; everything else is interior.
inline bool IsCurveEdge(const TagView& tags, int edge) {
    return tags.mesh.IsEdgeBoundary(edge) || tags.IsSharp(edge);
}

inline int CountCurveEdges(const TagView& tags, int v) {
    // An interior vertex has no boundary edge: without tags it has no curve edge either,
    // and its edges need not be read (most of the vertices of a level).
    if (!tags.mesh.HasSharpEdges() && !tags.mesh.IsVertexBoundary(v)) {
        return 0;
    }
    int count = 0;
    for (int i = 0; i < tags.mesh.GetNumVertexEdges(v); ++i) {
        count += IsCurveEdge(tags, tags.mesh.GetVertexEdge(v, i));
    }
    return count;
}

/// A curve ends at a vertex with other than two curve edges, a tagged corner, and a
/// boundary vertex with a single face (docs/kobbelt.md section 3).
inline bool EndsCurve(const TagView& tags, int v) {
    const topology::QuadTopology& mesh = tags.mesh;
    return CountCurveEdges(tags, v) != 2 || tags.IsCorner(v) ||
           (mesh.IsVertexBoundary(v) && mesh.GetNumVertexFaces(v) == 1);
}

/// The point behind p on the line through q and p (q the other end of `edge`), scaled by
/// `scale` into `out`; c is the virtual point's weight for the rule that reads it.
void AddBehind(const TagView& tags, int p, int edge, double c, double scale, Terms& out);

} // namespace quad
} // namespace internal
} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_LAGRANGE_FOUR_POINT_BEHIND_H
