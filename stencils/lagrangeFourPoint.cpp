#include "isubd/stencils/lagrangeFourPoint.h"

#include "isubd/mask/derivativeMask.h"
#include "isubd/mask/lagrangeMask.h"
#include "isubd/stencils/lagrangeCurve.h"
#include "isubd/stencils/lagrangeFourPointBehind.h"
#include "isubd/stencils/lagrangeFourPointBlend.h"
#include "isubd/stencils/lagrangeFourPointRules.h"
#include "isubd/stencils/levelMasks.h"
#include "isubd/stencils/rulesCache.h"
#include "isubd/stencils/terms.h"
#include "isubd/topology/quadRefinement.h"
#include "isubd/topology/quadTopology.h"

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace isubd {
namespace stencils {

LagrangeFourPoint::Rules::Rules(const mask::LagrangeMask& maskU, const mask::LagrangeMask& maskV,
                                EndMode ends)
    : masks{maskU, maskV}
    , sameRules(maskU.GetArity() == maskV.GetArity() && maskU.GetTensions() == maskV.GetTensions())
    , curves{LagrangeCurve<double>(maskU, ends), LagrangeCurve<double>(maskV, ends)}
    , sizes{std::make_unique<StencilSizeSeries>(curves[0]),
            std::make_unique<StencilSizeSeries>(curves[1])}
    , derivatives{
          mask::GetDerivativeMaskOrDifference(maskU.GetSymbol(), maskU.GetArity()).ToDouble(),
          mask::GetDerivativeMaskOrDifference(maskV.GetSymbol(), maskV.GetArity()).ToDouble()} {
    for (int d = 0; d < 2; ++d) {
        const mask::LagrangeMask& m = masks[d];
        virtualWeights[d].assign(std::size_t(m.GetArity()), 0.0);
        for (int s = 1; s < m.GetArity(); ++s) {
            // c_s = -w_{-1}(s) / w_0(s): the choice that makes both directions' face
            // points agree around the vertex (docs/schemes.md); omega/(8 + omega) for
            // the binary 4-point rule.
            const std::vector<mask::Rational>& w = m.GetRule(s);
            virtualWeights[d][std::size_t(s)] = mask::RoundTo<double>(-w[0] / w[1]);
        }
    }
}

LagrangeFourPoint::LagrangeFourPoint(const mask::LagrangeMask& maskU,
                                     const mask::LagrangeMask& maskV, EndMode ends)
    : _arity{maskU.GetArity(), maskV.GetArity()} {
    for (const mask::LagrangeMask* m : {&maskU, &maskV}) {
        if (m->GetNumPoints() != 4) {
            throw std::invalid_argument(
                m->GetName() + " has " + std::to_string(m->GetNumPoints()) +
                " points: on meshes other than regular grids the lagrange schemes run with 4 "
                "points");
        }
        if (m->GetVertexParameter() != 0) {
            throw std::invalid_argument(m->GetName() +
                                        " moves the old vertices (vertex parameter not 0): on "
                                        "meshes other than regular grids it must interpolate");
        }
    }
    _rules = internal::GetCachedRules<Rules>(internal::GetRulesKey(maskU, maskV, ends), [&] {
        return std::make_shared<Rules>(maskU, maskV, ends);
    });
}

LagrangeFourPoint::LagrangeFourPoint(int arityU, int arityV, EndMode ends)
    : LagrangeFourPoint(mask::LagrangeMask(arityU, 4), mask::LagrangeMask(arityV, 4), ends) {}

std::string GetSurfaceSchemeName(const mask::LagrangeMask& u, const mask::LagrangeMask& v) {
    if (u.GetArity() == v.GetArity() && u.GetNumPoints() == v.GetNumPoints() &&
        u.GetTensions() == v.GetTensions() && u.GetVertexParameter() == v.GetVertexParameter()) {
        return u.GetName();
    }
    return "lagrange-" + std::to_string(u.GetArity()) + "x" + std::to_string(v.GetArity()) +
           "ary-" + std::to_string(u.GetNumPoints()) + "x" + std::to_string(v.GetNumPoints()) +
           "pt";
}

std::string LagrangeFourPoint::GetName() const {
    return GetSurfaceSchemeName(_rules->masks[0], _rules->masks[1]);
}

bool LagrangeFourPoint::HasSameRules() const {
    return _rules->sameRules;
}

double LagrangeFourPoint::GetSplitOmega() const {
    if (_arity[0] != 2 || _arity[1] != 2 || !HasSameRules()) {
        return 1.0;
    }
    return -16.0 * mask::RoundTo<double>(_rules->masks[0].GetWeight(1, -1));
}

const mask::LagrangeMask* LagrangeFourPoint::GetRegularCurveMask(int directionClass) const {
    return &_rules->masks[directionClass];
}

double LagrangeFourPoint::GetVirtualWeight(int directionClass, int shift) const {
    return _rules->virtualWeights[directionClass].at(std::size_t(shift));
}

void LagrangeFourPoint::Prepare(topology::QuadTopology& level0) const {
    if (_rules->sameRules) {
        return; // the direction classes do not matter
    }
    int clash = -1;
    if (!level0.AssignDirections(&clash)) {
        const int* fv = level0.GetFaceVertices(clash);
        throw std::invalid_argument(
            "edge (" + std::to_string(fv[0]) + ", " + std::to_string(fv[1]) + ") of face " +
            std::to_string(clash) +
            ": its quad strip meets itself crosswise, so the strips cannot be 2-coloured, which "
            "an n x m scheme with different rules per direction needs");
    }
}

double LagrangeFourPoint::GetFactorizedStencilSize(int level) const {
    return _rules->sizes[0]->Get(level) * _rules->sizes[1]->Get(level);
}

namespace {

using topology::QuadRefinement;
using topology::QuadTopology;

using internal::Terms;
using internal::quad::AddBehind;
using internal::quad::Blend;
using internal::quad::MakeBlend;
using internal::quad::TagView;

// The masks of one level: phase 0 the old vertices (interpolatory), phase 1 the edge
// points (group: an edge, its shifts 1 .. k-1) over the parent's vertices, phase 2 the
// face points (group: a face, its interior grid points) over the new edge points.
class QuadMasks : public LevelMasks {
public:
    QuadMasks(const LagrangeFourPoint::Rules& rules, const int* arity,
              const QuadRefinement& refinement)
        : _rules(rules)
        , _arity{arity[0], arity[1]}
        , _refinement(refinement)
        , _mesh(refinement.GetParent())
        , _blend(_mesh.HasFractionalSharpness() ? MakeBlend(refinement) : Blend()) {
        _phases = {{_mesh.GetNumVertices(), false, true},
                   {_mesh.GetNumEdges(), false},
                   {_mesh.GetNumFaces(), true}};
    }

    const std::vector<MaskPhase>& GetPhases() const override { return _phases; }
    float GetBlend(int phase, int group) const override {
        if (_blend.edge.empty() || phase == 0) {
            return 0.0f;
        }
        return phase == 1 ? _blend.edge[std::size_t(group)] : _blend.face[std::size_t(group)];
    }
    bool RepeatsPoints() const override { return true; }

    void Compute(MaskEvaluation evaluation, int phase, int group, double weight, MaskScratch*,
                 MaskRows& out) const override {
        const TagView tags{_mesh, evaluation == MaskEvaluation::Sharp};
        if (phase == 1) { // phase 0 keeps the parents: the driver asks no masks
            const int k = _arity[_mesh.GetEdgeDirection(group)];
            for (int s = 1; s < k; ++s) {
                out.BeginChild(_refinement.GetEdgeChildVertex(group, s));
                EdgeTerms(tags, group, s, weight, out.GetTerms());
            }
        } else {
            const int na = _refinement.GetFaceArityA(group), nb = _refinement.GetFaceArityB(group);
            for (int b = 1; b < nb; ++b) {
                for (int a = 1; a < na; ++a) {
                    out.BeginChild(_refinement.GetGridVertex(group, a, b));
                    FaceTerms(tags, group, a, b, weight, out.GetTerms());
                }
            }
        }
    }

private:
    // The edge point of shift s (from the edge's first vertex) of edge e, times weight, as
    // weighted parent vertices.
    void EdgeTerms(const TagView& tags, int e, int s, double weight, Terms& terms) const {
        const auto ev = _mesh.GetEdgeVertices(e);
        const int d = _mesh.GetEdgeDirection(e);
        const std::vector<double>& w = _rules.curves[d].GetRule(s);
        const std::vector<double>& c = _rules.virtualWeights[d];
        const int k = _arity[d];
        terms.emplace_back(ev[0], weight * w[1]);
        terms.emplace_back(ev[1], weight * w[2]);
        AddBehind(tags, ev[0], e, c[std::size_t(s)], weight * w[0], terms);
        AddBehind(tags, ev[1], e, c[std::size_t(k - s)], weight * w[3], terms);
    }

    // The edge point on the line beyond face f's local edge k, crossed at parameter t from
    // its first corner; -1 where the line ends.
    int Across(const TagView& tags, int f, int k, int t) const {
        if (!_mesh.HasFaceNeighbor(f, k) || tags.IsSharp(_mesh.GetFaceEdges(f)[k])) {
            return -1;
        }
        // The neighbour's opposite edge, crossed at the same parameter from its first
        // corner (the strip's two sides run oppositely in the neighbour's order).
        return _refinement.GetFaceEdgeVertex(_mesh.GetFaceNeighbor(f, k),
                                             (_mesh.GetFaceNeighborEdge(f, k) + 2) & 3, t);
    }

    // The face point at grid point (a, b) of face f, times weight, as weighted child edge
    // points: the mean of the curve rule on the new edge points across the face in its two
    // directions, along the lines of the refined net.
    void FaceTerms(const TagView& tags, int f, int a, int b, double weight, Terms& terms) const {
        const int* fe = _mesh.GetFaceEdges(f);
        const int na = _refinement.GetFaceArityA(f), nb = _refinement.GetFaceArityB(f);
        // Direction 0: the line at a from local edge 0 to edge 2 (the class of edge 1,
        // shift b); direction 1: the line at b from local edge 1 to edge 3 (the class of
        // edge 0, shift na - a).
        for (int direction = 0; direction < 2; ++direction) {
            const int kBefore = direction, kAfter = direction + 2;
            const int tBefore = direction == 0 ? a : b;
            const int tAfter = direction == 0 ? na - a : nb - b;
            const int e0 = _refinement.GetFaceEdgeVertex(f, kBefore, tBefore);
            const int e1 = _refinement.GetFaceEdgeVertex(f, kAfter, tAfter);
            const int d = _mesh.GetEdgeDirection(fe[1 - direction]);
            const std::vector<double>& w = _rules.curves[d].GetRule(direction == 0 ? b : na - a);
            const int before = Across(tags, f, kBefore, tBefore);
            const int after = Across(tags, f, kAfter, tAfter);
            // E_-1 = 2 E_0 - E_1 and E_2 = 2 E_1 - E_0 where the line ends.
            double w0 = w[1], w1 = w[2];
            if (before >= 0) {
                terms.emplace_back(before, 0.5 * weight * w[0]);
            } else {
                w0 += 2 * w[0];
                w1 -= w[0];
            }
            if (after >= 0) {
                terms.emplace_back(after, 0.5 * weight * w[3]);
            } else {
                w1 += 2 * w[3];
                w0 -= w[3];
            }
            terms.emplace_back(e0, 0.5 * weight * w0);
            terms.emplace_back(e1, 0.5 * weight * w1);
        }
    }

    const LagrangeFourPoint::Rules& _rules;
    int _arity[2];
    const QuadRefinement& _refinement;
    const QuadTopology& _mesh;
    Blend _blend;
    std::vector<MaskPhase> _phases;
};

} // namespace

std::unique_ptr<LevelMasks>
LagrangeFourPoint::CreateLevelMasks(const topology::QuadRefinement& refinement) const {
    return std::make_unique<QuadMasks>(*_rules, _arity, refinement);
}

} // namespace stencils
} // namespace isubd
