#include "isubd/stencils/kobbelt.h"

#include "isubd/stencils/lagrangeCurve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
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

// Boundary and sharp edges carry the curve rule; everything else is interior.
bool IsCurveEdge(const QuadTopology& mesh, int edge) {
    return mesh.IsEdgeBoundary(edge) || mesh.IsEdgeSharp(edge);
}

int CountCurveEdges(const QuadTopology& mesh, int v) {
    int count = 0;
    for (int i = 0; i < mesh.GetNumVertexEdges(v); ++i) {
        count += IsCurveEdge(mesh, mesh.GetVertexEdge(v, i));
    }
    return count;
}

// A curve ends at a vertex with other than two curve edges, a tagged corner, and a
// boundary vertex with a single face (docs/kobbelt.md section 3).
bool EndsCurve(const QuadTopology& mesh, int v) {
    return CountCurveEdges(mesh, v) != 2 || mesh.IsVertexCorner(v) ||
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
void AddSectorReflection(const QuadTopology& mesh, int p, int k, double scale, Terms& out) {
    const int m = mesh.GetNumVertexEdges(p);
    const bool cyclic = !mesh.IsVertexBoundary(p);
    std::vector<int> sector = {mesh.GetVertexEdge(p, k)};
    for (int step : {1, -1}) {
        for (int i = k + step, count = 1; count < m; i += step, ++count) {
            if (!cyclic && (i < 0 || i >= m)) {
                break;
            }
            const int e = mesh.GetVertexEdge(p, ((i % m) + m) % m);
            if (IsCurveEdge(mesh, e)) {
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
void AddBehind(const QuadTopology& mesh, int p, int edge, double c, double scale, Terms& out) {
    const int q = Other(mesh, edge, p);
    if (IsCurveEdge(mesh, edge)) {
        if (EndsCurve(mesh, p)) {
            out.emplace_back(p, 2 * scale); // f_-1 = 2 f_0 - f_1
            out.emplace_back(q, -scale);
            return;
        }
        for (int i = 0; i < mesh.GetNumVertexEdges(p); ++i) {
            const int e = mesh.GetVertexEdge(p, i);
            if (e != edge && IsCurveEdge(mesh, e)) {
                out.emplace_back(Other(mesh, e, p), scale); // the curve goes on
                return;
            }
        }
    }
    const int k = IndexInRing(mesh, p, edge);
    if (CountCurveEdges(mesh, p) > 0) {
        AddSectorReflection(mesh, p, k, scale, out);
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
        : curve(mask::LagrangeMask(2, 4, {mask::Rational(-omega / 16)}))
        , sizes(curve) {}

    LagrangeCurve<double> curve;
    StencilSizeSeries sizes;
};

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
                CountCurveEdges(mesh, v) == 0) {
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

template <class T>
void Kobbelt::RefineLevel(const QuadRefinement& refinement, const T* src, T* dst) const {
    const QuadTopology& mesh = refinement.GetParent();
    const int numVertices = mesh.GetNumVertices();
    const int numEdges = mesh.GetNumEdges();
    const int numFaces = mesh.GetNumFaces();
    const int firstEdgeChild = refinement.GetFirstChildVertexFromEdges();
    const int firstFaceChild = refinement.GetFirstChildVertexFromFaces();
    std::exception_ptr error;
#pragma omp parallel
    {
        Terms terms;
#pragma omp for schedule(static)
        for (int v = 0; v < numVertices; ++v) {
            dst[v].Clear();
            dst[v].AddWithWeight(src[v], 1.0); // interpolatory
        }
        // Edge points from the parent's vertices.
#pragma omp for schedule(dynamic, 1024)
        for (int e = 0; e < numEdges; ++e) {
            try {
                const auto ev = mesh.GetEdgeVertices(e);
                terms.clear();
                terms.emplace_back(ev[0], _a0);
                terms.emplace_back(ev[1], _a0);
                AddBehind(mesh, ev[0], e, _c, _a1, terms);
                AddBehind(mesh, ev[1], e, _c, _a1, terms);
                Merge(terms);
                T& out = dst[firstEdgeChild + e];
                out.Clear();
                for (const auto& t : terms) {
                    out.AddWithWeight(src[t.first], t.second);
                }
            } catch (...) {
#pragma omp critical
                if (!error) {
                    error = std::current_exception();
                }
            }
        }
        // Face points from the new edge points: the mean of the two directions.
#pragma omp for schedule(static)
        for (int f = 0; f < numFaces; ++f) {
            const int* fe = mesh.GetFaceEdges(f);
            // The edge point across local edge k, on the line through the face, or -1.
            auto across = [&](int k) {
                if (!mesh.HasFaceNeighbor(f, k) || mesh.IsEdgeSharp(fe[k])) {
                    return -1;
                }
                const int g = mesh.GetFaceNeighbor(f, k);
                return firstEdgeChild +
                       mesh.GetFaceEdges(g)[(mesh.GetFaceNeighborEdge(f, k) + 2) & 3];
            };
            terms.clear();
            for (int direction = 0; direction < 2; ++direction) {
                const int k0 = direction, k1 = direction + 2;
                const int e0 = firstEdgeChild + fe[k0], e1 = firstEdgeChild + fe[k1];
                const int before = across(k0), after = across(k1);
                // E_-1 = 2 E_0 - E_1 and E_2 = 2 E_1 - E_0 where the line ends.
                double w0 = _a0, w1 = _a0;
                if (before >= 0) {
                    terms.emplace_back(before, 0.5 * _a1);
                } else {
                    w0 += 2 * _a1;
                    w1 -= _a1;
                }
                if (after >= 0) {
                    terms.emplace_back(after, 0.5 * _a1);
                } else {
                    w1 += 2 * _a1;
                    w0 -= _a1;
                }
                terms.emplace_back(e0, 0.5 * w0);
                terms.emplace_back(e1, 0.5 * w1);
            }
            Merge(terms);
            T& out = dst[firstFaceChild + f];
            out.Clear();
            for (const auto& t : terms) {
                out.AddWithWeight(dst[t.first], t.second);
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
