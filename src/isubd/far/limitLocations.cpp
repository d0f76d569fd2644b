// Limit stencils at arbitrary (ptex face, s, t): the descent of docs/limit.md, "Any (face,
// u, v)". A location is evaluated from the scheme's regular basis functions as soon as the
// sub-face holding it has a regular neighbourhood; until then the sub-face's neighbourhood
// alone is refined, one level at a time; at the deepest level the tolerance asks for, a
// bicubic Hermite interpolant of the sub-face's corners stands in for the limit.

#include "isubd/far/limitStencilTableFactory.h"

#include "isubd/far/refinerAccess.h"
#include "isubd/mask/basisFunction.h"
#include "isubd/stencils/limitTangents.h"
#include "isubd/stencils/refineLevel.h"
#include "isubd/stencils/rulesCache.h"
#include "isubd/stencils/scheme.h"
#include "isubd/stencils/sparseStencil.h"
#include "isubd/topology/parallel.h"
#include "isubd/topology/quadRefinement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

namespace isubd {
namespace far {

namespace {

using topology::QuadTopology;
using Stencil = stencils::SparseStencil<double>;
using Entries = std::vector<std::pair<int, double>>;

// Rings of faces a local patch keeps around its face: the rules of the patch's artificial
// boundary must not reach the child patch cut from its refinement (checked against uniform
// refinement at grid parameters, tests/limitLocationTest.cpp).
constexpr int kPatchRings = 4;
// The regular test's grid: the basis functions read the 6 x 6 vertices -2 .. 3 around the
// face, and the rules that make the children's 6 x 6 read those same vertices (docs/limit.md).
constexpr int kGridRadius = 2;
constexpr int kGridSize = 2 * kGridRadius + 2;
// The basis tables' resolution: 2^14 nodes per unit for binary schemes.
constexpr long long kBasisNodesPerUnit = 1 << 14;
// The Hoelder exponent of the derivative that the tolerance's level assumes (docs/limit.md).
constexpr double kAssumedAlpha = 0.5;
constexpr double kPi = 3.14159265358979323846;
// The rows of a group: a regular one's 36 grid vertices, or an interpolant's 4 x 3 data.
constexpr int kMaxGroupRows = 36;

// The linear part of the map from a split polygon's ptex (s, t) to quadrant c's level-0 quad
// (kQuadrantJac[c][r][k] = d sigma_r / d ptex_k): quad c starts at corner c, s toward
// corner c + 1 (docs/limit.md).
constexpr double kQuadrantJac[4][2][2] = {
    {{2, 0}, {0, 2}}, {{0, 2}, {-2, 0}}, {{-2, 0}, {0, -2}}, {{0, -2}, {2, 0}}};
constexpr double kQuadrantOrigin[4][2] = {{0, 0}, {0, 2}, {2, 2}, {2, 0}};
constexpr double kIdentityJac[2][2] = {{1, 0}, {0, 1}};

// One location in a level-0 face: (s, t) in the current sub-face (40 bytes: the descent
// sorts and moves them at every level).
struct Job {
    int location;
    int face; // in the current level
    double s, t;
    double scale; // arity^level: the level's sub-face per level-0 face
    int quadrant; // of a split polygon's ptex face; -1 for a quad's
    const double (&GetJac() const)[2][2] {
        return quadrant < 0 ? kIdentityJac : kQuadrantJac[quadrant];
    }
};

// One output's sums over the control vertices: a vertex's stencil being composed.
class Composer {
public:
    explicit Composer(int numControl)
        : _sums(std::size_t(numControl), 0.0)
        , _marks(std::size_t(numControl), 0) {}

    void Add(int c, double w) {
        _sums[std::size_t(c)] += w;
        if (!_marks[std::size_t(c)]) {
            _marks[std::size_t(c)] = 1;
            _touched.push_back(c);
        }
    }
    void Emit(Entries& out) {
        std::sort(_touched.begin(), _touched.end());
        out.clear();
        out.reserve(_touched.size());
        for (int c : _touched) {
            out.emplace_back(c, _sums[std::size_t(c)]);
            _sums[std::size_t(c)] = 0;
            _marks[std::size_t(c)] = 0;
        }
        _touched.clear();
    }

private:
    std::vector<double> _sums;
    std::vector<char> _marks;
    std::vector<int> _touched;
};

// A set of control vertices, its members listed in order (a group's sources).
class SourceSet {
public:
    explicit SourceSet(int numControl)
        : _in(std::size_t(numControl), 0) {}

    void Add(int c) {
        if (!_in[std::size_t(c)]) {
            _in[std::size_t(c)] = 1;
            _members.push_back(c);
        }
    }
    // Appends the members to `out`, sorted, and empties the set.
    void MoveTo(std::vector<int>& out) {
        std::sort(_members.begin(), _members.end());
        for (int c : _members) {
            _in[std::size_t(c)] = 0;
        }
        out.insert(out.end(), _members.begin(), _members.end());
        _members.clear();
    }

private:
    std::vector<char> _in;
    std::vector<int> _members;
};

// The faces within `rings` vertex rings of some faces of a level (the seeds, sorted and
// unique: patch face k is seed k), as a topology of their own.
struct Patch {
    QuadTopology topology;
    std::vector<int> vertices; // the level's vertex of each patch vertex
};
Patch ExtractPatch(const QuadTopology& m, const std::vector<int>& seeds, int rings);

// One level of a descent: level 0, or the refinement of a patch of the level above. Its
// vertices' stencils over the control vertices are composed when first asked for, from
// its own rules over the patch's vertices: most vertices of a patch are never read.
class DescentLevel {
public:
    DescentLevel(const QuadTopology& level0, const ControlMap& map)
        : _topology(&level0)
        , _map(&map) {}
    DescentLevel(DescentLevel& parent, std::vector<int> seeds, const stencils::Scheme& scheme,
                 int arity, int rings)
        : _parent(&parent)
        , _seeds(std::move(seeds)) {
        Patch patch = ExtractPatch(parent.GetTopology(), _seeds, rings);
        _patchVertices = std::move(patch.vertices);
        _patch = std::move(patch.topology);
        scheme.Prepare(_patch);
        _refinement = std::make_unique<topology::QuadRefinement>(
            _patch, arity, arity, topology::QuadRefinement::ChildTopology::Full);
        std::vector<Stencil> local(_patchVertices.size());
        for (std::size_t v = 0; v < local.size(); ++v) {
            local[v] = Stencil::Control(static_cast<int>(v));
        }
        _rows.resize(std::size_t(_refinement->GetNumChildVertices()));
        stencils::RefineLevel(scheme, *_refinement, local.data(), _rows.data());
        _composed.resize(_rows.size());
        _done.assign(_rows.size(), 0);
        _topology = &_refinement->GetChild();
    }

    const QuadTopology& GetTopology() const { return *_topology; }
    // The first child face of seed face `face` of the parent (refined levels only).
    int GetFirstChildFace(int face, int arity) const {
        const auto at = std::lower_bound(_seeds.begin(), _seeds.end(), face) - _seeds.begin();
        return static_cast<int>(at) * arity * arity;
    }

    // Composes vertex v's stencil if it is not yet (its parents' first, so that one
    // composer serves the whole chain).
    void Ensure(int v, Composer& composer) {
        if (!_parent || _done[std::size_t(v)]) {
            return;
        }
        const auto& entries = _rows[std::size_t(v)].GetEntries();
        for (const auto& e : entries) {
            _parent->Ensure(_patchVertices[std::size_t(e.first)], composer);
        }
        for (const auto& e : entries) {
            _parent->ForEachSource(
                _patchVertices[std::size_t(e.first)],
                [&composer, &e](int c, double x) { composer.Add(c, e.second * x); });
        }
        composer.Emit(_composed[std::size_t(v)]);
        _done[std::size_t(v)] = 1;
    }
    // add(control vertex, weight) for each entry of v's stencil (Ensure(v) first).
    template <class ADD>
    void ForEachSource(int v, const ADD& add) const {
        if (_parent) {
            for (const auto& e : _composed[std::size_t(v)]) {
                add(e.first, e.second);
            }
        } else if (_map->IsIdentity()) {
            add(v, 1.0);
        } else {
            const topology::CompressedRows::Row row = _map->rows.GetRow(v);
            for (int k = 0; k < row.size; ++k) {
                add(row.indices[k], row.weights[k]);
            }
        }
    }

private:
    DescentLevel* _parent = nullptr;
    const QuadTopology* _topology = nullptr;
    const ControlMap* _map = nullptr;
    QuadTopology _patch;
    std::vector<int> _patchVertices;
    std::vector<int> _seeds;
    std::unique_ptr<topology::QuadRefinement> _refinement;
    std::vector<Stencil> _rows; // child vertex over the patch's vertices
    std::vector<Entries> _composed;
    std::vector<char> _done;
};

// The vertices around a regular sub-face that its locations read (GatherRegularGrid):
// At(i, j) at grid point (i, j) = -2 .. 3, the face's corners at (0, 0), (1, 0), (1, 1),
// (0, 1). Where a boundary or an infinitely sharp crease bounds the grid along a grid line
// lo[d] or hi[d] (d = 0: lines of constant i; -kGridRadius and kGridRadius + 1 when
// unbounded), the points beyond are -1: the rules there are the regular ones on the grid
// extended by point reflection through that line (docs/limit.md).
struct Grid {
    static constexpr int kSize = kGridSize, kFirst = -kGridRadius;
    int vertex[kSize * kSize];
    int lo[2], hi[2];
    bool bounded; // by some line

    int& At(int i, int j) { return vertex[(i - kFirst) * kSize + j - kFirst]; }
    int At(int i, int j) const { return vertex[(i - kFirst) * kSize + j - kFirst]; }
};

// The locations that stop in one sub-face: where, how, and the control vertices their
// stencils read (the same for all of them: every vertex the evaluation names is added,
// whatever its weight).
struct Group {
    // If not regular: per corner of the face, the limit derivatives along its s and t
    // edges, over the level's vertices (the interpolant's data, found once for all the
    // locations).
    struct Tangents {
        Entries t[4][2];
    };

    const DescentLevel* level;
    int face;
    bool regular;
    Grid grid;                          // if regular
    std::unique_ptr<Tangents> tangents; // if not
    // If not regular and all its locations are at one corner of the face: that corner
    // (its data alone, FindExactCornerTangents), else -1.
    int corner = -1;
    int first, count;            // in the stopped jobs
    int firstSource, numSources; // in Descent::sources
};

// What every location of a build shares.
struct Context {
    const stencils::Scheme& scheme;
    int arity;
    int deepestLevel;
    const mask::BasisFunction& basis;
};

// The basis function of a curve mask, shared by every build with the same mask: tabulating
// it takes about 14 M instructions, a few milliseconds that a small build would pay each
// time.
std::shared_ptr<const mask::BasisFunction> GetBasis(const mask::LagrangeMask& curve) {
    const int depth = mask::GetBasisDepth(curve.GetArity(), kBasisNodesPerUnit);
    return stencils::internal::GetCachedRules<const mask::BasisFunction>(
        "basis " + std::to_string(depth) + '|' + stencils::internal::GetMaskKey(curve),
        [&] { return std::make_shared<const mask::BasisFunction>(curve, depth); });
}

// Whether vertex v takes the regular rules: inside, valence 4, no tag on it or its edges.
bool IsRegularVertex(const QuadTopology& m, int v) {
    if (m.IsVertexBoundary(v) || m.GetNumVertexEdges(v) != 4 || m.GetNumVertexFaces(v) != 4 ||
        m.GetVertexSharpness(v) > 0.0f) {
        return false;
    }
    for (int i = 0; i < 4; ++i) {
        if (m.GetEdgeSharpness(m.GetVertexEdge(v, i)) > 0.0f) {
            return false;
        }
    }
    return true;
}

// A vertex on one bounding line of a grid: a regular boundary vertex (three edges), or a
// vertex of a straight infinitely sharp crease (four edges, the sharp two opposite), with no
// other tag.
bool IsRegularCurveVertex(const QuadTopology& m, int v) {
    if (m.GetVertexSharpness(v) > 0.0f) {
        return false;
    }
    const bool boundary = m.IsVertexBoundary(v);
    const int valence = m.GetNumVertexEdges(v);
    if (valence != (boundary ? 3 : 4) || m.GetNumVertexFaces(v) != (boundary ? 2 : 4)) {
        return false;
    }
    int sharp[2], numSharp = 0;
    for (int i = 0; i < valence; ++i) {
        const int e = m.GetVertexEdge(v, i);
        const float s = m.GetEdgeSharpness(e);
        if (m.IsEdgeBoundary(e) || s == 0.0f) {
            continue;
        }
        if (boundary || s < QuadTopology::kInfiniteSharpness || numSharp == 2) {
            return false;
        }
        sharp[numSharp++] = i;
    }
    return boundary || (numSharp == 2 && sharp[1] - sharp[0] == 2);
}

// What a vertex may be in a grid (GatherRegularGrid), found once per level.
enum VertexKind : unsigned char {
    kRegular = 1,    // IsRegularVertex
    kCurve = 2,      // IsRegularCurveVertex
    kGridCorner = 4, // a boundary vertex of one face and two edges
};

std::vector<unsigned char> GetVertexKinds(const QuadTopology& m) {
    std::vector<unsigned char> kinds(std::size_t(m.GetNumVertices()));
#pragma omp parallel for schedule(static) if (m.GetNumVertices() >= topology::kMinParallelItems)
    for (int v = 0; v < m.GetNumVertices(); ++v) {
        const bool corner =
            m.IsVertexBoundary(v) && m.GetNumVertexFaces(v) == 1 && m.GetNumVertexEdges(v) == 2;
        kinds[std::size_t(v)] = static_cast<unsigned char>(
            (IsRegularVertex(m, v) ? kRegular : 0) | (IsRegularCurveVertex(m, v) ? kCurve : 0) |
            (corner ? kGridCorner : 0));
    }
    return kinds;
}

// Whether a vertex of kind `kind` may stand at grid point (i, j): inside the bounding lines
// a regular vertex, on one a regular curve vertex, on two a corner of a boundary.
bool IsRegularGridPoint(const Grid& grid, int i, int j, unsigned char kind) {
    const int lines =
        int((i == grid.lo[0] && i > -kGridRadius) || (i == grid.hi[0] && i < kGridRadius + 1)) +
        int((j == grid.lo[1] && j > -kGridRadius) || (j == grid.hi[1] && j < kGridRadius + 1));
    return (kind & (lines == 0 ? kRegular : lines == 1 ? kCurve : kGridCorner)) != 0;
}

// The walk of GatherRegularGrid over the cells (face, rot) around a face: grid corner c of
// a cell ((0,0), (1,0), (1,1), (0,1)) is the face's corner (rot + c) & 3, and cell edge e
// (between grid corners e and e + 1) its local edge (rot + e) & 3.
class GridWalk {
public:
    GridWalk(const QuadTopology& m, const unsigned char* kinds, Grid& grid)
        : _m(m)
        , _kinds(kinds)
        , _grid(grid) {}

    // False unless every point is regular, the bounding lines are straight and run through
    // the whole grid, and every point the grid reflects is in it.
    bool Run(int face) {
        std::fill(_grid.vertex, _grid.vertex + kGridSize * kGridSize, -1);
        _grid.lo[0] = _grid.lo[1] = -kGridRadius;
        _grid.hi[0] = _grid.hi[1] = kGridRadius + 1;
        if (!WalkColumn(face)) {
            return false;
        }
        // Each row out to both sides; every row ends at the same lines.
        for (std::size_t c = 0; c < _numCells; ++c) {
            int ends[2];
            if (!WalkRow(_column[c], ends) ||
                (c > 0 && (ends[0] != _grid.lo[0] || ends[1] != _grid.hi[0]))) {
                return false;
            }
            _grid.lo[0] = ends[0];
            _grid.hi[0] = ends[1];
        }
        return IsRegular();
    }

private:
    struct Cell {
        int f, rot, cj;
    };
    // Across cell edge e: kCrossed, kBounded at a boundary or an infinitely sharp crease
    // (without edge twins: non-manifold edges have rules of their own), else kRefused.
    enum Step { kCrossed, kBounded, kRefused };

    Step Cross(int& f, int& rot, int e) const {
        const int local = (rot + e) & 3;
        const float sharpness = _m.GetEdgeSharpness(_m.GetFaceEdges(f)[local]);
        if (!_m.HasFaceNeighbor(f, local) || sharpness >= QuadTopology::kInfiniteSharpness) {
            return _m.HasTwins() ? kRefused : kBounded;
        }
        if (sharpness > 0.0f) {
            return kRefused;
        }
        const int k = _m.GetFaceNeighborEdge(f, local);
        f = _m.GetFaceNeighbor(f, local);
        rot = (k - ((e + 2) & 3)) & 3;
        return kCrossed;
    }

    // The cell's corners into the grid; false if a point would take two vertices, or a
    // vertex that may stand nowhere (IsRegularGridPoint decides the rest in IsRegular).
    bool Place(int f, int rot, int ci, int cj) {
        static constexpr int kCorner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        const int* fv = _m.GetFaceVertices(f);
        for (int c = 0; c < 4; ++c) {
            int& slot = _grid.At(ci + kCorner[c][0], cj + kCorner[c][1]);
            const int v = fv[(rot + c) & 3];
            if (slot >= 0 && slot != v) {
                return false;
            }
            if (slot < 0) {
                const unsigned char kind = _kinds[v];
                if (kind == 0) {
                    return false;
                }
                _regular |= std::uint64_t(kind & kRegular) << int(&slot - _grid.vertex);
                slot = v;
            }
        }
        return true;
    }

    // The column i = 0 from the face up, then down: its cells, and the lines bounding it.
    bool WalkColumn(int face) {
        _numCells = 0;
        _column[_numCells++] = {face, 0, 0};
        for (int dir : {2, 0}) {
            int f = face, rot = 0;
            for (int k = 1; k <= kGridRadius; ++k) {
                const Step crossed = Cross(f, rot, dir);
                if (crossed == kRefused) {
                    return false;
                }
                if (crossed == kBounded) {
                    (dir == 2 ? _grid.hi[1] : _grid.lo[1]) = dir == 2 ? k : 1 - k;
                    break;
                }
                _column[_numCells++] = {f, rot, dir == 2 ? k : -k};
            }
        }
        return true;
    }

    // Row start.cj out to both sides, its cells placed; ends: the lines that bound it. The
    // cells along a bounding line of the column must be bounded there too.
    bool WalkRow(const Cell& start, int ends[2]) {
        for (int side : {1, 3}) {
            const int sign = side == 1 ? 1 : -1;
            int g = start.f, grot = start.rot, ci = 0;
            for (;;) {
                if (!Place(g, grot, ci, start.cj) || !IsBoundedAlongTheColumn(g, grot, start.cj)) {
                    return false;
                }
                if (std::abs(ci) == kGridRadius) {
                    ends[side == 1] = side == 1 ? kGridRadius + 1 : -kGridRadius;
                    break;
                }
                const Step crossed = Cross(g, grot, side);
                if (crossed == kRefused) {
                    return false;
                }
                if (crossed == kBounded) {
                    ends[side == 1] = side == 1 ? ci + 1 : ci;
                    break;
                }
                ci += sign;
            }
        }
        return true;
    }

    bool IsBoundedAlongTheColumn(int g, int grot, int cj) const {
        for (int dir : {0, 2}) {
            const int line = dir == 2 ? _grid.hi[1] : _grid.lo[1];
            const bool bounded = dir == 2 ? cj + 1 == line && line <= kGridRadius
                                          : cj == line && line > -kGridRadius;
            int h = g, hrot = grot;
            if (bounded && Cross(h, hrot, dir) != kBounded) {
                return false;
            }
        }
        return true;
    }

    // The checks once the grid is placed.
    bool IsRegular() {
        _grid.bounded = _grid.lo[0] > -kGridRadius || _grid.lo[1] > -kGridRadius ||
                        _grid.hi[0] <= kGridRadius || _grid.hi[1] <= kGridRadius;
        if (!_grid.bounded) {
            // Every point placed, and regular.
            return _regular == (std::uint64_t(1) << (kGridSize * kGridSize)) - 1;
        }
        for (int d = 0; d < 2; ++d) {
            // The points -2 .. 3 reflect to 2 line - x: in the grid.
            if (2 * _grid.hi[d] - 3 < _grid.lo[d] || 2 * _grid.lo[d] + 2 > _grid.hi[d]) {
                return false;
            }
        }
        for (int i = _grid.lo[0]; i <= _grid.hi[0]; ++i) {
            for (int j = _grid.lo[1]; j <= _grid.hi[1]; ++j) {
                if (!IsRegularGridPoint(_grid, i, j, _kinds[_grid.At(i, j)])) {
                    return false;
                }
            }
        }
        return true;
    }

    static_assert(kGridSize * kGridSize < 64, "one bit per slot");
    const QuadTopology& _m;
    const unsigned char* _kinds;
    Grid& _grid;
    std::uint64_t _regular = 0; // per slot, whether its vertex is IsRegularVertex
    std::array<Cell, 2 * kGridRadius + 1> _column;
    std::size_t _numCells = 0;
};

bool GatherRegularGrid(const QuadTopology& m, const unsigned char* kinds, int face, Grid& grid) {
    return GridWalk(m, kinds, grid).Run(face);
}

// Grid point (i, j) of a regular group as f(vertex, weight) over the vertices: itself, or
// beyond a bounding line its point reflection, 2 p(line) - p(mirror), per direction.
template <class F>
void ForEachGridTerm(const Grid& grid, int i, int j, double weight, const F& f) {
    if (!grid.bounded) {
        f(grid.At(i, j), weight);
        return;
    }
    int at[2][2];
    double w[2][2];
    int count[2];
    const int x[2] = {i, j};
    for (int d = 0; d < 2; ++d) {
        const int line = x[d] > grid.hi[d] ? grid.hi[d] : x[d] < grid.lo[d] ? grid.lo[d] : x[d];
        count[d] = line == x[d] ? 1 : 2;
        at[d][0] = line;
        w[d][0] = count[d] == 1 ? 1.0 : 2.0;
        at[d][1] = 2 * line - x[d];
        w[d][1] = -1.0;
    }
    for (int a = 0; a < count[0]; ++a) {
        for (int b = 0; b < count[1]; ++b) {
            f(grid.At(at[0][a], at[1][b]), weight * w[0][a] * w[1][b]);
        }
    }
}

// A location's weights on the rows of its group (GroupColumns): per row the weight, the
// derivatives along the level's sub-face s and t, and 0, in one vector, so that with AVX2
// a column's sums take one load and one multiply and add per entry (SumColumns).
using RowVector = double __attribute__((vector_size(32)));
struct RowWeights {
    RowVector r[kMaxGroupRows];
    void Set(int k, double weight, double alongS, double alongT) {
        r[k] = RowVector{weight, alongS, alongT, 0.0};
    }
};

// Row k of a regular group is grid vertex k; every one is read, weight 0 or not, so that all
// locations of a sub-face read the same control vertices (Group::sources).
void EvaluateRegular(const Context& ctx, const Job& job, RowWeights& out) {
    double fs[6], ds[6], ft[6], dt[6];
    ctx.basis.EvaluateShifts(job.s, -2, 6, fs, ds);
    ctx.basis.EvaluateShifts(job.t, -2, 6, ft, dt);
    for (int j = 0; j < 6; ++j) {
        for (int i = 0; i < 6; ++i) {
            out.Set(i + 6 * j, fs[i] * ft[j], ds[i] * ft[j], fs[i] * dt[j]);
        }
    }
}

// Cubic Hermite basis h0..h3 at x (values, then derivatives).
void Hermite(double x, double* h, double* d) {
    const double x2 = x * x, x3 = x2 * x;
    h[0] = 2 * x3 - 3 * x2 + 1;
    h[1] = x3 - 2 * x2 + x;
    h[2] = 3 * x2 - 2 * x3;
    h[3] = x3 - x2;
    d[0] = 6 * x2 - 6 * x;
    d[1] = 3 * x2 - 4 * x + 1;
    d[2] = 6 * x - 6 * x2;
    d[3] = 3 * x2 - 2 * x;
}

// Corner k of a face: its place (a, b) in the face's grid, its neighbours along s and t, and
// the signs of those edges' directions in (s, t).
constexpr int kCornerA[4] = {0, 1, 1, 0}, kCornerB[4] = {0, 0, 1, 1};
constexpr int kSNeighbour[4] = {1, 0, 3, 2}, kTNeighbour[4] = {3, 2, 1, 0};

// The limit derivatives at corner k of `face` along its s and t edges, per edge of the
// level, into t[0] and t[1]: the tangent masks of the corner's vertex (found once) turned
// to each edge's angle in the characteristic map where the vertex is smooth inside or on a
// smooth boundary; the edge's chord (first order) at corners, creases and other curve
// vertices. Returns the masks' LimitTangents::lambda if both derivatives come from them,
// else 0.
double AddCornerTangents(const stencils::Scheme& scheme, const QuadTopology& m, int face, int k,
                         Entries (&t)[2]) {
    const int* fv = m.GetFaceVertices(face);
    const int v = fv[k], valence = m.GetNumVertexEdges(v);
    bool curves = m.GetVertexSharpness(v) >= 1.0f;
    for (int i = 0; i < valence; ++i) {
        curves = curves || m.IsEdgeSharp(m.GetVertexEdge(v, i));
    }
    const bool boundary = m.IsVertexBoundary(v);
    const bool turned = !curves && (!boundary || m.GetNumVertexFaces(v) >= 2);
    const int ends[2] = {fv[kSNeighbour[k]], fv[kTNeighbour[k]]};
    const double signs[2] = {kCornerA[k] == 0 ? 1.0 : -1.0, kCornerB[k] == 0 ? 1.0 : -1.0};
    if (!turned) {
        for (int d = 0; d < 2; ++d) {
            t[d].emplace_back(ends[d], signs[d]);
            t[d].emplace_back(v, -signs[d]);
        }
        return 0.0;
    }
    const stencils::LimitTangents masks = scheme.GetLimitTangents(m, v);
    for (int d = 0; d < 2; ++d) {
        const int edge = m.FindEdge(v, ends[d]);
        int ring = 0;
        for (int i = 0; i < valence; ++i) {
            ring = m.GetVertexEdge(v, i) == edge ? i : ring;
        }
        const double angle = boundary ? kPi * ring / (valence - 1) : 2 * kPi * ring / valence;
        const double c = std::cos(angle), sine = std::sin(angle);
        for (const auto& term : masks.du) {
            t[d].emplace_back(term.first, signs[d] * c * term.second);
        }
        for (const auto& term : masks.dv) {
            t[d].emplace_back(term.first, signs[d] * sine * term.second);
        }
    }
    return masks.lambda;
}

// The interpolant's data of a non-regular group (Group::tangents).
void FindCornerTangents(const stencils::Scheme& scheme, Group& group) {
    group.tangents = std::make_unique<Group::Tangents>();
    for (int k = 0; k < 4; ++k) {
        AddCornerTangents(scheme, group.level->GetTopology(), group.face, k, group.tangents->t[k]);
    }
}

// The corner of a face that a location is exactly at, or -1.
int GetCorner(const Job& job) {
    if ((job.s != 0 && job.s != 1) || (job.t != 0 && job.t != 1)) {
        return -1;
    }
    return job.s == 0 ? (job.t == 0 ? 0 : 3) : (job.t == 0 ? 1 : 2);
}

// A location exactly at corner k of a sub-face that is not regular need not descend if the
// corner's tangent masks are exact eigenvectors (LimitTangents::lambda): what the
// interpolant of the deepest level D would give there is the corner vertex itself and its
// tangents at level D, which are these times (n lambda)^(D - depth) (docs/limit.md). Sets
// the group's data for that corner and returns true if so.
bool FindExactCornerTangents(const Context& ctx, int depth, Group& group, int k) {
    auto tangents = std::make_unique<Group::Tangents>();
    Entries(&t)[2] = tangents->t[k];
    const double lambda =
        AddCornerTangents(ctx.scheme, group.level->GetTopology(), group.face, k, t);
    if (!(lambda > 0)) {
        return false;
    }
    const double factor = std::pow(ctx.arity * lambda, ctx.deepestLevel - depth);
    for (Entries& terms : t) {
        for (auto& term : terms) {
            term.second *= factor;
        }
    }
    group.tangents = std::move(tangents);
    group.corner = k;
    return true;
}

// The bicubically blended Coons patch of the cubic Hermite curves along the face's edges,
// from its corners' limit positions and edge tangents (no twists): corner (a, b) weighs
// h(2a)(s) h(2b)(t), the tangent along s at it h(2a+1)(s) h(2b)(t), along t h(2a)(s)
// h(2b+1)(t). Rows 3k, 3k + 1 and 3k + 2 are corner k's position and tangents along s and t.
void EvaluateInterpolant(const Job& job, RowWeights& out) {
    double h[2][4], d[2][4]; // [0]: along s, [1]: along t
    Hermite(job.s, h[0], d[0]);
    Hermite(job.t, h[1], d[1]);
    for (int k = 0; k < 4; ++k) {
        const int a = 2 * kCornerA[k], b = 2 * kCornerB[k];
        const int row = 3 * k;
        out.Set(row, h[0][a] * h[1][b], d[0][a] * h[1][b], h[0][a] * d[1][b]);
        out.Set(row + 1, h[0][a + 1] * h[1][b], d[0][a + 1] * h[1][b], h[0][a + 1] * d[1][b]);
        out.Set(row + 2, h[0][a] * h[1][b + 1], d[0][a] * h[1][b + 1], h[0][a] * d[1][b + 1]);
    }
}

// f(row, v, x) for each vertex v of the group's level that row reads, with weight x (rows as
// EvaluateRegular and EvaluateInterpolant number them).
template <class F>
void ForEachRowVertex(const Group& group, const F& f) {
    if (group.regular) {
        // Row i + 6 j: grid point (i - 2, j - 2).
        for (int j = 0; j < 6; ++j) {
            for (int i = 0; i < 6; ++i) {
                ForEachGridTerm(group.grid, i - 2, j - 2, 1.0,
                                [&f, k = i + 6 * j](int v, double x) { f(k, v, x); });
            }
        }
        return;
    }
    const int* fv = group.level->GetTopology().GetFaceVertices(group.face);
    for (int k = 0; k < 4; ++k) {
        if (group.corner >= 0 && k != group.corner) {
            continue; // its rows weigh 0 at the group's corner
        }
        f(3 * k, fv[k], 1.0);
        for (int d = 0; d < 2; ++d) {
            for (const auto& term : group.tangents->t[k][d]) {
                f(3 * k + 1 + d, term.first, term.second);
            }
        }
    }
}

// f(v) for every vertex of the group's level that its evaluation reads.
template <class F>
void ForEachReadVertex(const Group& group, const F& f) {
    ForEachRowVertex(group, [&f](int, int v, double) { f(v); });
}

// Marks over a level's faces or vertices with a value each, cleared in O(1) by a new round
// (patches are small, the levels they come from are not).
class Marks {
public:
    void NewRound(int size) {
        if (_round.size() < std::size_t(size)) {
            _round.resize(std::size_t(size), 0);
            _value.resize(std::size_t(size), 0);
        }
        if (++_current == 0) {
            std::fill(_round.begin(), _round.end(), 0u);
            _current = 1;
        }
    }
    bool Has(int i) const { return i >= 0 && _round[std::size_t(i)] == _current; }
    void Set(int i, int value) {
        _round[std::size_t(i)] = _current;
        _value[std::size_t(i)] = value;
    }
    int Get(int i) const { return Has(i) ? _value[std::size_t(i)] : -1; }

private:
    std::vector<unsigned> _round;
    std::vector<int> _value;
    unsigned _current = 0;
};

// The level's tags, holes and twins on the patch (vertexMarks: level vertex -> patch vertex).
void CopyTags(const QuadTopology& m, const std::vector<int>& faces, const Marks& vertexMarks,
              Patch& patch) {
    QuadTopology& p = patch.topology;
    p.SetChaikin(m.IsChaikin());
    if (m.HasCornerVertices()) {
        for (int v = 0; v < p.GetNumVertices(); ++v) {
            const float s = m.GetVertexSharpness(patch.vertices[std::size_t(v)]);
            if (s > 0.0f) {
                p.SetVertexSharpness(v, s);
            }
        }
    }
    if (m.HasSharpEdges()) {
        for (int e = 0; e < p.GetNumEdges(); ++e) {
            const auto ev = p.GetEdgeVertices(e);
            const int levelEdge =
                m.FindEdge(patch.vertices[std::size_t(ev[0])], patch.vertices[std::size_t(ev[1])]);
            const float s = m.GetEdgeSharpness(levelEdge);
            if (s > 0.0f) {
                p.SetEdgeSharpness(e, s);
            }
        }
    }
    if (m.HasHoles()) {
        for (std::size_t i = 0; i < faces.size(); ++i) {
            if (m.IsFaceHole(faces[i])) {
                p.SetFaceHole(static_cast<int>(i), true);
            }
        }
    }
    if (m.HasTwins()) {
        auto local = [&vertexMarks](int v) { return vertexMarks.Get(v); };
        std::vector<std::array<int, 2>> vertexTwins, edgeTwins;
        std::vector<unsigned char> onCrease;
        for (const auto& t : m.GetVertexTwins()) {
            if (local(t[0]) >= 0 && local(t[1]) >= 0) {
                vertexTwins.push_back({local(t[0]), local(t[1])});
            }
        }
        auto localEdge = [&](int edge) {
            const auto ev = m.GetEdgeVertices(edge);
            const int a = local(ev[0]), b = local(ev[1]);
            return a >= 0 && b >= 0 ? p.FindEdge(a, b) : -1;
        };
        const auto& twins = m.GetEdgeTwins();
        for (std::size_t i = 0; i < twins.size(); ++i) {
            const int e = localEdge(twins[i][0]), o = localEdge(twins[i][1]);
            if (e >= 0 && o >= 0) {
                edgeTwins.push_back({e, o});
                onCrease.push_back(m.IsEdgeTwinOnCrease(i) ? 1 : 0);
            }
        }
        p.SetTwins(std::move(vertexTwins), std::move(edgeTwins), std::move(onCrease));
    }
}

// The patch's faces, the seeds first, marked in `faceMarks`.
std::vector<int> GatherPatchFaces(const QuadTopology& m, const std::vector<int>& seeds, int rings,
                                  Marks& faceMarks) {
    faceMarks.NewRound(m.GetNumFaces());
    std::vector<int> faces = seeds;
    for (int f : seeds) {
        faceMarks.Set(f, 0);
    }
    std::size_t begin = 0;
    for (int r = 0; r < rings; ++r) {
        const std::size_t end = faces.size();
        for (std::size_t i = begin; i < end; ++i) {
            const int* fv = m.GetFaceVertices(faces[i]);
            for (int c = 0; c < 4; ++c) {
                const int v = fv[c];
                for (int k = 0; k < m.GetNumVertexFaces(v); ++k) {
                    const int g = m.GetVertexFace(v, k);
                    if (!faceMarks.Has(g)) {
                        faceMarks.Set(g, 0);
                        faces.push_back(g);
                    }
                }
            }
        }
        begin = end;
    }
    // Rings of several seeds can meet at a vertex only: such a vertex takes all its faces,
    // so that the patch's faces form one fan there, as a quad topology needs.
    for (std::size_t i = 0; i < faces.size(); ++i) {
        const int* fv = m.GetFaceVertices(faces[i]);
        for (int c = 0; c < 4; ++c) {
            const int v = fv[c], count = m.GetNumVertexFaces(v);
            int runs = 0;
            for (int k = 0; k < count; ++k) {
                const bool in = faceMarks.Has(m.GetVertexFace(v, k));
                const bool before =
                    k > 0 ? faceMarks.Has(m.GetVertexFace(v, k - 1))
                          : !m.IsVertexBoundary(v) && faceMarks.Has(m.GetVertexFace(v, count - 1));
                runs += in && !before ? 1 : 0;
            }
            if (runs > 1) {
                for (int k = 0; k < count; ++k) {
                    const int g = m.GetVertexFace(v, k);
                    if (!faceMarks.Has(g)) {
                        faceMarks.Set(g, 0);
                        faces.push_back(g);
                    }
                }
            }
        }
    }
    // The children of a cut edge are corners because the refinement sees its copy
    // (QuadRefinement::PropagateTwins): a copy's faces join the patch.
    for (const auto& twins : m.GetEdgeTwins()) {
        for (int side = 0; side < 2; ++side) {
            const auto e = m.GetEdgeFaces(twins[side]), o = m.GetEdgeFaces(twins[1 - side]);
            if ((faceMarks.Has(e[0]) || faceMarks.Has(e[1])) && !faceMarks.Has(o[0]) &&
                !faceMarks.Has(o[1])) {
                for (int g : o) {
                    if (g >= 0) {
                        faceMarks.Set(g, 0);
                        faces.push_back(g);
                    }
                }
            }
        }
    }
    return faces;
}

Patch ExtractPatch(const QuadTopology& m, const std::vector<int>& seeds, int rings) {
    thread_local Marks faceMarks, vertexMarks;
    const std::vector<int> faces = GatherPatchFaces(m, seeds, rings, faceMarks);
    vertexMarks.NewRound(m.GetNumVertices());
    Patch patch;
    std::vector<int> faceVerts;
    faceVerts.reserve(faces.size() * 4);
    for (int f : faces) {
        const int* fv = m.GetFaceVertices(f);
        for (int c = 0; c < 4; ++c) {
            if (!vertexMarks.Has(fv[c])) {
                vertexMarks.Set(fv[c], static_cast<int>(patch.vertices.size()));
                patch.vertices.push_back(fv[c]);
            }
            faceVerts.push_back(vertexMarks.Get(fv[c]));
        }
    }
    patch.topology = QuadTopology::Create(static_cast<int>(patch.vertices.size()), faceVerts);
    CopyTags(m, faces, vertexMarks, patch);
    return patch;
}

// Where ptex face p lies in level 0: a level-0 face, and whether it is a quad that the split
// made four level-0 faces of.
struct PtexFace {
    int face;
    bool splitQuad;
};

std::vector<PtexFace> GetPtexFaces(const Refiner& refiner) {
    std::vector<PtexFace> ptex;
    const std::vector<int>& sizes = refiner.GetSplitFaceSizes();
    if (sizes.empty()) {
        const int n = refiner.GetLevel(0).GetNumFaces();
        ptex.reserve(std::size_t(n));
        for (int f = 0; f < n; ++f) {
            ptex.push_back({f, false});
        }
        return ptex;
    }
    int first = 0;
    for (int size : sizes) {
        if (size == 4) {
            ptex.push_back({first, true});
        } else {
            for (int c = 0; c < size; ++c) {
                ptex.push_back({first + c, false});
            }
        }
        first += size;
    }
    return ptex;
}

std::string Where(std::size_t array, int location) {
    return "location array " + std::to_string(array) + ", location " + std::to_string(location);
}

// The locations as jobs in their level-0 faces, in order; refuses bad ones, naming them.
template <class REAL>
std::vector<Job>
MakeJobs(const Refiner& refiner,
         const std::vector<LimitStencilTableFactory::LocationArrayReal<REAL>>& locations) {
    const QuadTopology& level0 = internal::RefinerAccess::GetLevel(refiner, 0);
    const std::vector<PtexFace> ptex = GetPtexFaces(refiner);
    std::vector<Job> jobs;
    int numLocations = 0;
    for (std::size_t i = 0; i < locations.size(); ++i) {
        const auto& array = locations[i];
        if (array.ptexIdx < 0 || array.ptexIdx >= static_cast<int>(ptex.size())) {
            throw std::invalid_argument(Where(i, 0) + ": ptex face " +
                                        std::to_string(array.ptexIdx) + " is out of range (" +
                                        std::to_string(ptex.size()) + " ptex faces)");
        }
        if (array.numLocations < 0 || (array.numLocations > 0 && (!array.s || !array.t))) {
            throw std::invalid_argument(Where(i, 0) + ": no (s, t) arrays");
        }
        const PtexFace where = ptex[std::size_t(array.ptexIdx)];
        if (level0.IsFaceHole(where.face)) {
            throw std::invalid_argument(Where(i, 0) + ": ptex face " +
                                        std::to_string(array.ptexIdx) + " is a hole");
        }
        for (int k = 0; k < array.numLocations; ++k) {
            const double s = double(array.s[k]), t = double(array.t[k]);
            if (!(s >= 0 && s <= 1 && t >= 0 && t <= 1)) {
                throw std::invalid_argument(Where(i, k) + ": (s, t) = (" + std::to_string(s) +
                                            ", " + std::to_string(t) + ") is not in [0, 1]^2");
            }
            Job job{numLocations + k, where.face, s, t, 1.0, -1};
            if (where.splitQuad) {
                const bool right = s >= 0.5, top = t >= 0.5;
                const int c = right ? (top ? 2 : 1) : (top ? 3 : 0);
                const double(&jac)[2][2] = kQuadrantJac[c];
                job.face = where.face + c;
                job.quadrant = c;
                job.s = jac[0][0] * s + jac[0][1] * t + kQuadrantOrigin[c][0];
                job.t = jac[1][0] * s + jac[1][1] * t + kQuadrantOrigin[c][1];
            }
            jobs.push_back(job);
        }
        numLocations += array.numLocations;
    }

    return jobs;
}

// Jobs in the order of their faces, stably (a counting sort: each face's jobs stay in the
// order of their locations, as the jobs of level 0 are and each level keeps them).
void SortByFace(std::vector<Job>& jobs, int numFaces) {
    std::vector<int> starts(std::size_t(numFaces) + 1, 0);
    for (const Job& job : jobs) {
        ++starts[std::size_t(job.face) + 1];
    }
    for (std::size_t f = 0; f < std::size_t(numFaces); ++f) {
        starts[f + 1] += starts[f];
    }
    std::vector<Job> sorted(jobs.size());
    for (const Job& job : jobs) {
        sorted[std::size_t(starts[std::size_t(job.face)]++)] = job;
    }
    jobs.swap(sorted);
}

// What the descent leaves: its levels (the groups read them), the groups of locations that
// stopped, and their jobs.
struct Descent {
    std::vector<std::unique_ptr<DescentLevel>> levels;
    std::vector<Group> groups;
    std::vector<Job> stopped;
    std::vector<int> sources; // of the groups, one after the other

    const int* GetSources(const Group& group) const {
        return &sources[std::size_t(group.firstSource)];
    }
};

// The jobs [begin, end) of a sub-face `face` of `level` that is not regular, above the
// deepest level: those exactly at a corner whose tangent masks are exact stop there, one
// group per corner (stop(group, begin, end)); the others go on to `next`. Returns whether
// any does.
template <class JOBS, class STOP>
bool StopAtExactCorners(const Context& ctx, int depth, const DescentLevel& level, int face,
                        JOBS begin, JOBS end, const STOP& stop, std::vector<Job>& next) {
    int exact[4] = {0, 0, 0, 0}; // per corner: 0 not asked yet, 1 exact, -1 not
    Group corners[4];
    std::vector<Job> atCorner[4];
    bool descends = false;
    for (auto job = begin; job != end; ++job) {
        const int k = GetCorner(*job);
        if (k >= 0 && exact[k] == 0) {
            corners[k].level = &level;
            corners[k].face = face;
            corners[k].regular = false;
            exact[k] = FindExactCornerTangents(ctx, depth, corners[k], k) ? 1 : -1;
        }
        if (k >= 0 && exact[k] > 0) {
            atCorner[k].push_back(*job);
        } else {
            next.push_back(*job);
            descends = true;
        }
    }
    for (int k = 0; k < 4; ++k) {
        if (!atCorner[k].empty()) {
            stop(std::move(corners[k]), atCorner[k].begin(), atCorner[k].end());
        }
    }
    return descends;
}

// Breadth first: at each level, the locations whose sub-face is regular (or at the deepest
// level) stop; the others' faces, with 4 rings around them, make one patch that is refined to
// the next level. The stencils the stopped ones read are composed as they stop (on one
// thread: a level composes on demand).
Descent Descend(const Context& ctx, const Refiner& refiner, std::vector<Job> jobs) {
    Descent out;
    std::vector<std::unique_ptr<DescentLevel>>& levels = out.levels;
    levels.push_back(std::make_unique<DescentLevel>(internal::RefinerAccess::GetLevel(refiner, 0),
                                                    refiner.GetControlMap()));
    Composer composer(refiner.GetNumControlVertices());
    SourceSet sources(refiner.GetNumControlVertices());
    const int n = ctx.arity;
    out.stopped.reserve(jobs.size());
    for (int depth = 0; !jobs.empty(); ++depth) {
        DescentLevel& level = *levels.back();
        const QuadTopology& m = level.GetTopology();
        SortByFace(jobs, m.GetNumFaces());
        std::vector<int> starts;
        for (std::size_t k = 0; k < jobs.size(); ++k) {
            if (k == 0 || jobs[k].face != jobs[k - 1].face) {
                starts.push_back(static_cast<int>(k));
            }
        }
        const int numFaces = static_cast<int>(starts.size());
        starts.push_back(static_cast<int>(jobs.size()));
        std::vector<Group> faces(static_cast<std::size_t>(numFaces));
        const std::vector<unsigned char> kinds = GetVertexKinds(m);
#pragma omp parallel for schedule(dynamic, 64) if (numFaces >= 256)
        for (int g = 0; g < numFaces; ++g) {
            Group& group = faces[std::size_t(g)];
            group.level = &level;
            group.face = jobs[std::size_t(starts[std::size_t(g)])].face;
            group.regular = GatherRegularGrid(m, kinds.data(), group.face, group.grid);
        }
        const bool last = depth == ctx.deepestLevel;
        std::vector<int> seeds;
        std::vector<Job> next;
        // Stops a group with these jobs: every location of it reads the same vertices, so
        // their stencils are composed once, and their control vertices are its sources.
        auto stop = [&](Group&& group, auto begin, auto end) {
            group.first = static_cast<int>(out.stopped.size());
            group.count = static_cast<int>(end - begin);
            out.stopped.insert(out.stopped.end(), begin, end);
            ForEachReadVertex(group, [&](int v) {
                level.Ensure(v, composer);
                level.ForEachSource(v, [&sources](int c, double) { sources.Add(c); });
            });
            group.firstSource = static_cast<int>(out.sources.size());
            sources.MoveTo(out.sources);
            group.numSources = static_cast<int>(out.sources.size()) - group.firstSource;
            out.groups.push_back(std::move(group));
        };
        for (int g = 0; g < numFaces; ++g) {
            Group& group = faces[std::size_t(g)];
            const auto begin = jobs.begin() + starts[std::size_t(g)];
            const auto end = jobs.begin() + starts[std::size_t(g) + 1];
            if (group.regular || last) {
                if (!group.regular) {
                    FindCornerTangents(ctx.scheme, group);
                }
                stop(std::move(group), begin, end);
                continue;
            }
            if (StopAtExactCorners(ctx, depth, level, group.face, begin, end, stop, next)) {
                seeds.push_back(group.face);
            }
        }
        if (next.empty()) {
            break;
        }
        levels.push_back(std::make_unique<DescentLevel>(level, seeds, ctx.scheme, n, kPatchRings));
        const DescentLevel& child = *levels.back();
        for (Job& job : next) {
            const int a = std::min(static_cast<int>(job.s * n), n - 1);
            const int b = std::min(static_cast<int>(job.t * n), n - 1);
            job.s = job.s * n - a;
            job.t = job.t * n - b;
            job.scale *= n;
            job.face = child.GetFirstChildFace(job.face, n) + b * n + (b % 2 == 0 ? a : n - 1 - a);
        }
        jobs.swap(next);
    }

    return out;
}

// The map from a location's derivatives along its level's sub-face (s, t) to its ptex
// face's (du, dv): m[r][k] weighs the sub-face's derivative k in ptex derivative r.
struct ToPtex {
    double m[2][2];
    explicit ToPtex(const Job& job) {
        const double(&jac)[2][2] = job.GetJac();
        for (int r = 0; r < 2; ++r) {
            for (int k = 0; k < 2; ++k) {
                m[r][k] = jac[k][r] * job.scale;
            }
        }
    }
};

// Where a location's weights go: entry `at` on of each array.
template <class REAL>
struct Weights {
    REAL *w, *du, *dv;
};

// Entry `at` of a location's stencil from its sums: the weight, and the derivatives along the
// sub-face's s and t turned into the ptex face's du and dv.
inline void Store(double w, double ds, double dt, const ToPtex& toPtex, const Weights<float>& out,
                  std::size_t at, const Weights<double>* twin) {
    const double(&m)[2][2] = toPtex.m;
    const double du = m[0][0] * ds + m[0][1] * dt, dv = m[1][0] * ds + m[1][1] * dt;
    out.w[at] = float(w);
    out.du[at] = float(du);
    out.dv[at] = float(dv);
    if (twin) {
        twin->w[at] = w;
        twin->du[at] = du;
        twin->dv[at] = dv;
    }
}

// A group's columns (GroupColumns): column u's entries are e = starts[u] .. starts[u + 1],
// each a row and a weight.
struct ColumnSums {
    const int* starts;
    std::size_t numColumns;
    const int* rows;
    const double* weights;
};

// One location's stencil from its row weights: per column the sums over its entries of
// the row's weight, and derivatives along s and t, times the entry's weight, in entry order.
// VECTOR sums the three in one vector, whose lanes do each scalar multiply and add in the
// same order (no fused multiply-add is targeted), so both give the same doubles.
template <bool VECTOR>
inline __attribute__((always_inline)) void
SumColumns(const ColumnSums& c, const RowWeights& rows, const ToPtex& toPtex,
           const Weights<float>& out, std::size_t at, const Weights<double>* twin) {
    for (std::size_t u = 0; u < c.numColumns; ++u) {
        double w = 0, ds = 0, dt = 0;
        if (VECTOR) {
            RowVector sum = {0.0, 0.0, 0.0, 0.0};
            for (int e = c.starts[u]; e < c.starts[u + 1]; ++e) {
                sum += rows.r[c.rows[e]] * c.weights[e];
            }
            w = sum[0];
            ds = sum[1];
            dt = sum[2];
        } else {
            for (int e = c.starts[u]; e < c.starts[u + 1]; ++e) {
                const RowVector& r = rows.r[c.rows[e]];
                const double x = c.weights[e];
                w += r[0] * x;
                ds += r[1] * x;
                dt += r[2] * x;
            }
        }
        Store(w, ds, dt, toPtex, out, at + u, twin);
    }
}

// The vector sums where the CPU has AVX2 (checked at run time; the build stays portable):
// 9 % fewer instructions for a build at grid points (cachegrind, docs/performance.md).
__attribute__((target("avx2"))) void SumColumnsAvx2(const ColumnSums& c, const RowWeights& rows,
                                                    const ToPtex& toPtex, const Weights<float>& out,
                                                    std::size_t at, const Weights<double>* twin) {
    SumColumns<true>(c, rows, toPtex, out, at, twin);
}

// A group's rows (ForEachRowVertex) over its sources, by source: each entry of a location's
// stencil is the sum over one column, found and written once (the locations of a group, 10
// on average in the benchmark, share it).
class GroupColumns {
public:
    explicit GroupColumns(int numControl)
        : _columnOf(std::size_t(numControl), -1) {}

    void Build(const Group& group, const int* sources) {
        const std::size_t numSources = std::size_t(group.numSources);
        for (std::size_t u = 0; u < numSources; ++u) {
            _columnOf[std::size_t(sources[u])] = static_cast<int>(u);
        }
        _starts.assign(numSources + 1, 0);
        auto forEachEntry = [&group, this](const auto& f) {
            ForEachRowVertex(group, [&](int row, int v, double x) {
                group.level->ForEachSource(
                    v, [&](int c, double y) { f(_columnOf[std::size_t(c)], row, x * y); });
            });
        };
        forEachEntry([this](int column, int, double) { ++_starts[std::size_t(column) + 1]; });
        for (std::size_t u = 0; u < numSources; ++u) {
            _starts[u + 1] += _starts[u];
        }
        _rows.resize(std::size_t(_starts.back()));
        _weights.resize(_rows.size());
        _fill.assign(_starts.begin(), _starts.end() - 1);
        forEachEntry([this](int column, int row, double x) {
            const int at = _fill[std::size_t(column)]++;
            _rows[std::size_t(at)] = row;
            _weights[std::size_t(at)] = x;
        });
        for (std::size_t u = 0; u < numSources; ++u) {
            _columnOf[std::size_t(sources[u])] = -1;
        }
    }

    // The stencil of a group's only location, summed as the rows' entries come (no
    // columns built: they would be read once).
    void WriteOne(const Group& group, const int* sources, const RowWeights& rows,
                  const ToPtex& toPtex, const Weights<float>& out, std::size_t at,
                  const Weights<double>* twin) {
        const std::size_t numSources = std::size_t(group.numSources);
        for (std::size_t u = 0; u < numSources; ++u) {
            _columnOf[std::size_t(sources[u])] = static_cast<int>(u);
        }
        _sums.assign(3 * numSources, 0.0);
        ForEachRowVertex(group, [&](int row, int v, double x) {
            const RowVector& r = rows.r[row];
            const double w = r[0] * x, ds = r[1] * x, dt = r[2] * x;
            group.level->ForEachSource(v, [&](int c, double y) {
                double* sum = &_sums[3 * std::size_t(_columnOf[std::size_t(c)])];
                sum[0] += w * y;
                sum[1] += ds * y;
                sum[2] += dt * y;
            });
        });
        for (std::size_t u = 0; u < numSources; ++u) {
            _columnOf[std::size_t(sources[u])] = -1;
            const double* sum = &_sums[3 * u];
            Store(sum[0], sum[1], sum[2], toPtex, out, at + u, twin);
        }
    }

    // One location's stencil from its row weights, at entry `at` of `out` (and of `twin`).
    void Write(const RowWeights& rows, const ToPtex& toPtex, const Weights<float>& out,
               std::size_t at, const Weights<double>* twin) const {
        const ColumnSums sums{_starts.data(), _starts.size() - 1, _rows.data(), _weights.data()};
        static const bool avx2 = __builtin_cpu_supports("avx2");
        if (avx2) {
            SumColumnsAvx2(sums, rows, toPtex, out, at, twin);
        } else {
            SumColumns<false>(sums, rows, toPtex, out, at, twin);
        }
    }

private:
    std::vector<int> _columnOf; // per control vertex, its column in the group being built
    std::vector<int> _starts, _fill, _rows;
    std::vector<double> _weights, _sums;
};

// A location table's arrays (the double ones if asked for).
struct TableArrays {
    std::vector<int> sources;
    std::vector<float> w, du, dv;
    std::vector<double> wd, dud, dvd;

    // Zeroing the arrays is their pages' first touch, most of the time of a large table:
    // one array per thread (a failed allocation is thrown after).
    void Allocate(std::size_t entries, bool both, bool parallel) {
        topology::FirstException error;
        auto allocate = [&error](auto& array, std::size_t size) {
            try {
                array.resize(size);
            } catch (...) {
                error.Keep();
            }
        };
        const std::size_t doubles = both ? entries : 0;
#pragma omp parallel sections if (parallel)
        {
#pragma omp section
            allocate(sources, entries);
#pragma omp section
            allocate(w, entries);
#pragma omp section
            allocate(du, entries);
#pragma omp section
            allocate(dv, entries);
#pragma omp section
            allocate(wd, doubles);
#pragma omp section
            allocate(dud, doubles);
#pragma omp section
            allocate(dvd, doubles);
        }
        error.Rethrow();
    }
};

// The tables of the stopped locations, each location's weights written in place.
void WriteTables(const Context& ctx, const Descent& descent, int numLocations, int numControl,
                 bool both, LimitStencilTableFactory::LocationResult& result) {
    const std::vector<Group>& groups = descent.groups;
    const std::vector<Job>& stopped = descent.stopped;
    const int numGroups = static_cast<int>(groups.size());
    std::vector<int> sizes(static_cast<std::size_t>(numLocations)),
        offsets(static_cast<std::size_t>(numLocations));
    for (const Group& group : groups) {
        for (int k = group.first; k < group.first + group.count; ++k) {
            sizes[std::size_t(stopped[std::size_t(k)].location)] = group.numSources;
            result.numInterpolated += group.regular || group.corner >= 0 ? 0 : 1;
            result.numAtVertices += group.corner >= 0 ? 1 : 0;
        }
    }
    std::size_t entries = 0;
    for (int i = 0; i < numLocations; ++i) {
        offsets[std::size_t(i)] = static_cast<int>(entries);
        entries += std::size_t(sizes[std::size_t(i)]);
    }
    if (entries > std::size_t(std::numeric_limits<int>::max())) {
        throw std::length_error("the location table would have more than 2^31 entries");
    }
    // The weights, written in place.
    TableArrays a;
    a.Allocate(entries, both, numLocations >= topology::kMinParallelItems);
    std::vector<int>& sources = a.sources;
    topology::FirstException error;
    const Weights<float> single{a.w.data(), a.du.data(), a.dv.data()};
    const Weights<double> twin{a.wd.data(), a.dud.data(), a.dvd.data()};
#pragma omp parallel if (numLocations >= 256)
    {
        GroupColumns columns(numControl);
        RowWeights rows;
#pragma omp for schedule(dynamic, 16)
        for (int g = 0; g < numGroups; ++g) {
            const Group& group = groups[std::size_t(g)];
            try {
                const int* groupSources = descent.GetSources(group);
                // A group of one location sums its rows' entries as they come; larger ones
                // build the columns once and read them per location.
                const bool one = group.count == 1;
                if (!one) {
                    columns.Build(group, groupSources);
                }
                for (int k = group.first; k < group.first + group.count; ++k) {
                    const Job& job = stopped[std::size_t(k)];
                    if (group.regular) {
                        EvaluateRegular(ctx, job, rows);
                    } else {
                        EvaluateInterpolant(job, rows);
                    }
                    const std::size_t at = std::size_t(offsets[std::size_t(job.location)]);
                    std::copy(groupSources, groupSources + group.numSources, &sources[at]);
                    // (Each call with a constant last argument: the compiler drops the test.)
                    if (one) {
                        columns.WriteOne(group, groupSources, rows, ToPtex(job), single, at,
                                         both ? &twin : nullptr);
                    } else if (both) {
                        columns.Write(rows, ToPtex(job), single, at, &twin);
                    } else {
                        columns.Write(rows, ToPtex(job), single, at, nullptr);
                    }
                }
            } catch (...) {
                error.Keep();
            }
        }
    }
    error.Rethrow();
    result.numRegular = numLocations - result.numInterpolated - result.numAtVertices;
    if (both) {
        result.tableDouble = std::make_unique<LimitStencilTableDouble>(
            numControl, sizes, offsets, sources, std::move(a.wd), std::move(a.dud),
            std::move(a.dvd));
    }
    result.table = std::make_unique<LimitStencilTable>(
        numControl, std::move(sizes), std::move(offsets), std::move(sources), std::move(a.w),
        std::move(a.du), std::move(a.dv));
}

} // namespace

int LimitStencilTableFactory::GetNumPtexFaces(const Refiner& refiner) {
    return static_cast<int>(GetPtexFaces(refiner).size());
}

std::vector<char> LimitStencilTableFactory::GetPtexFaceHoles(const Refiner& refiner) {
    const QuadTopology& level0 = internal::RefinerAccess::GetLevel(refiner, 0);
    std::vector<char> holes;
    for (const PtexFace& p : GetPtexFaces(refiner)) {
        holes.push_back(level0.IsFaceHole(p.face) ? 1 : 0);
    }
    return holes;
}

template <class REAL>
LimitStencilTableFactory::LocationResult
LimitStencilTableFactory::Create(const Refiner& refiner,
                                 const std::vector<LocationArrayReal<REAL>>& locations,
                                 const LocationOptions& options) {
    const stencils::Scheme& scheme = refiner.GetScheme();
    const mask::LagrangeMask* curve = scheme.GetRegularCurveMask(0);
    const mask::LagrangeMask* other = scheme.GetRegularCurveMask(1);
    if (!curve || !other || !scheme.AcceptsAnyPolygons() || other->GetName() != curve->GetName() ||
        other->GetTensions() != curve->GetTensions()) {
        throw std::invalid_argument("limit stencils at locations need a scheme of arbitrary "
                                    "topology with the same rules in both directions, not " +
                                    scheme.GetName());
    }
    if (!(options.tolerance > 0) || !std::isfinite(options.tolerance)) {
        throw std::invalid_argument("the tolerance must be positive and finite");
    }
    const int n = scheme.GetArity(0);
    std::vector<Job> jobs = MakeJobs(refiner, locations);
    const int numLocations = static_cast<int>(jobs.size());
    LocationResult result;
    result.deepestLevel = std::min(
        refiner.GetDeepestLevelAllowed(),
        std::max(1, static_cast<int>(std::ceil(std::log(1.0 / options.tolerance) /
                                               ((1 + kAssumedAlpha) * std::log(double(n)))))));
    const std::shared_ptr<const mask::BasisFunction> basis = GetBasis(*curve);
    const Context ctx{scheme, n, result.deepestLevel, *basis};
    const Descent descent = Descend(ctx, refiner, std::move(jobs));
    WriteTables(ctx, descent, numLocations, refiner.GetNumControlVertices(),
                options.generateDoubleTable, result);
    return result;
}

template LimitStencilTableFactory::LocationResult LimitStencilTableFactory::Create<float>(
    const Refiner&, const std::vector<LocationArrayReal<float>>&, const LocationOptions&);
template LimitStencilTableFactory::LocationResult LimitStencilTableFactory::Create<double>(
    const Refiner&, const std::vector<LocationArrayReal<double>>&, const LocationOptions&);

} // namespace far
} // namespace isubd
