#include "isubd/stencils/lagrangeFourPoint.h"

#include "isubd/stencils/lagrangeFourPointBehind.h"
#include "isubd/stencils/lagrangeFourPointRules.h"
#include "isubd/stencils/limitTangents.h"
#include "isubd/topology/quadTopology.h"

#include <cmath>
#include <mutex>
#include <shared_mutex>
#include <utility>
#include <vector>

namespace isubd {
namespace stencils {

const FanMasks& LagrangeFourPoint::Rules::GetFan(const LagrangeFourPoint& scheme, int wedges,
                                                 bool closed) {
    const std::pair<int, bool> key(wedges, closed);
    {
        const std::shared_lock<std::shared_mutex> read(fansMutex);
        const auto it = fans.find(key);
        if (it != fans.end()) {
            return it->second;
        }
    }
    FanMasks derived = ComputeFanMasks(scheme, wedges, closed);
    const std::unique_lock<std::shared_mutex> write(fansMutex);
    return fans.emplace(key, std::move(derived)).first->second; // first one kept
}

namespace {

using topology::QuadTopology;

using namespace internal::quad; // the tag view: TagView, IsCurveEdge, EndsCurve, ...

constexpr double kPi = 3.14159265358979323846;

// The across tangent of one side of a curve at v: the sector of `wedges` faces from ring
// edge `first` on, pointing into it.
void AddAcross(const LagrangeFourPoint& scheme, LagrangeFourPoint::Rules& rules,
               const QuadTopology& mesh, int v, int first, int wedges, double scale,
               LimitTangents& t) {
    if (wedges >= 2 && scheme.GetArity(0) == scheme.GetArity(1)) {
        const FanMasks& fan = rules.GetFan(scheme, wedges, false);
        if (AddFanMasks(mesh, v, first, fan, scale, t)) {
            return;
        }
    }
    t.exact = false;
    // One-ring differences over the sector's spokes (or its one face's far corner).
    const int spokes = mesh.GetNumVertexEdges(v);
    if (wedges == 1) {
        const int i = first % mesh.GetNumVertexFaces(v);
        const int corner = mesh.GetVertexFaceCorner(v, i);
        t.dv.emplace_back(mesh.GetFaceVertices(mesh.GetVertexFace(v, i))[(corner + 2) % 4], scale);
        t.dv.emplace_back(v, -scale);
        return;
    }
    for (int j = 1; j < wedges; ++j) {
        const double w = scale * std::sin(kPi * j / wedges);
        t.dv.emplace_back(Other(mesh, mesh.GetVertexEdge(v, (first + j) % spokes), v), w);
        t.dv.emplace_back(v, -w);
    }
}

// Whether every vertex a mask reads but v is an interior valence-4 vertex off every curve
// (or on the curve through v), as in the model neighbourhood the mask was derived on.
bool ReadsModelNeighbourhood(const TagView& tags, int v, const LimitTangents& t) {
    const QuadTopology& mesh = tags.mesh;
    for (const TangentTerms* terms : {&t.du, &t.dv}) {
        for (const auto& term : *terms) {
            const int w = term.first;
            if (w == v) {
                continue;
            }
            // The same tests as regular-inside || regular-on-curve, each edge counted once.
            const int curves = CountCurveEdges(tags, w);
            const bool boundary = mesh.IsVertexBoundary(w);
            if (curves == 0) {
                if (boundary || mesh.GetNumVertexFaces(w) != 4) {
                    return false;
                }
                continue;
            }
            const bool endsCurve =
                curves != 2 || tags.IsCorner(w) || (boundary && mesh.GetNumVertexFaces(w) == 1);
            if (endsCurve || mesh.GetNumVertexEdges(w) != (boundary ? 3 : 4)) {
                return false;
            }
        }
    }
    return true;
}

} // namespace

LimitTangents LagrangeFourPoint::GetLimitTangents(const QuadTopology& mesh, int v) const {
    const TagView tags{mesh, false};
    const int faces = mesh.GetNumVertexFaces(v);
    const bool boundary = mesh.IsVertexBoundary(v);
    const int curves = faces == 0 ? 0 : CountCurveEdges(tags, v);
    const bool fans = _arity[0] == _arity[1];
    // Interior vertices off every curve (and dart ends): the fan's eigenvectors.
    if (!boundary && curves <= 1 && faces >= 3) {
        if (!fans) {
            // Direction classes alternate around the vertex: no single fan model.
            return GetGridTangents(mesh, v, _rules->derivatives);
        }
        const FanMasks& fan = _rules->GetFan(*this, faces, true);
        LimitTangents t;
        if (AddFanMasks(mesh, v, 0, fan, 1.0, t)) {
            Compact(t.du);
            Compact(t.dv);
            t.exact = curves == 0 && fan.converged && ReadsModelNeighbourhood(tags, v, t);
            return t;
        }
        return GetRingTangents(mesh, v, kPi);
    }
    if (faces == 0 || curves != 2 || EndsCurve(tags, v)) {
        // Curve ends, corners, junctions: one-ring differences.
        return GetRingTangents(mesh, v, boundary && EndsCurve(tags, v) ? kPi / 2 : kPi);
    }
    // On a boundary or crease curve: along it the curve's derivative, across it each
    // side's fan eigenvector (the mean of the two sides on a crease).
    const int spokes = mesh.GetNumVertexEdges(v);
    int first = -1, second = -1;
    for (int i = 0; i < spokes; ++i) {
        if (IsCurveEdge(tags, mesh.GetVertexEdge(v, i))) {
            (first < 0 ? first : second) = i;
        }
    }
    LimitTangents t;
    t.exact = true;
    auto along = [&](int w, int edge) {
        if (EndsCurve(tags, w)) {
            return -1;
        }
        for (int i = 0; i < mesh.GetNumVertexEdges(w); ++i) {
            const int e = mesh.GetVertexEdge(w, i);
            if (e != edge && IsCurveEdge(tags, e)) {
                return e;
            }
        }
        return -1;
    };
    const int curveClass = mesh.GetEdgeDirection(mesh.GetVertexEdge(v, first));
    t.duClass = curveClass;
    t.dvClass = 1 - curveClass;
    const std::vector<double>& derivative = _rules->derivatives[curveClass];
    const int h = static_cast<int>(derivative.size() - 1) / 2;
    if (!AddLineMask(derivative, WalkLine(mesh, v, second, h, along), v,
                     WalkLine(mesh, v, first, h, along), 1.0, t.du)) {
        t.exact = false;
        t.du.clear();
        t.du.emplace_back(Other(mesh, mesh.GetVertexEdge(v, first), v), 0.5);
        t.du.emplace_back(Other(mesh, mesh.GetVertexEdge(v, second), v), -0.5);
    }
    if (boundary) {
        AddAcross(*this, *_rules, mesh, v, 0, faces, 1.0, t);
    } else {
        AddAcross(*this, *_rules, mesh, v, first, second - first, 0.5, t);
        AddAcross(*this, *_rules, mesh, v, second, faces - (second - first), -0.5, t);
    }
    Compact(t.du);
    Compact(t.dv);
    t.exact = t.exact && ReadsModelNeighbourhood(tags, v, t);
    return t;
}

} // namespace stencils
} // namespace isubd
