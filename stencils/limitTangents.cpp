#include "isubd/stencils/limitTangents.h"

#include "isubd/stencils/refineLevel.h"
#include "isubd/stencils/scheme.h"
#include "isubd/stencils/starPatch.h"
#include "isubd/topology/quadRefinement.h"
#include "isubd/topology/quadTopology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

namespace isubd {
namespace stencils {

using topology::QuadTopology;

namespace {

constexpr double kPi = 3.14159265358979323846;

using Label = std::tuple<int, int, int>;

// The local subdivision matrix over the labels within `rings` of a model fan: rows the
// fine labels, columns the coarse ones, the same list for both.
struct LocalMatrix {
    std::vector<Label> labels;
    std::map<Label, int> index;
    std::vector<double> entries; // row-major
    int size = 0;

    double operator()(int r, int c) const { return entries[std::size_t(r) * size + c]; }
};

LocalMatrix BuildLocalMatrix(const Scheme& scheme, int wedges, bool closed, int rings) {
    const int n = scheme.GetArity(0);
    if (scheme.GetArity(1) != n) {
        throw std::invalid_argument("fan masks are derived for schemes of one arity");
    }
    StarPatch coarse(wedges, rings + 4, closed);
    const topology::MeshTopology patch = coarse.Build();
    QuadTopology level0 = QuadTopology::Create(patch.numVertices, patch.faceVertices);
    scheme.Prepare(level0);
    const topology::QuadRefinement refinement(level0, n, n);
    std::vector<SparseStencil<double>> src(std::size_t(level0.GetNumVertices()));
    for (int i = 0; i < level0.GetNumVertices(); ++i) {
        src[std::size_t(i)] = SparseStencil<double>::Control(i);
    }
    std::vector<SparseStencil<double>> dst(std::size_t(refinement.GetNumChildVertices()));
    RefineLevel(scheme, refinement, src.data(), dst.data());

    LocalMatrix m;
    const StarPatch labels(wedges, rings, closed);
    for (int s = 0; s < wedges; ++s) {
        for (int a = 0; a <= rings; ++a) {
            for (int b = 0; b <= rings; ++b) {
                const Label label = labels.Label(s, a, b);
                if (m.index.emplace(label, static_cast<int>(m.labels.size())).second) {
                    m.labels.push_back(label);
                }
            }
        }
    }
    m.size = static_cast<int>(m.labels.size());
    std::vector<int> column(std::size_t(level0.GetNumVertices()), -1);
    for (const auto& entry : m.index) {
        const auto [s, a, b] = entry.first;
        column[std::size_t(coarse.Id(s, a, b))] = entry.second;
    }
    m.entries.assign(std::size_t(m.size) * m.size, 0.0);
    const int R = coarse.GetRings();
    for (int v = 0; v < refinement.GetNumChildVertices(); ++v) {
        const topology::QuadRefinement::Home home = refinement.GetChildVertexHome(v);
        if (home.face < 0) {
            continue;
        }
        const int s = home.face / (R * R);
        const int a0 = (home.face / R) % R, b0 = home.face % R;
        const auto it = m.index.find(labels.Label(s, n * a0 + home.a, n * b0 + home.b));
        if (it == m.index.end()) {
            continue;
        }
        for (const auto& e : dst[std::size_t(v)].GetEntries()) {
            const int c = column[std::size_t(e.first)];
            if (c < 0) {
                throw std::invalid_argument("the scheme's stencils reach beyond the model fan");
            }
            m.entries[std::size_t(it->second) * m.size + c] += e.second;
        }
    }
    return m;
}

double MaxAbs(const std::vector<double>& x) {
    double m = 0;
    for (double v : x) {
        m = std::max(m, std::abs(v));
    }
    return m;
}

// Power iteration of a left (row) or right (column) vector, with the eigenvalue 1 taken
// out every step: its left eigenvector is the centre (the scheme interpolates), its right
// one the constants (affine invariance). Returns the eigenvalue; x ends normalised.
double Iterate(const LocalMatrix& m, int centre, bool left, std::vector<double>& x,
               bool* converged) {
    double lambda = 0;
    *converged = false;
    std::vector<double> y(x.size());
    for (int step = 0; step < 1000; ++step) {
        std::fill(y.begin(), y.end(), 0.0);
        for (int r = 0; r < m.size; ++r) {
            for (int c = 0; c < m.size; ++c) {
                const double w = m(r, c);
                if (w != 0) {
                    if (left) {
                        y[c] += x[r] * w;
                    } else {
                        y[r] += w * x[c];
                    }
                }
            }
        }
        if (left) {
            double sum = 0;
            for (double v : y) {
                sum += v;
            }
            y[centre] -= sum;
        } else {
            const double constant = y[centre];
            for (double& v : y) {
                v -= constant;
            }
        }
        double dot = 0, norm = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            dot += y[i] * x[i];
            norm += x[i] * x[i];
        }
        lambda = dot / norm;
        const double scale = MaxAbs(y) * (lambda < 0 ? -1 : 1);
        double change = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            y[i] /= scale;
            change = std::max(change, std::abs(y[i] - x[i]));
        }
        x.swap(y);
        if (change < 1e-13) {
            *converged = true;
            break;
        }
    }
    return lambda;
}

// The position of a label on the regular model fan (spokes at angles theta_s): a start
// vector for the right iteration.
std::array<double, 2> ModelPosition(const Label& label, int wedges, bool closed) {
    const auto [s, a, b] = label;
    const double turn = closed ? 2 * kPi / wedges : kPi / wedges;
    return {a * std::cos(s * turn) + b * std::cos((s + 1) * turn),
            a * std::sin(s * turn) + b * std::sin((s + 1) * turn)};
}

// One mode: left and right vectors from the model's coordinate `axis`, normalised so that
// the right one equals that coordinate at spoke point `spoke` and left . right = 1.
std::vector<FanMasks::Weight> SolveMode(const LocalMatrix& m, int wedges, bool closed, int axis,
                                        int spoke, double* lambda, bool* converged) {
    const int centre = m.index.at(Label{0, 0, 0});
    std::vector<double> left(std::size_t(m.size), 0.0), right(std::size_t(m.size), 0.0);
    for (int i = 0; i < m.size; ++i) {
        const auto [s, a, b] = m.labels[std::size_t(i)];
        const std::array<double, 2> p = ModelPosition(m.labels[std::size_t(i)], wedges, closed);
        right[std::size_t(i)] = p[axis];
        if (a == 1 && b == 0) {
            left[std::size_t(i)] = p[axis];
        }
    }
    double sum = 0;
    for (double v : left) {
        sum += v;
    }
    left[std::size_t(centre)] -= sum;
    bool leftConverged = false, rightConverged = false;
    *lambda = Iterate(m, centre, true, left, &leftConverged);
    Iterate(m, centre, false, right, &rightConverged);
    *converged = leftConverged && rightConverged;

    const Label at{spoke, 1, 0};
    const double target = ModelPosition(at, wedges, closed)[axis];
    const double rightScale = target / right[std::size_t(m.index.at(at))];
    double dot = 0;
    for (int i = 0; i < m.size; ++i) {
        dot += left[std::size_t(i)] * right[std::size_t(i)] * rightScale;
    }
    const double largest = MaxAbs(left) / std::abs(dot);
    std::vector<FanMasks::Weight> out;
    for (int i = 0; i < m.size; ++i) {
        const double w = left[std::size_t(i)] / dot;
        if (std::abs(w) > 1e-13 * largest) {
            const auto [s, a, b] = m.labels[std::size_t(i)];
            out.push_back({s, a, b, w});
        }
    }
    return out;
}

int MaskRings(const std::vector<FanMasks::Weight>& mask) {
    int rings = 0;
    for (const FanMasks::Weight& w : mask) {
        rings = std::max({rings, w.a, w.b});
    }
    return rings;
}

} // namespace

FanMasks ComputeFanMasks(const Scheme& scheme, int wedges, bool closed, int rings) {
    if (wedges < (closed ? 3 : 2) || rings < 2) {
        throw std::invalid_argument("fan masks need at least 3 faces around an interior vertex, "
                                    "2 on a boundary, and 2 rings");
    }
    const LocalMatrix m = BuildLocalMatrix(scheme, wedges, closed, rings);
    FanMasks out;
    out.wedges = wedges;
    out.closed = closed;
    bool convergedU = true, convergedV = false;
    double lambdaV = 0;
    if (closed) {
        double lambdaU = 0;
        out.du = SolveMode(m, wedges, closed, 0, 0, &lambdaU, &convergedU);
        // The sine mode is normalised at the spoke nearest a quarter turn.
        const int quarter = std::max(1, static_cast<int>(std::lround(wedges / 4.0)));
        out.dv = SolveMode(m, wedges, closed, 1, quarter, &lambdaV, &convergedV);
    } else {
        const int middle = std::max(1, static_cast<int>(std::lround(wedges / 2.0)));
        out.dv = SolveMode(m, wedges, closed, 1, middle, &lambdaV, &convergedV);
    }
    out.lambda = lambdaV;
    out.converged = convergedU && convergedV;
    out.rings = std::max(MaskRings(out.du), MaskRings(out.dv));
    return out;
}

namespace {

// A cell of a wedge's grid: a face and its local edge that points away from the spoke
// the wedge starts at (direction a); direction b is the next edge counter-clockwise.
struct Cell {
    int face, edge;
};

bool Step(const QuadTopology& mesh, Cell& cell, bool alongA) {
    const int k = alongA ? cell.edge : (cell.edge + 1) % 4;
    if (!mesh.HasFaceNeighbor(cell.face, k)) {
        return false;
    }
    const int entry = mesh.GetFaceNeighborEdge(cell.face, k);
    cell.face = mesh.GetFaceNeighbor(cell.face, k);
    cell.edge = alongA ? (entry + 2) % 4 : (entry + 1) % 4;
    return true;
}

} // namespace

bool AddFanMasks(const QuadTopology& mesh, int v, int firstWedge, const FanMasks& fan, double scale,
                 LimitTangents& out) {
    const int faces = mesh.GetNumVertexFaces(v);
    const int wedges = fan.wedges, rings = fan.rings;
    if (wedges > faces) {
        return false;
    }
    // The vertex at point (a, b) of wedge s, walked once for both masks.
    const std::size_t side = static_cast<std::size_t>(rings) + 1;
    const auto cellOf = [side](int s, int a, int b) {
        return (static_cast<std::size_t>(s) * side + static_cast<std::size_t>(a)) * side +
               static_cast<std::size_t>(b);
    };
    // Reused across calls: a level's worth of vertices each asks for one.
    thread_local std::vector<int> grid;
    grid.assign(static_cast<std::size_t>(wedges) * side * side, -1);
    for (int s = 0; s < wedges; ++s) {
        const int i = (firstWedge + s) % faces;
        Cell row{mesh.GetVertexFace(v, i), (mesh.GetVertexFaceCorner(v, i) + 1) % 4};
        for (int a = 0; a < rings; ++a) {
            if (a > 0 && !Step(mesh, row, true)) {
                return false;
            }
            Cell cell = row;
            for (int b = 0; b < rings; ++b) {
                if (b > 0 && !Step(mesh, cell, false)) {
                    return false;
                }
                const int* fv = mesh.GetFaceVertices(cell.face);
                const int k = cell.edge;
                const int corners[4][3] = {{a, b, fv[(k + 3) % 4]},
                                           {a + 1, b, fv[k]},
                                           {a + 1, b + 1, fv[(k + 1) % 4]},
                                           {a, b + 1, fv[(k + 2) % 4]}};
                for (const auto& corner : corners) {
                    int& slot = grid[cellOf(s, corner[0], corner[1])];
                    if (slot < 0) {
                        slot = corner[2];
                    }
                }
            }
        }
    }
    auto vertexOf = [&](const FanMasks::Weight& w) {
        if (w.a == 0 && w.b == 0) {
            return v;
        }
        if (w.s < wedges) {
            return grid[cellOf(w.s, w.a, w.b)];
        }
        // The last spoke of an open fan: point (0, a) of the wedge before it.
        return w.b == 0 && w.s == wedges ? grid[cellOf(w.s - 1, 0, w.a)] : -1;
    };
    // Appended in place, and taken back if a mask reads a vertex the walk did not reach.
    const std::size_t duSize = out.du.size(), dvSize = out.dv.size();
    out.du.reserve(duSize + fan.du.size());
    out.dv.reserve(dvSize + fan.dv.size());
    for (int d = 0; d < 2; ++d) {
        for (const FanMasks::Weight& w : d == 0 ? fan.du : fan.dv) {
            const int vertex = vertexOf(w);
            if (vertex < 0) {
                out.du.resize(duSize);
                out.dv.resize(dvSize);
                return false;
            }
            (d == 0 ? out.du : out.dv).emplace_back(vertex, w.weight * scale);
        }
    }
    return true;
}

std::vector<int> WalkLine(const QuadTopology& mesh, int v, int ringEdge, int count,
                          const std::function<int(int, int)>& next) {
    std::vector<int> line;
    int w = v, edge = mesh.GetVertexEdge(v, ringEdge);
    while (static_cast<int>(line.size()) < count && edge >= 0) {
        const auto ev = mesh.GetEdgeVertices(edge);
        w = ev[0] == w ? ev[1] : ev[0];
        line.push_back(w);
        if (w == v) {
            break; // a closed line shorter than the mask
        }
        edge = next(w, edge);
    }
    return line;
}

int GetOppositeEdge(const QuadTopology& mesh, int w, int edge) {
    if (mesh.IsVertexBoundary(w) || mesh.GetNumVertexEdges(w) != 4) {
        return -1;
    }
    for (int i = 0; i < 4; ++i) {
        if (mesh.GetVertexEdge(w, i) == edge) {
            return mesh.GetVertexEdge(w, (i + 2) % 4);
        }
    }
    return -1;
}

bool AddLineMask(const std::vector<double>& mask, const std::vector<int>& backward, int v,
                 const std::vector<int>& forward, double scale, TangentTerms& out) {
    const int h = static_cast<int>(mask.size() - 1) / 2;
    if (static_cast<int>(backward.size()) < h || static_cast<int>(forward.size()) < h) {
        return false;
    }
    out.emplace_back(v, mask[static_cast<std::size_t>(h)] * scale);
    const std::size_t centre = static_cast<std::size_t>(h);
    for (std::size_t i = 1; i <= centre; ++i) {
        out.emplace_back(forward[i - 1], mask[centre + i] * scale);
        out.emplace_back(backward[i - 1], mask[centre - i] * scale);
    }
    return true;
}

LimitTangents GetRingTangents(const QuadTopology& mesh, int v, double openAngle) {
    LimitTangents t;
    const int spokes = mesh.GetNumVertexEdges(v);
    if (spokes == 0) {
        return t;
    }
    const bool open = mesh.IsVertexBoundary(v);
    const int faces = mesh.GetNumVertexFaces(v);
    double cc = 0, ss = 0;
    std::vector<std::array<double, 2>> trig;
    for (int j = 0; j < spokes; ++j) {
        const double theta = open ? openAngle * j / std::max(1, faces) : 2 * kPi * j / spokes;
        trig.push_back({std::cos(theta), std::sin(theta)});
        cc += trig.back()[0] * trig.back()[0];
        ss += trig.back()[1] * trig.back()[1];
    }
    for (int j = 0; j < spokes; ++j) {
        const auto ev = mesh.GetEdgeVertices(mesh.GetVertexEdge(v, j));
        const int q = ev[0] == v ? ev[1] : ev[0];
        for (int d = 0; d < 2; ++d) {
            const double w = trig[std::size_t(j)][d] / (d == 0 ? cc : ss);
            if (std::abs(w) > 1e-15) {
                TangentTerms& terms = d == 0 ? t.du : t.dv;
                terms.emplace_back(q, w);
                terms.emplace_back(v, -w);
            }
        }
    }
    Compact(t.du);
    Compact(t.dv);
    return t;
}

LimitTangents GetGridTangents(const QuadTopology& mesh, int v,
                              const std::vector<double> (&masks)[2]) {
    const int faces = mesh.GetNumVertexFaces(v);
    if (faces == 4 && !mesh.IsVertexBoundary(v)) {
        LimitTangents t;
        t.duClass = mesh.GetEdgeDirection(mesh.GetVertexEdge(v, 0));
        t.dvClass = mesh.GetEdgeDirection(mesh.GetVertexEdge(v, 1));
        auto straight = [&](int w, int edge) { return GetOppositeEdge(mesh, w, edge); };
        bool ok = true;
        for (int d = 0; d < 2 && ok; ++d) {
            const std::vector<double>& mask = masks[d == 0 ? t.duClass : t.dvClass];
            const int h = static_cast<int>(mask.size() - 1) / 2;
            ok = AddLineMask(mask, WalkLine(mesh, v, d + 2, h, straight), v,
                             WalkLine(mesh, v, d, h, straight), 1.0, d == 0 ? t.du : t.dv);
        }
        if (ok) {
            Compact(t.du);
            Compact(t.dv);
            t.exact = true;
            return t;
        }
    }
    LimitTangents t = GetRingTangents(mesh, v, faces == 1 ? kPi / 2 : kPi);
    if (mesh.GetNumVertexEdges(v) > 1) {
        t.duClass = mesh.GetEdgeDirection(mesh.GetVertexEdge(v, 0));
        t.dvClass = mesh.GetEdgeDirection(mesh.GetVertexEdge(v, 1));
    }
    return t;
}

void Compact(TangentTerms& terms) {
    std::sort(terms.begin(), terms.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    // Merged in place: repeats summed in sorted order, then small weights dropped.
    std::size_t merged = 0;
    for (std::size_t i = 0; i < terms.size(); ++i) {
        if (merged > 0 && terms[merged - 1].first == terms[i].first) {
            terms[merged - 1].second += terms[i].second;
        } else {
            terms[merged++] = terms[i];
        }
    }
    double largest = 0;
    for (std::size_t i = 0; i < merged; ++i) {
        largest = std::max(largest, std::abs(terms[i].second));
    }
    terms.resize(merged);
    terms.erase(std::remove_if(
                    terms.begin(), terms.end(),
                    [largest](const auto& t) { return !(std::abs(t.second) > 1e-14 * largest); }),
                terms.end());
}

} // namespace stencils
} // namespace isubd
