#include "isubd/stencils/lagrangeSurface.h"

#include "isubd/mask/derivativeMask.h"
#include "isubd/stencils/lagrangeCurve.h"
#include "isubd/stencils/lagrangeQuad.h"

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

// The children evaluated in face f: each is sum_mu sum_nu w_mu w'_nu over the grid around f.
template <class REAL, class T>
void RefineFace(const LagrangeCurve<REAL>& curveU, const LagrangeCurve<REAL>& curveV,
                const QuadRefinement& refinement, int f, const int* children, int numChildren,
                GridPatch& patch, std::vector<REAL>& scratch, std::vector<std::pair<int, REAL>>& wu,
                std::vector<std::pair<int, REAL>>& wv, const T* src, T* dst) {
    const QuadTopology& parent = refinement.GetParent();
    patch.Build(parent, f);
    const bool rotated = parent.GetEdgeDirection(parent.GetFaceEdges(f)[0]) != 0;
    const int na = refinement.GetFaceArityA(f);
    for (int k = 0; k < numChildren; ++k) {
        const int c = children[k];
        const QuadRefinement::Home home = refinement.GetChildVertexHome(c);
        // Local grid point (a, b) in the face's frame (x along class 0, y along class 1).
        const int x = rotated ? home.b : home.a;
        const int y = rotated ? na - home.a : home.b;
        Resolve(curveU, x, patch, 0, f, scratch, wu);
        Resolve(curveV, y, patch, 1, f, scratch, wv);
        T& out = dst[c];
        out.Clear();
        for (const auto& v : wv) {
            for (const auto& u : wu) {
                const int vertex = patch.At(u.first, v.first);
                if (vertex < 0) {
                    throw std::invalid_argument("face " + std::to_string(f) +
                                                ": the mesh around it is not a grid");
                }
                out.AddWithWeight(src[vertex], u.second * v.second);
            }
        }
    }
}

// The rules, for any point type T and weight type REAL (the one implementation).
template <class REAL, class T>
void RefineLevel(const std::array<const LagrangeCurve<REAL>*, 2>& curves,
                 const QuadRefinement& refinement, const T* src, T* dst) {
    const QuadTopology& parent = refinement.GetParent();
    const int numFaces = parent.GetNumFaces();
    const int numChildren = refinement.GetNumChildVertices();

    // Child vertices grouped by the face they are evaluated in, so that each face's grid
    // neighbourhood is gathered once.
    std::vector<int> offsets(numFaces + 2, 0), order(numChildren);
    for (int c = 0; c < numChildren; ++c) {
        ++offsets[refinement.GetChildVertexHome(c).face + 2];
    }
    for (int f = 0; f <= numFaces; ++f) {
        offsets[f + 1] += offsets[f];
    }
    for (int c = 0; c < numChildren; ++c) {
        order[offsets[refinement.GetChildVertexHome(c).face + 1]++] = c;
    }
    // Now offsets[f] .. offsets[f + 1] hold face f's children, and 0 .. offsets[0] the
    // children of isolated vertices, which are copied.
    for (int k = 0; k < offsets[0]; ++k) {
        dst[order[k]].Clear();
        dst[order[k]].AddWithWeight(src[order[k]], REAL(1));
    }

    const int reach[2] = {2 * curves[0]->GetNumAuxiliary() - 1,
                          2 * curves[1]->GetNumAuxiliary() - 1};
    // Faces are independent (each child is written once), so they run in parallel; an
    // error is carried out of the parallel region and rethrown.
    std::exception_ptr error;
#pragma omp parallel
    {
        GridPatch patch(reach[0], reach[1]);
        std::vector<REAL> scratch;
        std::vector<std::pair<int, REAL>> wu, wv;
#pragma omp for schedule(dynamic, 256)
        for (int f = 0; f < numFaces; ++f) {
            if (offsets[f] == offsets[f + 1]) {
                continue;
            }
            try {
                RefineFace(*curves[0], *curves[1], refinement, f, order.data() + offsets[f],
                           offsets[f + 1] - offsets[f], patch, scratch, wu, wv, src, dst);
            } catch (...) {
#pragma omp critical
                if (!error) {
                    error = std::current_exception();
                }
            }
        }
    }
    if (error) {
        std::rethrow_exception(error);
    }
}

} // namespace

struct LagrangeSurface::Rules {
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
            general = std::make_shared<LagrangeQuad>(maskU, maskV, ends);
        }
    }

    mask::LagrangeMask masks[2];
    bool sameRules; // both directions use the same curve scheme
    // The same curve schemes on meshes other than plain grids (4 points only), or null.
    std::shared_ptr<const LagrangeQuad> general;
    LagrangeCurve<double> curveU, curveV;
    // The curves' average factorized stencil sizes per level (memory estimates).
    StencilSizeSeries sizesU, sizesV;
    // The limit curves' derivative at a vertex, per direction class.
    std::vector<double> derivatives[2];
};

LimitTangents LagrangeSurface::GetLimitTangents(const topology::QuadTopology& level,
                                                int vertex) const {
    if (_rules->general && !IsPlainGrid(level)) {
        return _rules->general->GetLimitTangents(level, vertex);
    }
    return GetGridTangents(level, vertex, _rules->derivatives);
}

bool LagrangeSurface::AcceptsAnyPolygons() const {
    return _rules->general != nullptr;
}

double LagrangeSurface::GetSplitOmega() const {
    return _rules->general ? _rules->general->GetSplitOmega() : 1.0;
}

bool LagrangeSurface::ModelsTags() const {
    return _rules->general != nullptr;
}

LagrangeSurface::LagrangeSurface(const mask::LagrangeMask& maskU, const mask::LagrangeMask& maskV,
                                 EndMode ends)
    : _rules(std::make_shared<Rules>(maskU, maskV, ends))
    , _arity{maskU.GetArity(), maskV.GetArity()} {}

LagrangeSurface::LagrangeSurface(int arityU, int arityV, int pointsU, int pointsV, EndMode ends)
    : LagrangeSurface(mask::LagrangeMask(arityU, pointsU), mask::LagrangeMask(arityV, pointsV),
                      ends) {}

std::string LagrangeSurface::GetName() const {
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

void LagrangeSurface::Prepare(topology::QuadTopology& level0) const {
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

int LagrangeSurface::GetMaxLevelStencilSize() const {
    const int u = _rules->masks[0].GetNumPoints() + _rules->curveU.GetNumAuxiliarySources();
    const int v = _rules->masks[1].GetNumPoints() + _rules->curveV.GetNumAuxiliarySources();
    return u * v;
}

double LagrangeSurface::GetFactorizedReach(int directionClass) const {
    // Twice the support radius (n(N+2) - 1)/(n - 1) of the basis function, in coarse units.
    const mask::LagrangeMask& m = _rules->masks[directionClass];
    const double n = m.GetArity();
    return 2.0 * (n * (m.GetHalfWidth() + 2) - 1) / (n - 1);
}

double LagrangeSurface::GetFactorizedStencilSize(int level) const {
    // A tensor-product stencil is the product of the two curve stencils.
    return _rules->sizesU.Get(level) * _rules->sizesV.Get(level);
}

void LagrangeSurface::Refine(const topology::QuadRefinement& refinement, const Point3d* src,
                             Point3d* dst) const {
    if (_rules->general && !IsPlainGrid(refinement.GetParent())) {
        return _rules->general->Refine(refinement, src, dst);
    }
    RefineLevel<double>({&_rules->curveU, &_rules->curveV}, refinement, src, dst);
}

void LagrangeSurface::Refine(const topology::QuadRefinement& refinement,
                             const SparseStencil<double>* src, SparseStencil<double>* dst) const {
    if (_rules->general && !IsPlainGrid(refinement.GetParent())) {
        return _rules->general->Refine(refinement, src, dst);
    }
    RefineLevel<double>({&_rules->curveU, &_rules->curveV}, refinement, src, dst);
}

} // namespace stencils
} // namespace isubd
