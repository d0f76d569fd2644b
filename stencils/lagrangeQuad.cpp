#include "isubd/stencils/lagrangeQuad.h"

#include "isubd/mask/derivativeMask.h"
#include "isubd/mask/lagrangeMask.h"
#include "isubd/stencils/lagrangeCurve.h"
#include "isubd/stencils/terms.h"
#include "isubd/stencils/virtualPoint.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <shared_mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace isubd {
namespace stencils {

namespace {

using topology::QuadRefinement;
using topology::QuadTopology;

using internal::Terms;

int Other(const QuadTopology& mesh, int edge, int vertex) {
    const auto ev = mesh.GetEdgeVertices(edge);
    return ev[0] == vertex ? ev[1] : ev[0];
}

// How one evaluation of a level's rules sees the tags: an element is sharp at s >= 1, and
// in the sharp evaluation of a level with fractional elements (0 < s < 1) at any s > 0
// (docs/kobbelt.md section 8).
struct TagView {
    const QuadTopology& mesh;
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

// Boundary and sharp edges carry the curve rule; everything else is interior.
bool IsCurveEdge(const TagView& tags, int edge) {
    return tags.mesh.IsEdgeBoundary(edge) || tags.IsSharp(edge);
}

int CountCurveEdges(const TagView& tags, int v) {
    int count = 0;
    for (int i = 0; i < tags.mesh.GetNumVertexEdges(v); ++i) {
        count += IsCurveEdge(tags, tags.mesh.GetVertexEdge(v, i));
    }
    return count;
}

// A curve ends at a vertex with other than two curve edges, a tagged corner, and a
// boundary vertex with a single face (docs/kobbelt.md section 3).
bool EndsCurve(const TagView& tags, int v) {
    const QuadTopology& mesh = tags.mesh;
    return CountCurveEdges(tags, v) != 2 || tags.IsCorner(v) ||
           (mesh.IsVertexBoundary(v) && mesh.GetNumVertexFaces(v) == 1);
}

int IndexInRing(const QuadTopology& mesh, int v, int edge) {
    for (int i = 0; i < mesh.GetNumVertexEdges(v); ++i) {
        if (mesh.GetVertexEdge(v, i) == edge) {
            return i;
        }
    }
    throw std::logic_error("edge not at vertex");
}

// The virtual point behind interior vertex p of valence n != 4, opposite q_k (its ring in
// the order of p's edges and faces).
void AddVirtualPoint(const QuadTopology& mesh, int p, int k, double c, double scale, Terms& out) {
    const int n = mesh.GetNumVertexFaces(p);
    auto q = [&](int i) { return Other(mesh, mesh.GetVertexEdge(p, ((i % n) + n) % n), p); };
    auto r = [&](int i) {
        const int j = ((i % n) + n) % n;
        return mesh.GetFaceVertices(
            mesh.GetVertexFace(p, j))[(mesh.GetVertexFaceCorner(p, j) + 2) & 3];
    };
    internal::AddVirtualPoint(n, k, c, scale, q, r, out);
}

// P = 2p - m, m the mean of p's neighbours across the interior edges of the sector (the
// fan between two curve edges) that holds interior edge `k` of p's ring.
void AddSectorReflection(const TagView& tags, int p, int k, double scale, Terms& out) {
    const QuadTopology& mesh = tags.mesh;
    const int m = mesh.GetNumVertexEdges(p);
    const bool cyclic = !mesh.IsVertexBoundary(p);
    std::vector<int> sector = {mesh.GetVertexEdge(p, k)};
    for (int step : {1, -1}) {
        for (int i = k + step, count = 1; count < m; i += step, ++count) {
            if (!cyclic && (i < 0 || i >= m)) {
                break;
            }
            const int e = mesh.GetVertexEdge(p, ((i % m) + m) % m);
            if (IsCurveEdge(tags, e)) {
                break;
            }
            sector.push_back(e);
        }
    }
    // On a cyclic ring without curve edges on one side both walks meet: keep each once.
    std::sort(sector.begin(), sector.end());
    sector.erase(std::unique(sector.begin(), sector.end()), sector.end());
    std::vector<int> neighbours;
    neighbours.reserve(sector.size());
    for (int e : sector) {
        neighbours.push_back(Other(mesh, e, p));
    }
    internal::AddSectorReflection(p, neighbours, scale, out);
}

// The point behind p on the line through q and p (q the other end of `edge`); c is the
// virtual point's weight for the rule that reads it.
void AddBehind(const TagView& tags, int p, int edge, double c, double scale, Terms& out) {
    const QuadTopology& mesh = tags.mesh;
    const int q = Other(mesh, edge, p);
    if (IsCurveEdge(tags, edge)) {
        if (EndsCurve(tags, p)) {
            out.emplace_back(p, 2 * scale); // f_-1 = 2 f_0 - f_1
            out.emplace_back(q, -scale);
            return;
        }
        for (int i = 0; i < mesh.GetNumVertexEdges(p); ++i) {
            const int e = mesh.GetVertexEdge(p, i);
            if (e != edge && IsCurveEdge(tags, e)) {
                out.emplace_back(Other(mesh, e, p), scale); // the curve goes on
                return;
            }
        }
    }
    const int k = IndexInRing(mesh, p, edge);
    if (CountCurveEdges(tags, p) > 0) {
        AddSectorReflection(tags, p, k, scale, out);
    } else if (mesh.GetNumVertexEdges(p) == 4) {
        out.emplace_back(Other(mesh, mesh.GetVertexEdge(p, (k + 2) % 4), p), scale);
    } else {
        AddVirtualPoint(mesh, p, k, c, scale, out);
    }
}

} // namespace

struct LagrangeQuad::Rules {
    Rules(const mask::LagrangeMask& maskU, const mask::LagrangeMask& maskV, EndMode ends)
        : masks{maskU, maskV}
        , sameRules(maskU.GetArity() == maskV.GetArity() &&
                    maskU.GetTensions() == maskV.GetTensions())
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

    // The fan masks of one fan size, derived on first use (shared by the scheme's copies).
    // Asked once per vertex from parallel loops: lookups share the lock.
    const FanMasks& GetFan(const LagrangeQuad& scheme, int wedges, bool closed) {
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

LagrangeQuad::LagrangeQuad(const mask::LagrangeMask& maskU, const mask::LagrangeMask& maskV,
                           EndMode ends)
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
    _rules = std::make_shared<Rules>(maskU, maskV, ends);
}

LagrangeQuad::LagrangeQuad(int arityU, int arityV, EndMode ends)
    : LagrangeQuad(mask::LagrangeMask(arityU, 4), mask::LagrangeMask(arityV, 4), ends) {}

std::string GetSurfaceSchemeName(const mask::LagrangeMask& u, const mask::LagrangeMask& v) {
    if (u.GetArity() == v.GetArity() && u.GetNumPoints() == v.GetNumPoints() &&
        u.GetTensions() == v.GetTensions() && u.GetVertexParameter() == v.GetVertexParameter()) {
        return u.GetName();
    }
    return "lagrange-" + std::to_string(u.GetArity()) + "x" + std::to_string(v.GetArity()) +
           "ary-" + std::to_string(u.GetNumPoints()) + "x" + std::to_string(v.GetNumPoints()) +
           "pt";
}

std::string LagrangeQuad::GetName() const {
    return GetSurfaceSchemeName(_rules->masks[0], _rules->masks[1]);
}

bool LagrangeQuad::HasSameRules() const {
    return _rules->sameRules;
}

double LagrangeQuad::GetSplitOmega() const {
    if (_arity[0] != 2 || _arity[1] != 2 || !HasSameRules()) {
        return 1.0;
    }
    return -16.0 * mask::RoundTo<double>(_rules->masks[0].GetWeight(1, -1));
}

double LagrangeQuad::GetVirtualWeight(int directionClass, int shift) const {
    return _rules->virtualWeights[directionClass].at(std::size_t(shift));
}

void LagrangeQuad::Prepare(topology::QuadTopology& level0) const {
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

double LagrangeQuad::GetFactorizedStencilSize(int level) const {
    return _rules->sizes[0]->Get(level) * _rules->sizes[1]->Get(level);
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// The across tangent of one side of a curve at v: the sector of `wedges` faces from ring
// edge `first` on, pointing into it.
void AddAcross(const LagrangeQuad& scheme, LagrangeQuad::Rules& rules, const QuadTopology& mesh,
               int v, int first, int wedges, double scale, LimitTangents& t) {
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
            const int curves = CountCurveEdges(tags, w);
            const bool onCurve = curves == 2 && !EndsCurve(tags, w);
            const bool regularInside =
                !mesh.IsVertexBoundary(w) && mesh.GetNumVertexFaces(w) == 4 && curves == 0;
            const bool regularOnCurve =
                onCurve && mesh.GetNumVertexEdges(w) == (mesh.IsVertexBoundary(w) ? 3 : 4);
            if (!regularInside && !regularOnCurve) {
                return false;
            }
        }
    }
    return true;
}

} // namespace

LimitTangents LagrangeQuad::GetLimitTangents(const QuadTopology& mesh, int v) const {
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

namespace {

// The part of a sharpness that blends a level: s if 0 < s < 1, else 0.
float Fractional(float s) {
    return s > 0.0f && s < 1.0f ? s : 0.0f;
}

// What a level with fractional elements blends (docs/kobbelt.md section 8): per edge
// and face the largest fractional s among the elements its points' rules read (0 where
// they read none, so that their two evaluations agree), and per edge the first slot of
// its points in the two evaluations of the edge points that are blended (-1 for others).
struct Blend {
    std::vector<float> edge, face;
    std::vector<int> slot;
    int numSlots = 0;
};

// An edge point (p, q) reads the edges at p and q and the corners p and q; a face point's
// own rule reads its four edges. A face point with a fractional edge blends its two
// evaluations, each from the edge points of the same evaluation; one without combines the
// blended edge points (its rule is the same in both). Either way a level whose fractional
// elements all have one s is (1 - s) smooth + s sharp at every point.
Blend MakeBlend(const QuadRefinement& refinement) {
    const QuadTopology& mesh = refinement.GetParent();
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

// The child vertex at parameter t of face g's local edge `edge`, t counted from the
// edge's first corner in the face's own order.
int GetEdgePoint(const QuadRefinement& refinement, int g, int edge, int t) {
    const int na = refinement.GetFaceArityA(g), nb = refinement.GetFaceArityB(g);
    switch (edge & 3) {
    case 0:
        return refinement.GetGridVertex(g, t, 0);
    case 1:
        return refinement.GetGridVertex(g, na, t);
    case 2:
        return refinement.GetGridVertex(g, na - t, nb);
    default:
        return refinement.GetGridVertex(g, 0, nb - t);
    }
}

// The masks of one level: phase 0 the old vertices (interpolatory), phase 1 the edge
// points (group: an edge, its shifts 1 .. k-1) over the parent's vertices, phase 2 the
// face points (group: a face, its interior grid points) over the new edge points.
class QuadMasks : public LevelMasks {
public:
    QuadMasks(const LagrangeQuad::Rules& rules, const int* arity, const QuadRefinement& refinement)
        : _rules(rules)
        , _arity{arity[0], arity[1]}
        , _refinement(refinement)
        , _mesh(refinement.GetParent())
        , _blend(_mesh.HasFractionalSharpness() ? MakeBlend(refinement) : Blend()) {
        _phases = {{_mesh.GetNumVertices(), false},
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
        if (phase == 0) {
            out.BeginChild(group);
            out.GetTerms().emplace_back(group, weight); // interpolatory
        } else if (phase == 1) {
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
        return GetEdgePoint(_refinement, _mesh.GetFaceNeighbor(f, k),
                            _mesh.GetFaceNeighborEdge(f, k) + 2, t);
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
            const int e0 = GetEdgePoint(_refinement, f, kBefore, tBefore);
            const int e1 = GetEdgePoint(_refinement, f, kAfter, tAfter);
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

    const LagrangeQuad::Rules& _rules;
    int _arity[2];
    const QuadRefinement& _refinement;
    const QuadTopology& _mesh;
    Blend _blend;
    std::vector<MaskPhase> _phases;
};

} // namespace

std::unique_ptr<LevelMasks>
LagrangeQuad::CreateLevelMasks(const topology::QuadRefinement& refinement) const {
    return std::make_unique<QuadMasks>(*_rules, _arity, refinement);
}

} // namespace stencils
} // namespace isubd
