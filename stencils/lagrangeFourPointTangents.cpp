#include "isubd/stencils/lagrangeFourPoint.h"

#include "isubd/stencils/lagrangeFourPointBehind.h"
#include "isubd/stencils/lagrangeFourPointRules.h"
#include "isubd/stencils/limitTangents.h"
#include "isubd/topology/quadTopology.h"

#include <algorithm>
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
// How far along a curve the rules that refine a vertex's neighbourhood read (the 4-point
// rule: two vertices each way).
constexpr int kCurveReach = 2;
// Farther than any mask reads along a curve (vertices).
constexpr int kMaskReach = 8;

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

// Whether an edge keeps its rule at every finer level: smooth, or a boundary or infinitely
// sharp curve (a semi-sharp edge changes rules as its sharpness decays).
bool KeepsItsRule(const TagView& tags, int edge) {
    const float s = tags.mesh.GetEdgeSharpness(edge);
    return IsCurveEdge(tags, edge)
               ? tags.mesh.IsEdgeBoundary(edge) || s >= QuadTopology::kInfiniteSharpness
               : s == 0;
}

bool EdgesKeepTheirRules(const TagView& tags, int w) {
    for (int i = 0; i < tags.mesh.GetNumVertexEdges(w); ++i) {
        if (!KeepsItsRule(tags, tags.mesh.GetVertexEdge(w, i))) {
            return false;
        }
    }
    return tags.mesh.GetVertexSharpness(w) == 0;
}

// The edge by which the curve through w goes on from `edge` (WalkLine's next), or -1 where
// it ends.
int GetNextCurveEdge(const TagView& tags, int w, int edge) {
    if (EndsCurve(tags, w)) {
        return -1;
    }
    for (int i = 0; i < tags.mesh.GetNumVertexEdges(w); ++i) {
        const int e = tags.mesh.GetVertexEdge(w, i);
        if (e != edge && IsCurveEdge(tags, e)) {
            return e;
        }
    }
    return -1;
}

// The vertices along the curve through v from ring edge i (a curve edge), `count` at most.
std::vector<int> WalkCurve(const TagView& tags, int v, int i, int count) {
    return WalkLine(tags.mesh, v, i, count,
                    [&tags](int w, int edge) { return GetNextCurveEdge(tags, w, edge); });
}

// Whether the curve through w runs on regularly for kCurveReach vertices both ways: the
// curve rules that refine w's neighbourhood read that far along it.
bool CurveRunsOn(const TagView& tags, int w) {
    for (int i = 0; i < tags.mesh.GetNumVertexEdges(w); ++i) {
        if (!IsCurveEdge(tags, tags.mesh.GetVertexEdge(w, i))) {
            continue;
        }
        for (int x : WalkCurve(tags, w, i, kCurveReach)) {
            if (EndsCurve(tags, x) || !EdgesKeepTheirRules(tags, x)) {
                return false;
            }
        }
    }
    return true;
}

// Whether vertex w is on the curve through v: reached from v along curve edges within
// `steps` vertices.
bool IsOnCurveOf(const TagView& tags, int v, int w, int steps) {
    for (int i = 0; i < tags.mesh.GetNumVertexEdges(v); ++i) {
        if (IsCurveEdge(tags, tags.mesh.GetVertexEdge(v, i))) {
            const std::vector<int> line = WalkCurve(tags, v, i, steps);
            if (std::find(line.begin(), line.end(), w) != line.end()) {
                return true;
            }
        }
    }
    return false;
}

// Whether every vertex a mask reads off the curves is joined to v through such vertices:
// the mask does not reach across a curve.
bool IsJoinedOffTheCurves(const TagView& tags, int v, const LimitTangents& t) {
    const QuadTopology& mesh = tags.mesh;
    std::vector<int> inside; // the read vertices off every curve
    for (const TangentTerms* terms : {&t.du, &t.dv}) {
        for (const auto& term : *terms) {
            if (term.first != v && CountCurveEdges(tags, term.first) == 0) {
                inside.push_back(term.first);
            }
        }
    }
    // Grown from v over edges to inside vertices.
    std::sort(inside.begin(), inside.end());
    inside.erase(std::unique(inside.begin(), inside.end()), inside.end());
    std::vector<char> reached(inside.size(), 0);
    std::vector<int> front{v};
    std::size_t count = 0;
    while (!front.empty()) {
        const int x = front.back();
        front.pop_back();
        for (int i = 0; i < mesh.GetNumVertexEdges(x); ++i) {
            const int y = Other(mesh, mesh.GetVertexEdge(x, i), x);
            const auto at = std::lower_bound(inside.begin(), inside.end(), y);
            if (at != inside.end() && *at == y && !reached[std::size_t(at - inside.begin())]) {
                reached[std::size_t(at - inside.begin())] = 1;
                ++count;
                front.push_back(y);
            }
        }
    }
    return count == inside.size();
}

// Whether every vertex a mask reads but v is as in the model neighbourhood the mask was
// derived on, where the rules that refine them are the model's:
// - no semi-sharp tag at v or at a vertex read (its rules change as it decays);
// - off every curve, an interior valence-4 vertex;
// - on a boundary or sharp curve, a regular vertex of it whose curve runs on regularly
//   (CurveRunsOn). For v on a curve it must be v's own curve. For v off every curve the
//   mask may end on a curve (as it ends on a boundary) but not reach across it
//   (IsJoinedOffTheCurves).
// (Masks that read across a crease, or curve vertices next to the curve's end, gave normals
// that moved by up to 0.9 degrees over the next level.)
bool ReadsModelNeighbourhood(const TagView& tags, int v, const LimitTangents& t) {
    const QuadTopology& mesh = tags.mesh;
    const bool onCurve = CountCurveEdges(tags, v) != 0;
    if (!EdgesKeepTheirRules(tags, v) || (onCurve && !CurveRunsOn(tags, v))) {
        return false;
    }
    bool readsCurve = false;
    for (const TangentTerms* terms : {&t.du, &t.dv}) {
        for (const auto& term : *terms) {
            const int w = term.first;
            if (w == v) {
                continue;
            }
            const int curves = CountCurveEdges(tags, w);
            const bool boundary = mesh.IsVertexBoundary(w);
            if (!EdgesKeepTheirRules(tags, w)) {
                return false;
            }
            if (curves == 0) {
                if (boundary || mesh.GetNumVertexFaces(w) != 4) {
                    return false;
                }
                continue;
            }
            readsCurve = true;
            if (EndsCurve(tags, w) || mesh.GetNumVertexEdges(w) != (boundary ? 3 : 4) ||
                !CurveRunsOn(tags, w) || (onCurve && !IsOnCurveOf(tags, v, w, kMaskReach))) {
                return false;
            }
        }
    }
    if (onCurve || !readsCurve) {
        return true;
    }
    return IsJoinedOffTheCurves(tags, v, t);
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
            t.lambda = t.exact ? fan.lambda : 0.0;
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
    const int curveClass = mesh.GetEdgeDirection(mesh.GetVertexEdge(v, first));
    t.duClass = curveClass;
    t.dvClass = 1 - curveClass;
    const std::vector<double>& derivative = _rules->derivatives[curveClass];
    const int h = static_cast<int>(derivative.size() - 1) / 2;
    if (!AddLineMask(derivative, WalkCurve(tags, v, second, h), v, WalkCurve(tags, v, first, h),
                     1.0, t.du)) {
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
