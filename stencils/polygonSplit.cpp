#include "isubd/stencils/polygonSplit.h"

#include "isubd/stencils/terms.h"
#include "isubd/stencils/virtualPoint.h"
#include "isubd/topology/halfEdges.h"
#include "isubd/topology/nonManifold.h"
#include "isubd/topology/parallel.h"
#include "isubd/topology/quadTopology.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <unordered_map>
#include <utility>
#include <vector>

namespace isubd {
namespace stencils {

namespace {

using internal::Terms;
using topology::CompressedRows;
using topology::internal::EdgeKey;

constexpr double kPi = 3.14159265358979323846;
constexpr double kInfinite = topology::QuadTopology::kInfiniteSharpness;

using internal::Add;

void Add(Terms& out, const Terms& in, double scale) {
    for (const auto& t : in) {
        out.emplace_back(t.first, scale * t.second);
    }
}

using internal::Merge;

// The manifold polygon mesh the rules read, as half-edges: corner i of a face starts the
// half-edge from fv[i] to fv[next[i]]; twin[i] is the opposite half-edge, -1 on a boundary.
struct HalfEdgeMesh {
    int numVertices = 0;
    std::vector<int> offsets, fv, face, next, prev, twin;
    std::vector<double> edgeSharpness;     // per half-edge, equal on twins
    std::vector<double> vertexSharpness;   // per vertex
    std::vector<std::vector<int>> corners; // per vertex, its corners

    int FaceSize(int f) const { return offsets[f + 1] - offsets[f]; }
    int CornerFaceSize(int i) const { return FaceSize(face[i]); }
    // One half-edge per edge names it.
    int EdgeId(int i) const { return twin[i] >= 0 ? std::min(i, twin[i]) : i; }
};

// `split` is SplitLinear's of the same faces: corner i's edge is its point
// split.mesh.faceVertices[4 i + 1], which groups the corners by edge without a hash.
HalfEdgeMesh BuildHalfEdges(const topology::MeshTopology& mesh, const topology::SplitMesh& split) {
    HalfEdgeMesh m;
    m.numVertices = mesh.numVertices;
    m.fv = mesh.faceVertices;
    const int numFaces = mesh.GetNumFaces();
    m.offsets.assign(numFaces + 1, 0);
    for (int f = 0; f < numFaces; ++f) {
        m.offsets[f + 1] = m.offsets[f] + mesh.faceSizes[f];
    }
    const int numCorners = m.offsets.back();
    m.face.resize(numCorners);
    m.next = topology::internal::NextCorners(m.offsets);
    m.prev.resize(numCorners);
    m.twin.assign(numCorners, -1);
    m.corners.resize(mesh.numVertices);
    for (int f = 0; f < numFaces; ++f) {
        for (int i = m.offsets[f]; i < m.offsets[f + 1]; ++i) {
            m.face[i] = f;
            m.prev[m.next[i]] = i;
            m.corners[m.fv[i]].push_back(i);
        }
    }
    // The corners of each edge, in corner order.
    const int numPoints = split.rows.GetNumRows();
    std::vector<int> edgeStart(std::size_t(numPoints) + 1, 0), edgeCorners(numCorners);
    for (int i = 0; i < numCorners; ++i) {
        ++edgeStart[split.mesh.faceVertices[4 * i + 1] + 1];
    }
    std::partial_sum(edgeStart.begin(), edgeStart.end(), edgeStart.begin());
    std::vector<int> fill(edgeStart.begin(), edgeStart.end() - 1);
    for (int i = 0; i < numCorners; ++i) {
        edgeCorners[fill[split.mesh.faceVertices[4 * i + 1]]++] = i;
    }
    // An edge is interior when two faces traverse it in opposite directions; any other
    // use (a third face, the same direction) leaves all its uses boundaries. The uses of an
    // input edge are one edge of `mesh` unless the cut gave them different vertices.
    std::vector<char> bad(numCorners, 0);
    for (int e = 0; e < numPoints; ++e) {
        for (int u = edgeStart[e]; u < edgeStart[e + 1]; ++u) {
            const int i = edgeCorners[u];
            const std::uint64_t key = EdgeKey(m.fv[i], m.fv[m.next[i]]);
            int j = -1;
            for (int w = edgeStart[e]; w < u && j < 0; ++w) {
                const int k = edgeCorners[w];
                j = EdgeKey(m.fv[k], m.fv[m.next[k]]) == key ? k : -1;
            }
            if (j < 0) {
                continue;
            }
            if (m.twin[j] < 0 && !bad[j] && m.fv[j] == m.fv[m.next[i]]) {
                m.twin[i] = j;
                m.twin[j] = i;
            } else {
                if (m.twin[j] >= 0) {
                    bad[m.twin[j]] = 1;
                    m.twin[m.twin[j]] = -1;
                    m.twin[j] = -1;
                }
                bad[i] = bad[j] = 1;
            }
        }
    }
    m.edgeSharpness.assign(numCorners, 0.0);
    m.vertexSharpness.assign(mesh.numVertices, 0.0);
    return m;
}

// How one evaluation of the level's rules sees the tags (as in lagrangeFourPointBehind.h): sharp at
// s >= 1, and at any s > 0 in the sharp evaluation of a level with fractional tags.
struct TagView {
    const HalfEdgeMesh& m;
    bool fractionalSharp;

    bool Sharp(double s) const { return s >= 1.0 || (fractionalSharp && s > 0.0); }
    // The edge of half-edge i is a boundary or crease curve edge.
    bool IsCurve(int i) const { return m.twin[i] < 0 || Sharp(m.edgeSharpness[i]); }
    bool IsCorner(int v) const { return Sharp(m.vertexSharpness[v]); }
};

// The rules of the split level over a HalfEdgeMesh, for one view of the tags.
class SplitRules {
public:
    SplitRules(const HalfEdgeMesh& m, bool fractionalSharp, double omega)
        : _m(m)
        , _tags{m, fractionalSharp}
        , _omega(omega)
        , _a0((8.0 + omega) / 16.0)
        , _a1(-omega / 16.0) {
        _curveCount.assign(m.numVertices, 0);
        _boundary.assign(m.numVertices, 0);
        for (int v = 0; v < m.numVertices; ++v) {
            for (int i : m.corners[v]) {
                _curveCount[v] += _tags.IsCurve(i) + (m.twin[m.prev[i]] < 0);
                _boundary[v] |= m.twin[i] < 0 || m.twin[m.prev[i]] < 0;
            }
        }
        // Zorin's one-sided weights, for each interior valence of 5 or more there is.
        _zorin.resize(m.corners.size());
        for (const std::vector<int>& ring : m.corners) {
            const std::size_t k = ring.size();
            if (k >= 5 && _zorin.size() > k && _zorin[k].empty()) {
                for (std::size_t j = 0; j < k; ++j) {
                    const double t = 2 * kPi * double(j) / double(k);
                    _zorin[k].push_back((0.25 + std::cos(t) + 0.5 * std::cos(2 * t)) / double(k));
                }
            }
        }
        // Each vertex's points behind it, a sector at a time (a vertex writes its own
        // corners only); then the edge points, which read them.
        _behind.resize(m.fv.size());
#pragma omp parallel for schedule(dynamic, 256) if (m.numVertices >= topology::kMinParallelItems)
        for (int v = 0; v < m.numVertices; ++v) {
            SetBehind(v);
        }
        _edgeRows = internal::BuildRows(static_cast<int>(m.fv.size()), [this](int i, Terms& out) {
            if (_m.EdgeId(i) == i) {
                EdgePoint(i, out);
            }
        });
    }

    CompressedRows::Row GetEdgeRow(int i) const {
        return _edgeRows.GetRow(_m.EdgeId(i));
    }
    void FacePoint(int f, Terms& out) const;

private:
    bool EndsCurve(int v) const {
        return _curveCount[v] != 2 || _tags.IsCorner(v) ||
               (_boundary[v] && _m.corners[v].size() == 1);
    }
    // An interior vertex of valence 3 or more with triangles only and no curve edge: the
    // modified butterfly's domain.
    bool IsTriangleInterior(int v) const {
        if (_curveCount[v] != 0 || _m.corners[v].size() < 3) {
            return false;
        }
        for (int i : _m.corners[v]) {
            if (_m.CornerFaceSize(i) != 3) {
                return false;
            }
        }
        return true;
    }
    // Across the edge of half-edge i (not a curve edge), the corner at the same vertex.
    int Clockwise(int c) const {
        return _tags.IsCurve(c) ? -1 : _m.next[_m.twin[c]];
    }
    int CounterClockwise(int c) const {
        return _tags.IsCurve(_m.prev[c]) ? -1 : _m.twin[_m.prev[c]];
    }
    std::vector<int> Sector(int c) const;

    void EdgePoint(int i, Terms& out) const;
    void CurveEdgePoint(int i, Terms& out) const;
    void AddBehindOnCurve(int v, int i, Terms& out) const;
    void SetBehind(int v);
    void SetKobbeltBehind(const std::vector<int>& sector);
    void SetFittedBehind(const std::vector<int>& sector);
    void AddOneSidedButterfly(int c, double scale, Terms& out) const;
    void Butterfly(int i, Terms& out) const;

    const HalfEdgeMesh& _m;
    TagView _tags;
    double _omega, _a0, _a1;
    std::vector<int> _curveCount;
    std::vector<char> _boundary;
    // At each corner c starting an interior edge: the point behind fv[c] on the line from
    // the edge's other end (where a Kobbelt-type rule reads it).
    std::vector<Terms> _behind;
    CompressedRows _edgeRows; // at each edge's EdgeId
    std::vector<std::vector<double>> _zorin;
};

// The corners at c's vertex between the curve edges around c, counter-clockwise; the whole
// ring when no curve edge bounds it.
std::vector<int> SplitRules::Sector(int c) const {
    int start = c;
    for (int k = Clockwise(c); k >= 0 && k != c; k = Clockwise(k)) {
        start = k;
    }
    std::vector<int> sector = {start};
    for (int k = CounterClockwise(start); k >= 0 && k != start; k = CounterClockwise(k)) {
        sector.push_back(k);
    }
    return sector;
}

// The 4-point rule along a boundary or crease curve.
void SplitRules::CurveEdgePoint(int i, Terms& out) const {
    const int a = _m.fv[i], b = _m.fv[_m.next[i]];
    out.emplace_back(a, _a0);
    out.emplace_back(b, _a0);
    AddBehindOnCurve(a, i, out);
    AddBehindOnCurve(b, i, out);
}

// The curve point behind v on the curve through half-edge i's edge: the next curve vertex,
// or 2v - w where the curve ends (w the edge's other end).
void SplitRules::AddBehindOnCurve(int v, int i, Terms& out) const {
    const int edge = _m.EdgeId(i);
    const int w = _m.fv[i] == v ? _m.fv[_m.next[i]] : _m.fv[i];
    if (!EndsCurve(v)) {
        for (int c : _m.corners[v]) {
            if (_tags.IsCurve(c) && _m.EdgeId(c) != edge) {
                out.emplace_back(_m.fv[_m.next[c]], _a1);
                return;
            }
            const int in = _m.prev[c];
            if (_m.twin[in] < 0 && _m.EdgeId(in) != edge) {
                out.emplace_back(_m.fv[in], _a1);
                return;
            }
        }
    }
    out.emplace_back(v, 2 * _a1);
    out.emplace_back(w, -_a1);
}

void SplitRules::EdgePoint(int i, Terms& out) const {
    if (_tags.IsCurve(i)) {
        CurveEdgePoint(i, out);
        return;
    }
    const int a = _m.fv[i], b = _m.fv[_m.next[i]], t = _m.twin[i];
    if (IsTriangleInterior(a) && IsTriangleInterior(b)) {
        if (_m.corners[a].size() == 6 && _m.corners[b].size() == 6) {
            Butterfly(i, out);
            return;
        }
        // Zorin et al.: the one-sided rule of each irregular end, averaged; blended with
        // the midpoint by omega (omega = 1 is theirs, 0 the linear split).
        out.emplace_back(a, 0.5 * (1 - _omega));
        out.emplace_back(b, 0.5 * (1 - _omega));
        const bool irregularA = _m.corners[a].size() != 6, irregularB = _m.corners[b].size() != 6;
        const double share = _omega / (irregularA + irregularB);
        if (irregularA) {
            AddOneSidedButterfly(i, share, out);
        }
        if (irregularB) {
            AddOneSidedButterfly(t, share, out);
        }
        return;
    }
    out.emplace_back(a, _a0);
    out.emplace_back(b, _a0);
    Add(out, _behind[i], _a1);
    Add(out, _behind[t], _a1);
}

// The 8-point butterfly 1/2 (a + b) + 2w (c + d) - w (e + f + g + h), w = omega/16: c, d
// the apexes of the edge's triangles, e..h those of the triangles across their other edges.
void SplitRules::Butterfly(int i, Terms& out) const {
    const double w = _omega / 16.0;
    out.emplace_back(_m.fv[i], 0.5);
    out.emplace_back(_m.fv[_m.next[i]], 0.5);
    for (int h : {i, _m.twin[i]}) {
        const int n1 = _m.next[h], n2 = _m.next[n1];
        out.emplace_back(_m.fv[n2], 2 * w);
        for (int side : {n1, n2}) {
            out.emplace_back(_m.fv[_m.prev[_m.twin[side]]], -w);
        }
    }
}

// Zorin, Schroeder and Sweldens' rule at the irregular end v = fv[c] of the edge of
// half-edge c (valence k, neighbours q_j counter-clockwise from the edge's other end):
// 3/4 v + sum s_j q_j, scaled, appended to out.
void SplitRules::AddOneSidedButterfly(int c, double scale, Terms& out) const {
    const int k = static_cast<int>(_m.corners[_m.fv[c]].size());
    out.emplace_back(_m.fv[c], 0.75 * scale);
    int corner = c;
    for (int j = 0; j < k; ++j, corner = CounterClockwise(corner)) {
        double s;
        if (k == 3) {
            s = j == 0 ? 5.0 / 12.0 : -1.0 / 12.0;
        } else if (k == 4) {
            s = j == 0 ? 3.0 / 8.0 : (j == 2 ? -1.0 / 8.0 : 0.0);
        } else {
            s = _zorin[k][j];
        }
        out.emplace_back(_m.fv[_m.next[corner]], s * scale);
    }
}

// The points behind v for every interior edge at v, one sector at a time; none where
// every edge at v takes the butterfly family (both ends interior with triangles only).
void SplitRules::SetBehind(int v) {
    bool needed = !IsTriangleInterior(v);
    for (std::size_t k = 0; k < _m.corners[v].size() && !needed; ++k) {
        needed = !IsTriangleInterior(_m.fv[_m.next[_m.corners[v][k]]]);
    }
    if (!needed) {
        return;
    }
    for (int c : _m.corners[v]) {
        if (_tags.IsCurve(c) || !_behind[c].empty()) {
            continue;
        }
        const std::vector<int> sector = Sector(c);
        const bool quads = std::all_of(sector.begin(), sector.end(),
                                       [&](int k) { return _m.CornerFaceSize(k) == 4; });
        if (quads) {
            SetKobbeltBehind(sector);
        } else {
            SetFittedBehind(sector);
        }
    }
}

// docs/kobbelt.md sections 2 and 3 on a sector of quads: 2v - m at a vertex with curve
// edges, the opposite neighbour at valence 4, else the virtual point.
void SplitRules::SetKobbeltBehind(const std::vector<int>& sector) {
    const int v = _m.fv[sector[0]];
    const int n = static_cast<int>(sector.size());
    auto q = [&](int j) { return _m.fv[_m.next[sector[((j % n) + n) % n]]]; };
    auto r = [&](int j) { return _m.fv[_m.next[_m.next[sector[((j % n) + n) % n]]]]; };
    std::vector<int> neighbours; // the interior edges of a bounded sector: all but the first
    for (int j = 1; j < n && _curveCount[v] > 0; ++j) {
        neighbours.push_back(q(j));
    }
    for (int j = 0; j < n; ++j) {
        Terms& out = _behind[sector[j]];
        if (_tags.IsCurve(sector[j])) {
            continue;
        } else if (_curveCount[v] > 0) {
            internal::AddSectorReflection(v, neighbours, 1.0, out);
        } else if (n == 4) {
            out.emplace_back(q(j + 2), 1.0);
        } else {
            internal::AddVirtualPoint(n, j, _omega / (8.0 + _omega), 1.0, q, r, out);
        }
    }
}

// A sector's faces laid out around their vertex as regular polygons with unit edges: each
// face's other vertices (once each), and the angle of each corner's outgoing edge.
struct SectorLayout {
    struct Node {
        int vertex;
        double x, y;
    };
    std::vector<Node> nodes;
    std::vector<double> angles;
};

// The sum of the regular interior angles of the sector's faces.
double GetNaturalAngle(const HalfEdgeMesh& m, const std::vector<int>& sector) {
    double total = 0;
    for (int k : sector) {
        const double n = m.CornerFaceSize(k);
        total += kPi * (n - 2) / n;
    }
    return total;
}

// The layout with the angles scaled to sum to `target`.
SectorLayout LayOut(const HalfEdgeMesh& m, const std::vector<int>& sector, double target) {
    const double scale = target / GetNaturalAngle(m, sector);
    SectorLayout layout;
    double theta = 0;
    for (int k : sector) {
        const int n = m.CornerFaceSize(k);
        const double alpha = kPi * (n - 2) / n, spread = alpha * scale;
        const double d0x = std::cos(theta), d0y = std::sin(theta);
        const double d1x = std::cos(theta + spread), d1y = std::sin(theta + spread);
        // The linear map taking the regular n-gon's corner (edges at 0 and alpha) to this
        // corner (edges at theta and theta + spread).
        const double e1x = (d1x - std::cos(alpha) * d0x) / std::sin(alpha);
        const double e1y = (d1y - std::cos(alpha) * d0y) / std::sin(alpha);
        layout.angles.push_back(theta);
        double wx = 0, wy = 0;
        int corner = k;
        for (int j = 1; j < n; ++j) {
            wx += std::cos(2 * kPi * (j - 1) / n);
            wy += std::sin(2 * kPi * (j - 1) / n);
            corner = m.next[corner];
            const SectorLayout::Node node{m.fv[corner], wx * d0x + wy * e1x, wx * d0y + wy * e1y};
            const bool seen = std::any_of(
                layout.nodes.begin(), layout.nodes.end(), [&](const SectorLayout::Node& o) {
                    return o.vertex == node.vertex && std::hypot(o.x - node.x, o.y - node.y) < 1e-9;
                });
            if (!seen) {
                layout.nodes.push_back(node);
            }
        }
        theta += spread;
    }
    return layout;
}

// The least-squares quadratic through the origin's value fitted to the nodes' values,
// whose quadratic part is least where the fit is not unique (so that linear data is
// exact): f(x) - f(0) = L c_L + Q c_Q with L = (x, y), Q = (x^2, xy, y^2), c_Q = (P Q)^+ P y
// (P the projection off L's columns), c_L = L^+ (y - Q c_Q). The rows map y to c_L, c_Q.
struct QuadraticFit {
    Eigen::MatrixXd cL, cQ;

    explicit QuadraticFit(const std::vector<SectorLayout::Node>& nodes) {
        const int m = static_cast<int>(nodes.size());
        Eigen::MatrixXd L(m, 2), Q(m, 3);
        for (int i = 0; i < m; ++i) {
            const double x = nodes[i].x, y = nodes[i].y;
            L.row(i) << x, y;
            Q.row(i) << x * x, x * y, y * y;
        }
        const Eigen::MatrixXd Lplus = (L.transpose() * L).inverse() * L.transpose();
        const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(m, m) - L * Lplus;
        cQ = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(P * Q).pseudoInverse() * P;
        cL = Lplus * (Eigen::MatrixXd::Identity(m, m) - Q * cQ);
    }

    // The weights of the nodes' values (relative to the origin's) at (x, y).
    Eigen::RowVectorXd At(double x, double y) const {
        return Eigen::RowVector2d(x, y) * cL + Eigen::RowVector3d(x * x, x * y, y * y) * cQ;
    }
};

// The points behind v where its sector holds other polygons: the sector laid out as
// regular polygons (angles scaled to 2 pi around an interior vertex, pi at a smooth
// boundary or crease vertex, as they are at curve ends), the quadratic fitted to it once,
// evaluated one edge length behind v opposite each edge; a vertex lying exactly there is
// taken itself (the true grid line).
void SplitRules::SetFittedBehind(const std::vector<int>& sector) {
    const int v = _m.fv[sector[0]];
    const bool fullRing = _curveCount[v] <= 1 && !_boundary[v];
    const bool curveVertex = !fullRing && !EndsCurve(v);
    const double target = fullRing      ? 2 * kPi
                          : curveVertex ? kPi
                                        : std::min(GetNaturalAngle(_m, sector), 2 * kPi);
    const SectorLayout layout = LayOut(_m, sector, target);
    std::unique_ptr<QuadraticFit> fit;
    for (std::size_t j = 0; j < sector.size(); ++j) {
        if (_tags.IsCurve(sector[j])) {
            continue;
        }
        Terms& out = _behind[sector[j]];
        const double zx = -std::cos(layout.angles[j]), zy = -std::sin(layout.angles[j]);
        for (const SectorLayout::Node& node : layout.nodes) {
            if (std::hypot(node.x - zx, node.y - zy) < 1e-9) {
                out.emplace_back(node.vertex, 1.0);
                break;
            }
        }
        if (!out.empty()) {
            continue;
        }
        if (!fit) {
            fit = std::make_unique<QuadraticFit>(layout.nodes);
        }
        const Eigen::RowVectorXd w = fit->At(zx, zy);
        double sum = 0;
        for (std::size_t i = 0; i < layout.nodes.size(); ++i) {
            out.emplace_back(layout.nodes[i].vertex, w(Eigen::Index(i)));
            sum += w(Eigen::Index(i));
        }
        out.emplace_back(v, 1.0 - sum);
    }
}

// Kobbelt's face rule where the face and its edge neighbours are quads; otherwise
// alpha mean(E) + (1 - alpha) mean(v), alpha = 1/sin^2(pi/n): exact for quadratics on a
// regular n-gon, whose edge midpoints lie at cos(pi/n) of its circumradius. On a triangle
// with triangles across all three edges a third-harmonic term makes it exact for cubics.
void SplitRules::FacePoint(int f, Terms& out) const {
    const int begin = _m.offsets[f], n = _m.FaceSize(f);
    std::size_t size = 2 * std::size_t(n);
    bool kobbelt = n == 4, triangles = n == 3;
    for (int i = begin; i < begin + n; ++i) {
        size += 2 * std::size_t(GetEdgeRow(i).size); // Kobbelt's rule reads the edges across too
        const bool open = _tags.IsCurve(i);
        kobbelt = kobbelt && (open || _m.CornerFaceSize(_m.twin[i]) == 4);
        triangles = triangles && !open && _m.CornerFaceSize(_m.twin[i]) == 3;
    }
    out.reserve(out.size() + size);
    if (kobbelt) {
        for (int dir = 0; dir < 2; ++dir) {
            const int i0 = begin + dir, i1 = begin + dir + 2;
            const CompressedRows::Row e0 = GetEdgeRow(i0);
            const CompressedRows::Row e1 = GetEdgeRow(i1);
            Add(out, e0, 0.5 * _a0);
            Add(out, e1, 0.5 * _a0);
            for (const auto& side : {std::make_pair(i0, i1), std::make_pair(i1, i0)}) {
                if (_tags.IsCurve(side.first)) { // E_-1 = 2 E_0 - E_1
                    Add(out, GetEdgeRow(side.first), _a1);
                    Add(out, GetEdgeRow(side.second), -0.5 * _a1);
                } else {
                    const int across = _m.next[_m.next[_m.twin[side.first]]];
                    Add(out, GetEdgeRow(across), 0.5 * _a1);
                }
            }
        }
        return;
    }
    const double s = std::sin(kPi / n), alpha = 1.0 / (s * s);
    double edgeWeight = alpha / n, vertexWeight = (1 - alpha) / n;
    if (triangles) {
        // - omega/27 (mean(o) + 4 mean(E) - 5 mean(v)), o the apexes across the edges: it
        // vanishes on quadratics and cancels the r^3 cos 3 theta error of the rule above.
        edgeWeight -= _omega * 4.0 / 81.0;
        vertexWeight += _omega * 5.0 / 81.0;
        for (int i = begin; i < begin + n; ++i) {
            out.emplace_back(_m.fv[_m.prev[_m.twin[i]]], -_omega / 81.0);
        }
    }
    for (int i = begin; i < begin + n; ++i) {
        Add(out, GetEdgeRow(i), edgeWeight);
        out.emplace_back(_m.fv[i], vertexWeight);
    }
}

// The largest fractional sharpness (0 < s < 1) of the edges and the corner at each vertex.
std::vector<double> FractionalAt(const HalfEdgeMesh& m, bool* any) {
    std::vector<double> at(m.numVertices, 0.0);
    auto fractional = [](double s) { return s > 0.0 && s < 1.0 ? s : 0.0; };
    for (int v = 0; v < m.numVertices; ++v) {
        at[v] = fractional(m.vertexSharpness[v]);
        for (int i : m.corners[v]) {
            at[v] = std::max(
                {at[v], fractional(m.edgeSharpness[i]), fractional(m.edgeSharpness[m.prev[i]])});
        }
        *any = *any || at[v] > 0;
    }
    return at;
}

// The children's sharpness of a parent element of sharpness s (uniform rule).
double Decrement(double s) {
    return s >= kInfinite ? s : std::max(0.0, s - 1.0);
}

// Crease sharpness by the edge's input vertices, the last of repeated tags winning; tags
// naming vertices that do not exist are left for ApplyTags to refuse.
std::unordered_map<std::uint64_t, double> GetEdgeSharpness(const topology::MeshTopology& mesh) {
    std::unordered_map<std::uint64_t, double> sharpness;
    for (const topology::CreaseTag& t : mesh.tags.creases) {
        if (t.a >= 0 && t.a < mesh.numVertices && t.b >= 0 && t.b < mesh.numVertices) {
            sharpness[EdgeKey(t.a, t.b)] = t.sharpness > 0 ? t.sharpness : 0.0;
        }
    }
    return sharpness;
}

// The tags on the half-edges of the cut mesh: the input's, and docs/kobbelt.md section 7's
// for the cut (the copies of a fan-split vertex corners, except along an interior
// non-manifold crease; the uses of a non-manifold edge that stay joined infinitely sharp).
void SetTags(const topology::MeshTopology& mesh, const topology::ManifoldCut& cut,
             const std::unordered_map<std::uint64_t, double>& edgeSharpness, HalfEdgeMesh& m) {
    auto origin = [&](int v) { return cut.IsIdentity() ? v : cut.origin[v]; };
    for (std::size_t i = 0; i < m.fv.size(); ++i) {
        auto it = edgeSharpness.find(EdgeKey(origin(m.fv[i]), origin(m.fv[m.next[i]])));
        m.edgeSharpness[i] = it == edgeSharpness.end() ? 0.0 : it->second;
    }
    std::vector<double> cornerSharpness(mesh.numVertices, 0.0);
    for (const topology::CornerTag& t : mesh.tags.corners) {
        if (t.vertex >= 0 && t.vertex < mesh.numVertices) {
            cornerSharpness[t.vertex] = t.sharpness > 0 ? t.sharpness : 0.0;
        }
    }
    for (int v = 0; v < m.numVertices; ++v) {
        m.vertexSharpness[v] = cornerSharpness[origin(v)];
    }
    if (cut.IsIdentity()) {
        return;
    }
    for (int v = 0; v < m.numVertices; ++v) {
        if (cut.corner[std::size_t(v)]) {
            m.vertexSharpness[v] = kInfinite;
        }
    }
    std::unordered_map<std::uint64_t, char> sharp;
    for (const auto& e : cut.sharpEdges) {
        sharp[EdgeKey(e[0], e[1])] = 1;
    }
    for (std::size_t i = 0; i < m.fv.size(); ++i) {
        if (sharp.count(EdgeKey(m.fv[i], m.fv[m.next[i]]))) {
            m.edgeSharpness[i] = kInfinite;
        }
    }
}

// The rows of the split's new points over the input's vertices, in SplitLinear's
// numbering: face f's point is vertex numVertices + f, and quad i of the split (corner i's)
// holds corner i's edge point as its second vertex.
// Returned as chunks, so that the rules' own rows are freed before the table is assembled.
internal::RowChunks ComputeSplitRows(const HalfEdgeMesh& m, const topology::ManifoldCut& cut,
                                     int numVertices, double omega,
                                     const topology::SplitMesh& split) {
    bool anyFractional = false;
    const std::vector<double> fractionalAt = FractionalAt(m, &anyFractional);
    const SplitRules smooth(m, false, omega);
    std::unique_ptr<SplitRules> sharp;
    if (anyFractional) {
        sharp = std::make_unique<SplitRules>(m, true, omega);
    }
    const int numRows = split.rows.GetNumRows();
    const int numFaces = static_cast<int>(m.offsets.size()) - 1;
    // An edge's corners name the same point: the first sets it (non-manifold copies agree,
    // their curve rule reading the seam alone).
    const int numCorners = static_cast<int>(m.fv.size());
    std::vector<int> first(std::size_t(numRows), -1);
    for (int i = numCorners - 1; i >= 0; --i) {
        first[split.mesh.faceVertices[4 * i + 1]] = i;
    }
    // (1 - s) smooth + s sharp where the tags are fractional, over the input's vertices.
    auto blend = [&](Terms& out, double s, const auto& rule) {
        rule(smooth, out);
        if (sharp && s > 0) {
            const std::size_t mid = out.size();
            rule(*sharp, out);
            for (std::size_t k = 0; k < out.size(); ++k) {
                out[k].second *= k < mid ? 1 - s : s;
            }
        }
        if (!cut.IsIdentity()) {
            for (auto& t : out) {
                t.first = cut.origin[t.first];
            }
        }
        Merge(out);
    };
    return internal::ComputeRows(numRows, [&](int r, Terms& out) {
        if (r < numVertices) {
            out.emplace_back(r, 1.0);
        } else if (first[r] >= 0) {
            const int i = first[r];
            const double s = std::max(fractionalAt[m.fv[i]], fractionalAt[m.fv[m.next[i]]]);
            blend(out, s,
                  [i](const SplitRules& rules, Terms& o) { Add(o, rules.GetEdgeRow(i), 1.0); });
        } else if (r - numVertices < numFaces) {
            const int f = r - numVertices;
            double s = 0;
            for (int i = m.offsets[f]; i < m.offsets[f + 1]; ++i) {
                s = std::max(s, fractionalAt[m.fv[i]]);
            }
            blend(out, s, [f](const SplitRules& rules, Terms& o) { rules.FacePoint(f, o); });
        }
    });
}

// The split is a level: its children's sharpness, halves of an edge by the uniform rule or
// OpenSubdiv's Chaikin rule at their parent vertex (as quadRefinement.cpp), corners s - 1.
void SetChildSharpness(const topology::MeshTopology& mesh,
                       const std::unordered_map<std::uint64_t, double>& edgeSharpness,
                       topology::SplitMesh& split) {
    std::vector<std::vector<double>> semiSharpAt(mesh.numVertices);
    for (const auto& e : edgeSharpness) {
        if (e.second > 0 && e.second < kInfinite) {
            semiSharpAt[static_cast<int>(e.first & 0xffffffffu)].push_back(e.second);
            semiSharpAt[static_cast<int>(e.first >> 32)].push_back(e.second);
        }
    }
    auto chaikin = [&](double s, int vertex) {
        const std::vector<double>& at = semiSharpAt[vertex];
        if (s <= 0 || s >= kInfinite || at.size() < 2) {
            return Decrement(s);
        }
        double sum = 0;
        for (double x : at) {
            sum += x;
        }
        return std::max(0.0, 0.75 * s + 0.25 * (sum - s) / double(at.size() - 1) - 1.0);
    };
    auto inRange = [&](int v) { return v >= 0 && v < mesh.numVertices; };
    for (topology::CreaseTag& t : split.mesh.tags.creases) {
        if (inRange(t.a) == inRange(t.b)) {
            continue; // not a half (a vertex and a new point): left for validation to report
        }
        // Repeated tags repeat their halves, and the last still wins (ApplyTags).
        const double s = t.sharpness > 0 ? t.sharpness : 0.0;
        t.sharpness = mesh.tags.chaikin ? chaikin(s, inRange(t.a) ? t.a : t.b) : Decrement(s);
    }
    for (topology::CornerTag& t : split.mesh.tags.corners) {
        t.sharpness = Decrement(t.sharpness > 0 ? t.sharpness : 0.0);
    }
}

} // namespace

topology::SplitMesh SplitPolygons(const topology::MeshTopology& mesh,
                                  const topology::ManifoldCut& cut, double omega) {
    topology::SplitMesh split = topology::SplitLinear(mesh);
    HalfEdgeMesh m = BuildHalfEdges(cut.IsIdentity() ? mesh : cut.mesh, split);
    const std::unordered_map<std::uint64_t, double> edgeSharpness = GetEdgeSharpness(mesh);
    SetTags(mesh, cut, edgeSharpness, m);
    internal::RowChunks rows = ComputeSplitRows(m, cut, mesh.numVertices, omega, split);
    m = HalfEdgeMesh(); // its memory takes the table
    split.rows = internal::AssembleRows(std::move(rows));
    SetChildSharpness(mesh, edgeSharpness, split);
    return split;
}

topology::SplitMesh SplitPolygons(const topology::MeshTopology& mesh, double omega) {
    return SplitPolygons(mesh, topology::CutNonManifold(mesh), omega);
}

} // namespace stencils
} // namespace isubd
