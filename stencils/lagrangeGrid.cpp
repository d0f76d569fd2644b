#include "isubd/stencils/lagrangeGrid.h"

#include "isubd/mask/derivativeMask.h"
#include "isubd/stencils/lagrangeCurve.h"
#include "isubd/stencils/lagrangeFourPoint.h"
#include "isubd/stencils/levelMasks.h"
#include "isubd/stencils/limitTangents.h"
#include "isubd/stencils/rulesCache.h"
#include "isubd/topology/quadRefinement.h"
#include "isubd/topology/quadTopology.h"

#include <array>

#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>

namespace isubd {
namespace stencils {

namespace {

using topology::QuadRefinement;
using topology::QuadTopology;

// A frame on a face: frame corner c is the face's local corner (c + rotation) % 4; frame
// direction 0 is -v, 1 is +u, 2 is +v, 3 is -u (local edge (d + rotation) % 4).
struct Frame {
    int face;
    int rotation;
};

bool Step(const QuadTopology& mesh, Frame& frame, int direction) {
    const int local = (direction + frame.rotation) & 3;
    if (!mesh.HasFaceNeighbor(frame.face, local)) {
        return false;
    }
    const int entry = mesh.GetFaceNeighborEdge(frame.face, local);
    frame.face = mesh.GetFaceNeighbor(frame.face, local);
    frame.rotation = (entry - direction + 2) & 3; // we came in through direction + 2
    return true;
}

// The vertices of a regular grid around a face, at integer frame offsets (mu, nu) of the
// face's frame corner 0, mu in [-reach0, reach0 + 1], nu in [-reach1, reach1 + 1].
class GridPatch {
public:
    GridPatch(int reach0, int reach1)
        : _reach{reach0, reach1}
        , _width(2 * reach0 + 2)
        , _vertices(static_cast<std::size_t>(_width) * (2 * reach1 + 2)) {}

    void Build(const QuadTopology& mesh, int face) {
        std::fill(_vertices.begin(), _vertices.end(), -1);
        const Frame home{face, mesh.GetEdgeDirection(mesh.GetFaceEdges(face)[0])};
        // The strip of faces along u, then each column of faces along v.
        int lo[2] = {0, 0}, hi[2] = {0, 0};
        std::vector<Frame>& strip = _strip;
        strip.assign(2 * _reach[0] + 1, Frame{-1, 0});
        strip[_reach[0]] = home;
        Walk(
            mesh, home, 1, 3, _reach[0], [&](int p, const Frame& f) { strip[p + _reach[0]] = f; },
            lo[0], hi[0]);
        for (int p = lo[0]; p <= hi[0]; ++p) {
            const Frame& base = strip[p + _reach[0]];
            int qlo, qhi;
            Walk(
                mesh, base, 2, 0, _reach[1], [&](int q, const Frame& f) { Fill(mesh, f, p, q); },
                qlo, qhi);
            if (p == 0) {
                lo[1] = qlo;
                hi[1] = qhi;
            }
        }
        for (int axis = 0; axis < 2; ++axis) {
            _lo[axis] = lo[axis];
            _hi[axis] = hi[axis] + 1;
            _boundedLo[axis] = lo[axis] > -_reach[axis];
            _boundedHi[axis] = hi[axis] < _reach[axis];
        }
    }

    int At(int mu, int nu) const {
        if (mu < -_reach[0] || mu > _reach[0] + 1 || nu < -_reach[1] || nu > _reach[1] + 1) {
            return -1;
        }
        return _vertices[static_cast<std::size_t>(nu + _reach[1]) * _width + (mu + _reach[0])];
    }

    // The vertex range along an axis, and whether a boundary ends it there.
    int GetLo(int axis) const { return _lo[axis]; }
    int GetHi(int axis) const { return _hi[axis]; }
    bool IsBoundedLo(int axis) const { return _boundedLo[axis]; }
    bool IsBoundedHi(int axis) const { return _boundedHi[axis]; }
    int GetReach(int axis) const { return _reach[axis]; }

private:
    template <class VISIT>
    static void Walk(const QuadTopology& mesh, const Frame& start, int forward, int backward,
                     int reach, VISIT visit, int& lo, int& hi) {
        visit(0, start);
        Frame f = start;
        for (hi = 0; hi < reach && Step(mesh, f, forward);) {
            visit(++hi, f);
        }
        f = start;
        for (lo = 0; lo > -reach && Step(mesh, f, backward);) {
            visit(--lo, f);
        }
    }

    void Fill(const QuadTopology& mesh, const Frame& f, int p, int q) {
        static const int cx[4] = {0, 1, 1, 0}, cy[4] = {0, 0, 1, 1};
        const int* fv = mesh.GetFaceVertices(f.face);
        for (int c = 0; c < 4; ++c) {
            const int mu = p + cx[c], nu = q + cy[c];
            _vertices[static_cast<std::size_t>(nu + _reach[1]) * _width + (mu + _reach[0])] =
                fv[(c + f.rotation) & 3];
        }
    }

    int _reach[2];
    int _width;
    std::vector<int> _vertices;
    std::vector<Frame> _strip;
    int _lo[2] = {0, 0}, _hi[2] = {0, 0};
    bool _boundedLo[2] = {false, false}, _boundedHi[2] = {false, false};
};

// The 1-D weights of the new point at frame coordinate x (in units of 1/n) along one axis,
// with auxiliary points resolved onto real grid offsets. Appends (offset, weight).
template <class REAL>
void Resolve(const LagrangeCurve<REAL>& curve, int x, const GridPatch& patch, int axis, int face,
             std::vector<REAL>& scratch, std::vector<std::pair<int, REAL>>& out) {
    const int n = curve.GetArity();
    const int i = x / n, s = x % n;
    const int reach = patch.GetReach(axis);
    scratch.assign(2 * reach + 2, REAL(0));
    const int lo = patch.GetLo(axis), hi = patch.GetHi(axis);
    auto add = [&](int mu, REAL w) {
        if (mu < lo || mu > hi) {
            throw std::invalid_argument(
                "face " + std::to_string(face) + ": an open direction has only " +
                std::to_string(hi - lo + 1) + " points, but the scheme needs at least " +
                std::to_string(curve.GetMinNumPoints(false)) + " for its auxiliary points");
        }
        scratch[mu + reach] += w;
    };
    const std::vector<REAL>& rule = curve.GetRule(s);
    for (std::size_t j = 0; j < rule.size(); ++j) {
        const REAL w = rule[j];
        if (w == REAL(0)) {
            continue;
        }
        const int mu = i + curve.GetFirstNode() + static_cast<int>(j);
        if (patch.IsBoundedLo(axis) && mu < lo) {
            const std::vector<REAL>& aux = curve.GetAuxiliary(lo - mu);
            for (std::size_t k = 0; k < aux.size(); ++k) {
                if (aux[k] != REAL(0)) {
                    add(lo + static_cast<int>(k), w * aux[k]);
                }
            }
        } else if (patch.IsBoundedHi(axis) && mu > hi) {
            const std::vector<REAL>& aux = curve.GetAuxiliary(mu - hi);
            for (std::size_t k = 0; k < aux.size(); ++k) {
                if (aux[k] != REAL(0)) {
                    add(hi - static_cast<int>(k), w * aux[k]);
                }
            }
        } else {
            add(mu, w);
        }
    }
    out.clear();
    for (int mu = -reach; mu <= reach + 1; ++mu) {
        if (scratch[mu + reach] != REAL(0)) {
            out.emplace_back(mu, scratch[mu + reach]);
        }
    }
}

// The working memory of one thread: the grid around the face, and the 1-D weights.
struct GridScratch : MaskScratch {
    GridScratch(int reachU, int reachV)
        : patch(reachU, reachV) {}
    GridPatch patch;
    std::vector<double> scratch;
    std::vector<std::pair<int, double>> wu, wv;
};

// The masks of one level of the tensor product: one phase, every child over the parent's
// vertices, grouped by the face it is evaluated in so that each face's grid neighbourhood
// is gathered once (groups 0 .. F-1), and the isolated vertices copied (group F).
class GridMasks : public LevelMasks {
public:
    GridMasks(const LagrangeCurve<double>& curveU, const LagrangeCurve<double>& curveV,
              const QuadRefinement& refinement)
        : _curves{&curveU, &curveV}
        , _refinement(refinement)
        , _reach{2 * curveU.GetNumAuxiliary() - 1, 2 * curveV.GetNumAuxiliary() - 1} {
        const int numFaces = refinement.GetParent().GetNumFaces();
        const int numChildren = refinement.GetNumChildVertices();
        // After this, _offsets[f] .. _offsets[f + 1] hold face f's children, and
        // 0 .. _offsets[0] the children of isolated vertices.
        _offsets.assign(std::size_t(numFaces) + 2, 0);
        _order.resize(std::size_t(numChildren));
        for (int c = 0; c < numChildren; ++c) {
            ++_offsets[std::size_t(refinement.GetChildVertexHome(c).face) + 2];
        }
        for (int f = 0; f <= numFaces; ++f) {
            _offsets[std::size_t(f) + 1] += _offsets[std::size_t(f)];
        }
        for (int c = 0; c < numChildren; ++c) {
            _order[std::size_t(
                _offsets[std::size_t(refinement.GetChildVertexHome(c).face) + 1]++)] = c;
        }
        _phases = {{numFaces + 1, false}};
    }

    const std::vector<MaskPhase>& GetPhases() const override { return _phases; }
    std::unique_ptr<MaskScratch> CreateScratch() const override {
        return std::make_unique<GridScratch>(_reach[0], _reach[1]);
    }

    void Compute(MaskEvaluation, int, int f, double weight, MaskScratch* scratch,
                 MaskRows& out) const override {
        const QuadTopology& parent = _refinement.GetParent();
        if (f == parent.GetNumFaces()) {
            for (int k = 0; k < _offsets[0]; ++k) {
                out.BeginChild(_order[std::size_t(k)]);
                out.GetTerms().emplace_back(_order[std::size_t(k)], weight);
            }
            return;
        }
        const int begin = _offsets[std::size_t(f)], end = _offsets[std::size_t(f) + 1];
        if (begin == end) {
            return;
        }
        GridScratch& s = static_cast<GridScratch&>(*scratch);
        s.patch.Build(parent, f);
        const bool rotated = parent.GetEdgeDirection(parent.GetFaceEdges(f)[0]) != 0;
        const int na = _refinement.GetFaceArityA(f);
        for (int k = begin; k < end; ++k) {
            const int c = _order[std::size_t(k)];
            const QuadRefinement::Home home = _refinement.GetChildVertexHome(c);
            // Local grid point (a, b) in the face's frame (x along class 0, y along class 1).
            const int x = rotated ? home.b : home.a;
            const int y = rotated ? na - home.a : home.b;
            Resolve(*_curves[0], x, s.patch, 0, f, s.scratch, s.wu);
            Resolve(*_curves[1], y, s.patch, 1, f, s.scratch, s.wv);
            // Each child is sum_mu sum_nu w_mu w'_nu over the grid around f.
            out.BeginChild(c);
            for (const auto& v : s.wv) {
                for (const auto& u : s.wu) {
                    const int vertex = s.patch.At(u.first, v.first);
                    if (vertex < 0) {
                        throw std::invalid_argument("face " + std::to_string(f) +
                                                    ": the mesh around it is not a grid");
                    }
                    out.GetTerms().emplace_back(vertex, u.second * v.second * weight);
                }
            }
        }
    }

private:
    const LagrangeCurve<double>* _curves[2];
    const QuadRefinement& _refinement;
    int _reach[2];
    std::vector<int> _offsets, _order;
    std::vector<MaskPhase> _phases;
};

} // namespace

struct LagrangeGrid::Rules {
    Rules(const mask::LagrangeMask& maskU, const mask::LagrangeMask& maskV, EndMode ends)
        : masks{maskU, maskV}
        , sameRules(maskU.GetArity() == maskV.GetArity() &&
                    maskU.GetNumPoints() == maskV.GetNumPoints() &&
                    maskU.GetTensions() == maskV.GetTensions() &&
                    maskU.GetVertexParameter() == maskV.GetVertexParameter())
        , curveU(maskU, ends)
        , curveV(maskV, ends)
        , sizesU(curveU)
        , sizesV(curveV)
        , derivatives{
              mask::GetDerivativeMaskOrDifference(maskU.GetSymbol(), maskU.GetArity()).ToDouble(),
              mask::GetDerivativeMaskOrDifference(maskV.GetSymbol(), maskV.GetArity()).ToDouble()} {
        if (maskU.GetNumPoints() == 4 && maskV.GetNumPoints() == 4 &&
            maskU.GetVertexParameter() == 0 && maskV.GetVertexParameter() == 0) {
            general = std::make_shared<LagrangeFourPoint>(maskU, maskV, ends);
        }
    }

    mask::LagrangeMask masks[2];
    bool sameRules; // both directions use the same curve scheme
    // The same curve schemes on meshes other than plain grids (4 points only), or null.
    std::shared_ptr<const LagrangeFourPoint> general;
    LagrangeCurve<double> curveU, curveV;
    // The curves' average factorized stencil sizes per level (memory estimates).
    StencilSizeSeries sizesU, sizesV;
    // The limit curves' derivative at a vertex, per direction class.
    std::vector<double> derivatives[2];
};

const mask::LagrangeMask* LagrangeGrid::GetRegularCurveMask(int directionClass) const {
    return _rules->general ? _rules->general->GetRegularCurveMask(directionClass) : nullptr;
}

LimitTangents LagrangeGrid::GetLimitTangents(const topology::QuadTopology& level,
                                             int vertex) const {
    if (_rules->general && !IsPlainGrid(level)) {
        return _rules->general->GetLimitTangents(level, vertex);
    }
    return GetGridTangents(level, vertex, _rules->derivatives);
}

bool LagrangeGrid::AcceptsAnyPolygons() const {
    return _rules->general != nullptr;
}

double LagrangeGrid::GetSplitOmega() const {
    return _rules->general ? _rules->general->GetSplitOmega() : 1.0;
}

bool LagrangeGrid::ModelsTags() const {
    return _rules->general != nullptr;
}

LagrangeGrid::LagrangeGrid(const mask::LagrangeMask& maskU, const mask::LagrangeMask& maskV,
                           EndMode ends)
    : _rules(internal::GetCachedRules<Rules>(
          internal::GetRulesKey(maskU, maskV, ends),
          [&] { return std::make_shared<Rules>(maskU, maskV, ends); }))
    , _arity{maskU.GetArity(), maskV.GetArity()} {}

LagrangeGrid::LagrangeGrid(int arityU, int arityV, int pointsU, int pointsV, EndMode ends)
    : LagrangeGrid(mask::LagrangeMask(arityU, pointsU), mask::LagrangeMask(arityV, pointsV), ends) {
}

std::string LagrangeGrid::GetName() const {
    return GetSurfaceSchemeName(_rules->masks[0], _rules->masks[1]);
}

namespace {

// The first vertex that is not regular in a grid (QuadTopology::IsVertexRegular), or -1.
int FindIrregularVertex(const topology::QuadTopology& mesh) {
    for (int v = 0; v < mesh.GetNumVertices(); ++v) {
        if (!mesh.IsVertexRegular(v)) {
            return v;
        }
    }
    return -1;
}

} // namespace

bool IsPlainGrid(const topology::QuadTopology& mesh) {
    // O(1): asked per level by the rules and per vertex by the limit tangents.
    return !mesh.HasSharpEdges() && !mesh.HasCornerVertices() && !mesh.HasHoles() &&
           !mesh.HasTwins() && mesh.GetNumIrregularVertices() == 0;
}

void CheckRegularGrid(const topology::QuadTopology& mesh, const std::string& why) {
    const int v = FindIrregularVertex(mesh);
    if (v >= 0) {
        const bool boundary = mesh.IsVertexBoundary(v);
        throw std::invalid_argument(
            "vertex " + std::to_string(v) + " is irregular (" +
            (boundary ? "boundary" : "interior") + ", valence " +
            std::to_string(mesh.GetNumVertexEdges(v)) + "): " + why +
            " needs a regular grid (valence 4 inside, 3 on a boundary, 2 at a corner); "
            "elsewhere the lagrange schemes run with 4 points, and the kobbelt "
            "scheme takes meshes of any topology");
    }
}

void LagrangeGrid::Prepare(topology::QuadTopology& level0) const {
    if (!IsPlainGrid(level0)) {
        if (!_rules->general) {
            CheckRegularGrid(level0, GetName());
            throw std::invalid_argument(
                GetName() + " runs on untagged regular grids only (the mesh has creases, "
                            "corners, holes or non-manifold parts); elsewhere the lagrange "
                            "schemes run with 4 points");
        }
        _rules->general->Prepare(level0);
        return;
    }
    int clash = -1;
    if (!level0.AssignDirections(&clash) && !_rules->sameRules) {
        throw std::invalid_argument(
            "face " + std::to_string(clash) +
            ": the two directions of the grid cannot be told apart consistently, which an "
            "n x m scheme with different rules per direction needs");
    }
}

int LagrangeGrid::GetLevelStencilSizeBound() const {
    const int u = _rules->masks[0].GetNumPoints() + _rules->curveU.GetNumAuxiliarySources();
    const int v = _rules->masks[1].GetNumPoints() + _rules->curveV.GetNumAuxiliarySources();
    return u * v;
}

double LagrangeGrid::GetFactorizedReach(int directionClass) const {
    // Twice the support radius (n(N+2) - 1)/(n - 1) of the basis function, in coarse units.
    const mask::LagrangeMask& m = _rules->masks[directionClass];
    const double n = m.GetArity();
    return 2.0 * (n * (m.GetHalfWidth() + 2) - 1) / (n - 1);
}

double LagrangeGrid::GetFactorizedStencilSize(int level) const {
    // A tensor-product stencil is the product of the two curve stencils.
    return _rules->sizesU.Get(level) * _rules->sizesV.Get(level);
}

std::unique_ptr<LevelMasks>
LagrangeGrid::CreateLevelMasks(const topology::QuadRefinement& refinement) const {
    if (_rules->general && !IsPlainGrid(refinement.GetParent())) {
        return _rules->general->CreateLevelMasks(refinement);
    }
    return std::make_unique<GridMasks>(_rules->curveU, _rules->curveV, refinement);
}

} // namespace stencils
} // namespace isubd
