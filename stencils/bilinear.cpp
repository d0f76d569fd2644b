#include "isubd/stencils/bilinear.h"
#include "isubd/stencils/levelMasks.h"
#include "isubd/stencils/limitTangents.h"
#include "isubd/topology/quadRefinement.h"
#include "isubd/topology/quadTopology.h"

namespace isubd {
namespace stencils {

namespace {

// One phase, three kinds of groups over the parent's vertices: vertex v (groups 0 .. V-1),
// edge e (V + e), face f (V + E + f).
class BilinearMasks : public LevelMasks {
public:
    explicit BilinearMasks(const topology::QuadRefinement& refinement)
        : _refinement(refinement)
        , _mesh(refinement.GetParent())
        , _phases{{_mesh.GetNumVertices() + _mesh.GetNumEdges() + _mesh.GetNumFaces(), false}} {}

    const std::vector<MaskPhase>& GetPhases() const override { return _phases; }

    void Compute(MaskEvaluation, int, int group, double weight, MaskScratch*,
                 MaskRows& out) const override {
        const int numVertices = _mesh.GetNumVertices(), numEdges = _mesh.GetNumEdges();
        MaskRows::Terms& terms = out.GetTerms();
        if (group < numVertices) {
            out.BeginChild(group);
            terms.emplace_back(group, weight);
        } else if (group < numVertices + numEdges) {
            const int e = group - numVertices;
            out.BeginChild(_refinement.GetEdgeChildVertex(e, 1));
            for (int v : _mesh.GetEdgeVertices(e)) {
                terms.emplace_back(v, 0.5 * weight);
            }
        } else {
            const int f = group - numVertices - numEdges;
            out.BeginChild(_refinement.GetGridVertex(f, 1, 1));
            for (int k = 0; k < 4; ++k) {
                terms.emplace_back(_mesh.GetFaceVertices(f)[k], 0.25 * weight);
            }
        }
    }

private:
    const topology::QuadRefinement& _refinement;
    const topology::QuadTopology& _mesh;
    std::vector<MaskPhase> _phases;
};

} // namespace

std::unique_ptr<LevelMasks>
Bilinear::CreateLevelMasks(const topology::QuadRefinement& refinement) const {
    return std::make_unique<BilinearMasks>(refinement);
}

LimitTangents Bilinear::GetLimitTangents(const topology::QuadTopology& level, int vertex) const {
    constexpr double kPi = 3.14159265358979323846;
    return GetRingTangents(level, vertex, level.IsVertexBoundary(vertex) ? kPi / 2 : kPi);
}

} // namespace stencils
} // namespace isubd
