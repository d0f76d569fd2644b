#include "isubd/stencils/lagrangeFourPointBlend.h"

#include "isubd/topology/quadRefinement.h"
#include "isubd/topology/quadTopology.h"

#include <algorithm>

namespace isubd {
namespace stencils {
namespace internal {
namespace quad {

namespace {

// The part of a sharpness that blends a level: s if 0 < s < 1, else 0.
float Fractional(float s) {
    return s > 0.0f && s < 1.0f ? s : 0.0f;
}

} // namespace

Blend MakeBlend(const topology::QuadRefinement& refinement) {
    const topology::QuadTopology& mesh = refinement.GetParent();
    Blend blend;
    std::vector<float> vertex(mesh.GetNumVertices());
    for (int v = 0; v < mesh.GetNumVertices(); ++v) {
        vertex[v] = Fractional(mesh.GetVertexSharpness(v));
    }
    for (int e = 0; e < mesh.GetNumEdges(); ++e) {
        const float s = Fractional(mesh.GetEdgeSharpness(e));
        for (int v : mesh.GetEdgeVertices(e)) {
            vertex[v] = std::max(vertex[v], s);
        }
    }
    blend.edge.resize(mesh.GetNumEdges());
    blend.slot.assign(mesh.GetNumEdges(), -1);
    for (int e = 0; e < mesh.GetNumEdges(); ++e) {
        const auto ev = mesh.GetEdgeVertices(e);
        blend.edge[e] = std::max(vertex[ev[0]], vertex[ev[1]]);
        if (blend.edge[e] > 0.0f) {
            blend.slot[e] = blend.numSlots;
            blend.numSlots += refinement.GetArity(mesh.GetEdgeDirection(e)) - 1;
        }
    }
    blend.face.resize(mesh.GetNumFaces());
    for (int f = 0; f < mesh.GetNumFaces(); ++f) {
        float s = 0.0f;
        for (int k = 0; k < 4; ++k) {
            s = std::max(s, Fractional(mesh.GetEdgeSharpness(mesh.GetFaceEdges(f)[k])));
        }
        blend.face[f] = s;
    }
    return blend;
}

} // namespace quad
} // namespace internal
} // namespace stencils
} // namespace isubd
