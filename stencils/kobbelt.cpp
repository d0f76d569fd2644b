#include "isubd/stencils/kobbelt.h"

#include "isubd/mask/derivativeMask.h"
#include "isubd/stencils/lagrangeCurve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <shared_mutex>
#include <stdexcept>
#include <string>
#include <utility>

namespace isubd {
namespace stencils {

namespace {

using topology::QuadRefinement;
using topology::QuadTopology;

// Weighted parent vertices: one new point's rule.
using Terms = std::vector<std::pair<int, double>>;

int Other(const QuadTopology& mesh, int edge, int vertex) {
    const auto ev = mesh.GetEdgeVertices(edge);
    return ev[0] == vertex ? ev[1] : ev[0];
}

// How one evaluation of a level's rules sees the tags: an element is sharp at s >= 1, and
// in the sharp evaluation of a level with fractional elements (0 < s < 1) at any s > 0
// (docs/kobbelt.md section 8).
struct Rules {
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
bool IsCurveEdge(const Rules& rules, int edge) {
    return rules.mesh.IsEdgeBoundary(edge) || rules.IsSharp(edge);
}

int CountCurveEdges(const Rules& rules, int v) {
    int count = 0;
    for (int i = 0; i < rules.mesh.GetNumVertexEdges(v); ++i) {
        count += IsCurveEdge(rules, rules.mesh.GetVertexEdge(v, i));
    }
    return count;
}

// A curve ends at a vertex with other than two curve edges, a tagged corner, and a
// boundary vertex with a single face (docs/kobbelt.md section 3).
bool EndsCurve(const Rules& rules, int v) {
    const QuadTopology& mesh = rules.mesh;
    return CountCurveEdges(rules, v) != 2 || rules.IsCorner(v) ||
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

// The virtual point behind interior vertex p of valence n != 4, opposite q_k:
//   v_k = (4/n) sum q_i - (q_{k-1} + q_k + q_{k+1})
//         + c [(r_{k-2} + r_{k-1} + r_k + r_{k+1}) - (4/n) sum r_i].
void AddVirtualPoint(const QuadTopology& mesh, int p, int k, double c, double scale, Terms& out) {
    const int n = mesh.GetNumVertexFaces(p);
    auto q = [&](int i) { return Other(mesh, mesh.GetVertexEdge(p, ((i % n) + n) % n), p); };
    auto r = [&](int i) {
        const int j = ((i % n) + n) % n;
        return mesh.GetFaceVertices(
            mesh.GetVertexFace(p, j))[(mesh.GetVertexFaceCorner(p, j) + 2) & 3];
    };
    const double mean = 4.0 / n;
    for (int i = 0; i < n; ++i) {
        out.emplace_back(q(i), scale * mean);
        out.emplace_back(r(i), -scale * c * mean);
    }
    for (int d = -1; d <= 1; ++d) {
        out.emplace_back(q(k + d), -scale);
    }
    for (int d = -2; d <= 1; ++d) {
        out.emplace_back(r(k + d), scale * c);
    }
}

// P = 2p - m, m the mean of p's neighbours across the interior edges of the sector (the
// fan between two curve edges) that holds interior edge `k` of p's ring.
void AddSectorReflection(const Rules& rules, int p, int k, double scale, Terms& out) {
    const QuadTopology& mesh = rules.mesh;
    const int m = mesh.GetNumVertexEdges(p);
    const bool cyclic = !mesh.IsVertexBoundary(p);
    std::vector<int> sector = {mesh.GetVertexEdge(p, k)};
    for (int step : {1, -1}) {
        for (int i = k + step, count = 1; count < m; i += step, ++count) {
            if (!cyclic && (i < 0 || i >= m)) {
                break;
            }
            const int e = mesh.GetVertexEdge(p, ((i % m) + m) % m);
            if (IsCurveEdge(rules, e)) {
                break;
            }
            sector.push_back(e);
        }
    }
    // On a cyclic ring without curve edges on one side both walks meet: keep each once.
    std::sort(sector.begin(), sector.end());
    sector.erase(std::unique(sector.begin(), sector.end()), sector.end());
    out.emplace_back(p, 2 * scale);
    for (int e : sector) {
        out.emplace_back(Other(mesh, e, p), -scale / static_cast<double>(sector.size()));
    }
}

// The point behind p on the line through q and p (q the other end of `edge`).
void AddBehind(const Rules& rules, int p, int edge, double c, double scale, Terms& out) {
    const QuadTopology& mesh = rules.mesh;
    const int q = Other(mesh, edge, p);
    if (IsCurveEdge(rules, edge)) {
        if (EndsCurve(rules, p)) {
            out.emplace_back(p, 2 * scale); // f_-1 = 2 f_0 - f_1
            out.emplace_back(q, -scale);
            return;
        }
        for (int i = 0; i < mesh.GetNumVertexEdges(p); ++i) {
            const int e = mesh.GetVertexEdge(p, i);
            if (e != edge && IsCurveEdge(rules, e)) {
                out.emplace_back(Other(mesh, e, p), scale); // the curve goes on
                return;
            }
        }
    }
    const int k = IndexInRing(mesh, p, edge);
    if (CountCurveEdges(rules, p) > 0) {
        AddSectorReflection(rules, p, k, scale, out);
    } else if (mesh.GetNumVertexEdges(p) == 4) {
        out.emplace_back(Other(mesh, mesh.GetVertexEdge(p, (k + 2) % 4), p), scale);
    } else {
        AddVirtualPoint(mesh, p, k, c, scale, out);
    }
}

// Sums repeated vertices, drops zeros.
void Merge(Terms& terms) {
    std::sort(terms.begin(), terms.end(),
              [](const std::pair<int, double>& a, const std::pair<int, double>& b) {
                  return a.first < b.first;
              });
    std::size_t out = 0;
    for (std::size_t i = 0; i < terms.size();) {
        std::pair<int, double> t = terms[i];
        for (++i; i < terms.size() && terms[i].first == t.first; ++i) {
            t.second += terms[i].second;
        }
        if (t.second != 0.0) {
            terms[out++] = t;
        }
    }
    terms.resize(out);
}

} // namespace

namespace {

std::string Format(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", x);
    return text;
}

// Checked before anything else touches omega: GMP dies (SIGFPE) on a NaN or infinity.
double CheckOmega(double omega) {
    if (!std::isfinite(omega) || omega <= -8) {
        throw std::invalid_argument("Kobbelt's omega = " + Format(omega) +
                                    " is not usable (need a finite omega > -8)");
    }
    return omega;
}

} // namespace

struct Kobbelt::Regular {
    explicit Regular(double omega)
        : Regular(mask::LagrangeMask(2, 4, {mask::Rational(-omega / 16)})) {}
    explicit Regular(const mask::LagrangeMask& fourPoint)
        : curve(fourPoint)
        , sizes(curve)
        , derivative(mask::GetDerivativeMaskOrDifference(fourPoint.GetSymbol(), 2).ToDouble()) {}

    // The fan masks of one fan size, derived on first use (shared by the scheme's copies).
    // Asked once per vertex from parallel loops: lookups share the lock.
    const FanMasks& GetFan(const Kobbelt& scheme, int wedges, bool closed) {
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

    LagrangeCurve<double> curve;
    StencilSizeSeries sizes;
    // The limit curve's derivative at a vertex, along curves and regular grid lines.
    std::vector<double> derivative;
    std::shared_mutex fansMutex;
    std::map<std::pair<int, bool>, FanMasks> fans;
};

namespace {

constexpr double kPi = 3.14159265358979323846;

// The across tangent of one side of a curve at v: the sector of `wedges` faces from ring
// edge `first` on, pointing into it.
void AddAcross(const Kobbelt& scheme, Kobbelt::Regular& regular, const QuadTopology& mesh, int v,
               int first, int wedges, double scale, LimitTangents& t) {
    if (wedges >= 2) {
        const FanMasks& fan = regular.GetFan(scheme, wedges, false);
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

} // namespace

// Whether every vertex a mask reads but v is an interior valence-4 vertex off every curve
// (or on the curve through v), as in the model neighbourhood the mask was derived on.
bool ReadsModelNeighbourhood(const Rules& rules, int v, const LimitTangents& t) {
    const QuadTopology& mesh = rules.mesh;
    for (const TangentTerms* terms : {&t.du, &t.dv}) {
        for (const auto& term : *terms) {
            const int w = term.first;
            if (w == v) {
                continue;
            }
            const int curves = CountCurveEdges(rules, w);
            const bool onCurve = curves == 2 && !EndsCurve(rules, w);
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

LimitTangents Kobbelt::GetLimitTangents(const QuadTopology& mesh, int v) const {
    const Rules rules{mesh, false};
    const int faces = mesh.GetNumVertexFaces(v);
    const bool boundary = mesh.IsVertexBoundary(v);
    const int curves = faces == 0 ? 0 : CountCurveEdges(rules, v);
    // Interior vertices off every curve (and dart ends): the fan's eigenvectors.
    if (!boundary && curves <= 1 && faces >= 3) {
        const FanMasks& fan = _regular->GetFan(*this, faces, true);
        LimitTangents t;
        if (AddFanMasks(mesh, v, 0, fan, 1.0, t)) {
            Compact(t.du);
            Compact(t.dv);
            t.exact = curves == 0 && fan.converged && ReadsModelNeighbourhood(rules, v, t);
            return t;
        }
        return GetRingTangents(mesh, v, kPi);
    }
    if (faces == 0 || curves != 2 || EndsCurve(rules, v)) {
        // Curve ends, corners, junctions: one-ring differences.
        return GetRingTangents(mesh, v, boundary && EndsCurve(rules, v) ? kPi / 2 : kPi);
    }
    // On a boundary or crease curve: along it the curve's derivative, across it each
    // side's fan eigenvector (the mean of the two sides on a crease).
    const int spokes = mesh.GetNumVertexEdges(v);
    int first = -1, second = -1;
    for (int i = 0; i < spokes; ++i) {
        if (IsCurveEdge(rules, mesh.GetVertexEdge(v, i))) {
            (first < 0 ? first : second) = i;
        }
    }
    LimitTangents t;
    t.exact = true;
    auto along = [&](int w, int edge) {
        if (EndsCurve(rules, w)) {
            return -1;
        }
        for (int i = 0; i < mesh.GetNumVertexEdges(w); ++i) {
            const int e = mesh.GetVertexEdge(w, i);
            if (e != edge && IsCurveEdge(rules, e)) {
                return e;
            }
        }
        return -1;
    };
    const int h = static_cast<int>(_regular->derivative.size() - 1) / 2;
    if (!AddLineMask(_regular->derivative, WalkLine(mesh, v, second, h, along), v,
                     WalkLine(mesh, v, first, h, along), 1.0, t.du)) {
        t.exact = false;
        t.du.clear();
        t.du.emplace_back(Other(mesh, mesh.GetVertexEdge(v, first), v), 0.5);
        t.du.emplace_back(Other(mesh, mesh.GetVertexEdge(v, second), v), -0.5);
    }
    if (boundary) {
        AddAcross(*this, *_regular, mesh, v, 0, faces, 1.0, t);
    } else {
        AddAcross(*this, *_regular, mesh, v, first, second - first, 0.5, t);
        AddAcross(*this, *_regular, mesh, v, second, faces - (second - first), -0.5, t);
    }
    Compact(t.du);
    Compact(t.dv);
    t.exact = t.exact && ReadsModelNeighbourhood(rules, v, t);
    return t;
}

Kobbelt::Kobbelt(double omega)
    : _omega(CheckOmega(omega))
    , _a0((8 + omega) / 16)
    , _a1(-omega / 16)
    , _c(omega / (8 + omega))
    , _regular(std::make_shared<Regular>(omega)) {}

void Kobbelt::Prepare(topology::QuadTopology&) const {}

std::vector<std::string> Kobbelt::GetWarnings(const topology::QuadTopology& mesh) const {
    std::vector<std::string> warnings;
    const double limit = 2 * (std::sqrt(5.0) - 1);
    if (!(_omega > 0 && _omega < limit)) {
        warnings.push_back("omega " + Format(_omega) +
                           " is outside (0, 2(sqrt5 - 1)) = (0, 2.472), where the scheme is "
                           "proven C^1 on regular meshes");
    }
    if (_omega > 1.66) {
        for (int v = 0; v < mesh.GetNumVertices(); ++v) {
            if (mesh.GetNumVertexFaces(v) == 3 && !mesh.IsVertexBoundary(v) &&
                CountCurveEdges(Rules{mesh, false}, v) == 0) {
                warnings.push_back("omega " + Format(_omega) + " > 1.66 with vertex " +
                                   std::to_string(v) +
                                   " of valence 3: the necessary C^1 condition fails there");
                break;
            }
        }
    }
    return warnings;
}

double Kobbelt::GetFactorizedStencilSize(int level) const {
    const double curve = _regular->sizes.Get(level);
    return curve * curve; // a regular region's tensor-product stencil
}

namespace {

// The part of a sharpness that blends a level: s if 0 < s < 1, else 0.
float Fractional(float s) {
    return s > 0.0f && s < 1.0f ? s : 0.0f;
}

// What a level with fractional elements blends (docs/kobbelt.md section 8): per edge
// point and face point the largest fractional s among the elements its rule reads (0 where
// it reads none, so that its two evaluations agree), and per edge a slot in the two
// evaluations of the edge points that are blended (-1 for the others).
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
Blend MakeBlend(const QuadTopology& mesh) {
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
            blend.slot[e] = blend.numSlots++;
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

// out = sum of weight * point(index) over merged terms.
template <class T, class Lookup>
void Accumulate(const Terms& terms, const Lookup& point, T& out) {
    for (const auto& t : terms) {
        out.AddWithWeight(point(t.first), t.second);
    }
}

} // namespace

template <class T>
void Kobbelt::RefineLevel(const QuadRefinement& refinement, const T* src, T* dst) const {
    const QuadTopology& mesh = refinement.GetParent();
    const int numVertices = mesh.GetNumVertices();
    const int numEdges = mesh.GetNumEdges();
    const int numFaces = mesh.GetNumFaces();
    const int firstEdgeChild = refinement.GetFirstChildVertexFromEdges();
    const int firstFaceChild = refinement.GetFirstChildVertexFromFaces();
    const Rules smooth{mesh, false}, sharp{mesh, true};
    // Only levels with fractional elements evaluate twice (the others: smooth == sharp).
    const Blend blend = mesh.HasFractionalSharpness() ? MakeBlend(mesh) : Blend();
    std::vector<T> smoothEdges(blend.numSlots), sharpEdges(blend.numSlots);
    auto fromSrc = [&](int i) -> const T& { return src[i]; };
    auto fromDst = [&](int i) -> const T& { return dst[i]; };
    // The edge point of edge e, times weight, as weighted parent vertices.
    auto edgeTerms = [&](const Rules& rules, int e, double weight, Terms& terms) {
        const auto ev = mesh.GetEdgeVertices(e);
        terms.emplace_back(ev[0], weight * _a0);
        terms.emplace_back(ev[1], weight * _a0);
        AddBehind(rules, ev[0], e, _c, weight * _a1, terms);
        AddBehind(rules, ev[1], e, _c, weight * _a1, terms);
    };
    // The face point of face f, times weight, as weighted child edge points: the mean of
    // the 4-point rule on the new edge points across the face in its two directions.
    auto faceTerms = [&](const Rules& rules, int f, double weight, Terms& terms) {
        const int* fe = mesh.GetFaceEdges(f);
        // The edge point across local edge k, on the line through the face, or -1.
        auto across = [&](int k) {
            if (!mesh.HasFaceNeighbor(f, k) || rules.IsSharp(fe[k])) {
                return -1;
            }
            const int g = mesh.GetFaceNeighbor(f, k);
            return firstEdgeChild + mesh.GetFaceEdges(g)[(mesh.GetFaceNeighborEdge(f, k) + 2) & 3];
        };
        for (int direction = 0; direction < 2; ++direction) {
            const int k0 = direction, k1 = direction + 2;
            const int e0 = firstEdgeChild + fe[k0], e1 = firstEdgeChild + fe[k1];
            const int before = across(k0), after = across(k1);
            // E_-1 = 2 E_0 - E_1 and E_2 = 2 E_1 - E_0 where the line ends.
            double w0 = _a0, w1 = _a0;
            if (before >= 0) {
                terms.emplace_back(before, 0.5 * weight * _a1);
            } else {
                w0 += 2 * _a1;
                w1 -= _a1;
            }
            if (after >= 0) {
                terms.emplace_back(after, 0.5 * weight * _a1);
            } else {
                w1 += 2 * _a1;
                w0 -= _a1;
            }
            terms.emplace_back(e0, 0.5 * weight * w0);
            terms.emplace_back(e1, 0.5 * weight * w1);
        }
    };
    std::exception_ptr error;
#pragma omp parallel
    {
        Terms terms, other;
#pragma omp for schedule(static)
        for (int v = 0; v < numVertices; ++v) {
            dst[v].Clear();
            dst[v].AddWithWeight(src[v], 1.0); // interpolatory
        }
        // Edge points from the parent's vertices.
#pragma omp for schedule(dynamic, 1024)
        for (int e = 0; e < numEdges; ++e) {
            try {
                T& out = dst[firstEdgeChild + e];
                out.Clear();
                terms.clear();
                const int slot = blend.slot.empty() ? -1 : blend.slot[e];
                if (slot < 0) {
                    edgeTerms(smooth, e, 1.0, terms);
                    Merge(terms);
                    Accumulate(terms, fromSrc, out);
                    continue;
                }
                // Both evaluations (the face points read them), then the blend.
                const double s = blend.edge[e];
                for (const Rules* rules : {&smooth, &sharp}) {
                    other.clear();
                    edgeTerms(*rules, e, 1.0, other);
                    Merge(other);
                    T& evaluation = rules == &smooth ? smoothEdges[slot] : sharpEdges[slot];
                    evaluation.Clear();
                    Accumulate(other, fromSrc, evaluation);
                    for (const auto& t : other) {
                        terms.emplace_back(t.first, t.second * (rules == &smooth ? 1 - s : s));
                    }
                }
                Merge(terms);
                Accumulate(terms, fromSrc, out);
            } catch (...) {
#pragma omp critical
                if (!error) {
                    error = std::current_exception();
                }
            }
        }
        // Face points from the new edge points.
#pragma omp for schedule(static)
        for (int f = 0; f < numFaces; ++f) {
            T& out = dst[firstFaceChild + f];
            out.Clear();
            terms.clear();
            const double s = blend.face.empty() ? 0.0 : blend.face[f];
            if (s == 0.0) {
                faceTerms(smooth, f, 1.0, terms);
                Merge(terms);
                Accumulate(terms, fromDst, out);
                continue;
            }
            for (const Rules* rules : {&smooth, &sharp}) {
                const std::vector<T>& evaluation = rules == &smooth ? smoothEdges : sharpEdges;
                terms.clear();
                faceTerms(*rules, f, rules == &smooth ? 1 - s : s, terms);
                Merge(terms);
                Accumulate(
                    terms,
                    [&](int i) -> const T& {
                        const int slot = blend.slot[i - firstEdgeChild];
                        return slot < 0 ? dst[i] : evaluation[slot];
                    },
                    out);
            }
        }
    }
    if (error) {
        std::rethrow_exception(error);
    }
}

void Kobbelt::Refine(const topology::QuadRefinement& refinement, const Point3d* src,
                     Point3d* dst) const {
    RefineLevel(refinement, src, dst);
}

void Kobbelt::Refine(const topology::QuadRefinement& refinement, const SparseStencil<double>* src,
                     SparseStencil<double>* dst) const {
    RefineLevel(refinement, src, dst);
}

} // namespace stencils
} // namespace isubd
