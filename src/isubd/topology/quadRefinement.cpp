#include "isubd/topology/quadRefinement.h"
#include "isubd/topology/parallel.h"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

namespace isubd {
namespace topology {

namespace {

// Interior segment indices of a face's grid. For 2 x 2 they follow Far's order: the
// segments from the face point to the edge points of local edges 0, 1, 2, 3.
int HorizontalInterior(int na, int nb, int a, int b) {
    if (na == 2 && nb == 2) {
        return a == 0 ? 3 : 1;
    }
    return (b - 1) * na + a;
}

int VerticalInterior(int na, int nb, int a, int b) {
    if (na == 2 && nb == 2) {
        return b == 0 ? 0 : 2;
    }
    return (nb - 1) * na + (a - 1) * nb + b;
}

} // namespace

RefinedCounts CountRefined(const QuadTopology& parent, int arity0, int arity1) {
    const int arity[2] = {arity0, arity1};
    RefinedCounts c{parent.GetNumVertices(), 0, 0};
    for (int f = 0; f < parent.GetNumFaces(); ++f) {
        const long long na = arity[parent.GetEdgeDirection(parent.GetFaceEdges(f)[0])];
        const long long nb = arity[parent.GetEdgeDirection(parent.GetFaceEdges(f)[1])];
        c.vertices += (na - 1) * (nb - 1);
        c.faces += na * nb;
        c.edges += (na - 1) * nb + (nb - 1) * na;
    }
    for (int e = 0; e < parent.GetNumEdges(); ++e) {
        const long long k = arity[parent.GetEdgeDirection(e)];
        c.vertices += k - 1;
        c.edges += k;
    }
    return c;
}

void QuadRefinement::ReleaseRules() {
    std::vector<int>().swap(_faceChildVertexOffsets);
    std::vector<int>().swap(_faceChildEdgeOffsets);
    std::vector<int>().swap(_edgeChildVertexOffsets);
    std::vector<int>().swap(_edgeChildEdgeOffsets);
}

int QuadRefinement::EdgeChildSegment(int face, int localEdge, int segmentFromCorner) const {
    const int e = _parent->GetFaceEdges(face)[localEdge];
    const int k = EdgeArity(e);
    const bool forward =
        _parent->GetEdgeVertices(e)[0] == _parent->GetFaceVertices(face)[localEdge];
    return EdgeChildEdgeOffset(e) + (forward ? segmentFromCorner : k - 1 - segmentFromCorner);
}

QuadRefinement::QuadRefinement(const QuadTopology& parent, int arity0, int arity1,
                               ChildTopology child)
    : _parent(&parent)
    , _arity{arity0, arity1} {
    if (arity0 < 2 || arity1 < 2) {
        throw std::invalid_argument("refinement arity must be at least 2");
    }
    if (!parent.IsComplete()) {
        throw std::logic_error("QuadRefinement needs a complete parent topology");
    }
    const std::vector<int> childFaceOffsets = PopulateChildOffsets();
    if (child == ChildTopology::Full) {
        BuildChild(childFaceOffsets);
        return;
    }
    if (child == ChildTopology::Deferred) {
        _child = QuadTopology::CreateWithEdges(_numChildVertices, {}, {}, {}, {}, false);
        _childTopology = ChildTopology::Deferred;
        return;
    }
    BuildFacesOnly(childFaceOffsets);
}

// Faces only (the last level of a refinement: what its output needs), as Far's minimal
// last level; CompleteChild() adds the rest.
void QuadRefinement::BuildFacesOnly(const std::vector<int>& childFaceOffsets) {
    std::vector<int> faceVerts;
    PopulateChildFaces(childFaceOffsets, faceVerts, nullptr);
    _child =
        QuadTopology::CreateWithEdges(_numChildVertices, std::move(faceVerts), {}, {}, {}, false);
    _childTopology = ChildTopology::FacesOnly;
    PropagateTags(childFaceOffsets);
}

// The complete child: edges, faces with their edges, derived relations, tags.
void QuadRefinement::BuildChild(const std::vector<int>& childFaceOffsets) {
    std::vector<int> edgeVerts;
    std::vector<unsigned char> edgeDirs;
    PopulateChildEdges(edgeVerts, edgeDirs);
    std::vector<int> faceVerts, faceEdges;
    PopulateChildFaces(childFaceOffsets, faceVerts, &faceEdges);
    _child =
        QuadTopology::CreateWithEdges(_numChildVertices, std::move(faceVerts), std::move(faceEdges),
                                      std::move(edgeVerts), std::move(edgeDirs), true);
    _childTopology = ChildTopology::Full;
    PropagateTags(childFaceOffsets);
}

std::vector<int> QuadRefinement::GetChildFaceOffsets() const {
    std::vector<int> childFaceOffsets(_parent->GetNumFaces() + 1, 0);
    for (int f = 0; f < _parent->GetNumFaces(); ++f) {
        childFaceOffsets[f + 1] = childFaceOffsets[f] + GetFaceArityA(f) * GetFaceArityB(f);
    }
    return childFaceOffsets;
}

void QuadRefinement::BuildDeferredFaces() {
    if (_childTopology == ChildTopology::Deferred) {
        BuildFacesOnly(GetChildFaceOffsets());
    }
}

void QuadRefinement::CompleteChild() {
    if (_childTopology != ChildTopology::Full) {
        if (!_parent->IsComplete()) {
            throw std::logic_error("QuadRefinement::CompleteChild needs the parent's rings");
        }
        BuildChild(GetChildFaceOffsets());
    } else {
        _child.Complete();
    }
}

// Offsets of each component's children.
std::vector<int> QuadRefinement::PopulateChildOffsets() {
    const QuadTopology& parent = *_parent;
    const int numFaces = parent.GetNumFaces(), numEdges = parent.GetNumEdges();
    const bool stored = !IsUniform();
    if (stored) {
        _faceChildVertexOffsets.resize(numFaces);
        _faceChildEdgeOffsets.resize(numFaces);
        _edgeChildVertexOffsets.resize(numEdges);
        _edgeChildEdgeOffsets.resize(numEdges);
    }
    std::vector<int> childFaceOffsets(numFaces + 1, 0);
    long long nextVertex = parent.GetNumVertices(), nextEdge = 0;
    for (int f = 0; f < numFaces; ++f) {
        const int na = GetFaceArityA(f), nb = GetFaceArityB(f);
        if (stored) {
            _faceChildVertexOffsets[f] = static_cast<int>(nextVertex);
            _faceChildEdgeOffsets[f] = static_cast<int>(nextEdge);
        }
        nextVertex += (na - 1) * (nb - 1);
        nextEdge += (na - 1) * nb + (nb - 1) * na;
        childFaceOffsets[f + 1] = childFaceOffsets[f] + na * nb;
    }
    _firstFromEdges = static_cast<int>(nextVertex);
    _firstChildEdgeFromEdges = static_cast<int>(nextEdge);
    for (int e = 0; e < numEdges; ++e) {
        const int k = EdgeArity(e);
        if (stored) {
            _edgeChildVertexOffsets[e] = static_cast<int>(nextVertex);
            _edgeChildEdgeOffsets[e] = static_cast<int>(nextEdge);
        }
        nextVertex += k - 1;
        nextEdge += k;
    }
    _numChildVertices = static_cast<int>(nextVertex);
    _numChildEdges = static_cast<int>(nextEdge);
    return childFaceOffsets;
}

namespace {

// The element whose children hold child vertex v: offsets rise strictly (every face and
// edge has at least one interior child).
int FindOwner(const std::vector<int>& offsets, int v) {
    return static_cast<int>(std::upper_bound(offsets.begin(), offsets.end(), v) - offsets.begin()) -
           1;
}

} // namespace

// Where a child vertex lies: a parent vertex at its first face's corner, a face's interior
// point, an edge's point seen from its first face.
QuadRefinement::Home QuadRefinement::GetChildVertexHome(int v) const {
    const QuadTopology& parent = *_parent;
    const bool uniform = IsUniform();
    if (v < parent.GetNumVertices()) {
        if (parent.GetNumVertexFaces(v) == 0) {
            return Home{-1, 0, 0};
        }
        const int f = parent.GetVertexFace(v, 0), c = parent.GetVertexFaceCorner(v, 0);
        const int na = GetFaceArityA(f), nb = GetFaceArityB(f);
        const int a[4] = {0, na, na, 0}, b[4] = {0, 0, nb, nb};
        return Home{f, a[c], b[c]};
    }
    if (v < _firstFromEdges) {
        const int first = parent.GetNumVertices();
        const int f = uniform ? (v - first) / ((_arity[0] - 1) * (_arity[0] - 1))
                              : FindOwner(_faceChildVertexOffsets, v);
        const int na = GetFaceArityA(f);
        const int local = v - FaceChildVertexOffset(f);
        return Home{f, local % (na - 1) + 1, local / (na - 1) + 1};
    }
    const int e =
        uniform ? (v - _firstFromEdges) / (_arity[0] - 1) : FindOwner(_edgeChildVertexOffsets, v);
    const int p = v - EdgeChildVertexOffset(e) + 1; // from the edge's first vertex
    const int f = parent.GetEdgeFaces(e)[0];
    int le = 0;
    while (parent.GetFaceEdges(f)[le] != e) {
        ++le;
    }
    const int na = GetFaceArityA(f), nb = GetFaceArityB(f);
    const int k = EdgeArity(e);
    // The parameter from the corner the face's local edge starts at.
    const bool forward = parent.GetEdgeVertices(e)[0] == parent.GetFaceVertices(f)[le];
    const int t = forward ? p : k - p;
    const int a[4] = {t, na, na - t, 0}, b[4] = {0, t, nb, nb - t};
    return Home{f, a[le], b[le]};
}

// Child edges: interior segments of faces, then segments of edges.
void QuadRefinement::PopulateChildEdges(std::vector<int>& edgeVerts,
                                        std::vector<unsigned char>& edgeDirs) const {
    edgeVerts.assign(2 * static_cast<std::size_t>(_numChildEdges), 0);
    edgeDirs.assign(_numChildEdges, 0);
    PopulateChildEdgesFromFaces(edgeVerts, edgeDirs);
    PopulateChildEdgesFromEdges(edgeVerts, edgeDirs);
}

// Vertices and direction classes of the interior segments of every face.
void QuadRefinement::PopulateChildEdgesFromFaces(std::vector<int>& edgeVerts,
                                                 std::vector<unsigned char>& edgeDirs) const {
    const QuadTopology& parent = *_parent;
    const int numFaces = parent.GetNumFaces();
#pragma omp parallel for schedule(static) if (numFaces >= kMinParallelItems)
    for (int f = 0; f < numFaces; ++f) {
        const int na = GetFaceArityA(f), nb = GetFaceArityB(f);
        const int* fe = parent.GetFaceEdges(f);
        const bool farOrder = na == 2 && nb == 2;
        auto set = [&](int index, int v0, int v1, int dir) {
            const int e = FaceChildEdgeOffset(f) + index;
            edgeVerts[2 * e] = v0;
            edgeVerts[2 * e + 1] = v1;
            edgeDirs[e] = static_cast<unsigned char>(dir);
        };
        for (int b = 1; b < nb; ++b) {
            for (int a = 0; a < na; ++a) {
                const int p = GetGridVertex(f, a, b), q = GetGridVertex(f, a + 1, b);
                // Far orients its face edges from the face point outwards.
                const bool fromCentre = !farOrder || a == 1;
                set(HorizontalInterior(na, nb, a, b), fromCentre ? p : q, fromCentre ? q : p,
                    parent.GetEdgeDirection(fe[0]));
            }
        }
        for (int a = 1; a < na; ++a) {
            for (int b = 0; b < nb; ++b) {
                const int p = GetGridVertex(f, a, b), q = GetGridVertex(f, a, b + 1);
                const bool fromCentre = !farOrder || b == 1;
                set(VerticalInterior(na, nb, a, b), fromCentre ? p : q, fromCentre ? q : p,
                    parent.GetEdgeDirection(fe[1]));
            }
        }
    }
}

// Vertices and direction classes of the segments of every edge.
void QuadRefinement::PopulateChildEdgesFromEdges(std::vector<int>& edgeVerts,
                                                 std::vector<unsigned char>& edgeDirs) const {
    const QuadTopology& parent = *_parent;
    const int numEdges = parent.GetNumEdges();
    for (int e = 0; e < numEdges; ++e) {
        const int k = EdgeArity(e);
        const auto ev = parent.GetEdgeVertices(e);
        for (int t = 0; t < k; ++t) {
            const int c = EdgeChildEdgeOffset(e) + t;
            const int p = t == 0 ? ev[0] : EdgeChildVertexOffset(e) + t - 1;
            const int q = t == k - 1 ? ev[1] : EdgeChildVertexOffset(e) + t;
            // Far orients both halves of a split edge from the edge point outwards.
            const bool farOrder = k == 2;
            edgeVerts[2 * c] = farOrder && t == 0 ? q : p;
            edgeVerts[2 * c + 1] = farOrder && t == 0 ? p : q;
            edgeDirs[c] = static_cast<unsigned char>(parent.GetEdgeDirection(e));
        }
    }
}

void QuadRefinement::FillGrid(int f, int na, int nb, int* grid) const {
    // GetGridVertex at every (a, b): the four sides as GetFaceEdgeVertex walks them (sides 2
    // and 3 run against a and b), then the interior.
    const int row = na + 1;
    for (int a = 0; a <= na; ++a) {
        grid[a] = GetFaceEdgeVertex(f, 0, a);
        grid[nb * row + a] = GetFaceEdgeVertex(f, 2, na - a);
    }
    const int first = FaceChildVertexOffset(f);
    for (int b = 1; b < nb; ++b) {
        grid[b * row + na] = GetFaceEdgeVertex(f, 1, b);
        grid[b * row] = GetFaceEdgeVertex(f, 3, nb - b);
        for (int a = 1; a < na; ++a) {
            grid[b * row + a] = first + (b - 1) * (na - 1) + (a - 1);
        }
    }
}

// Child faces, cell by cell; faces are independent, so they run in parallel.
void QuadRefinement::PopulateChildFaces(const std::vector<int>& childFaceOffsets,
                                        std::vector<int>& faceVerts,
                                        std::vector<int>* faceEdgesOrNull) const {
    const int numFaces = _parent->GetNumFaces();
    const int numChildFaces = childFaceOffsets.back();
    faceVerts.assign(4 * static_cast<std::size_t>(numChildFaces), 0);
    std::vector<int> noEdges;
    std::vector<int>& faceEdges = faceEdgesOrNull ? *faceEdgesOrNull : noEdges;
    faceEdges.assign(faceEdgesOrNull ? 4 * static_cast<std::size_t>(numChildFaces) : 0, 0);
    const bool withEdges = faceEdgesOrNull != nullptr;
#pragma omp parallel for schedule(static) if (numFaces >= kMinParallelItems)
    for (int f = 0; f < numFaces; ++f) {
        const int na = GetFaceArityA(f), nb = GetFaceArityB(f);
        auto horizontal = [&](int a, int b) { // segment (a, b) - (a + 1, b)
            if (b == 0) {
                return EdgeChildSegment(f, 0, a);
            }
            if (b == nb) {
                return EdgeChildSegment(f, 2, na - a - 1);
            }
            return FaceChildEdgeOffset(f) + HorizontalInterior(na, nb, a, b);
        };
        auto vertical = [&](int a, int b) { // segment (a, b) - (a, b + 1)
            if (a == 0) {
                return EdgeChildSegment(f, 3, nb - b - 1);
            }
            if (a == na) {
                return EdgeChildSegment(f, 1, b);
            }
            return FaceChildEdgeOffset(f) + VerticalInterior(na, nb, a, b);
        };
        // The face's grid of child vertices, each looked up once (not four times).
        thread_local std::vector<int> grid;
        const int row = na + 1;
        grid.resize(static_cast<std::size_t>(row) * (nb + 1));
        FillGrid(f, na, nb, grid.data());
        std::size_t out = 4 * static_cast<std::size_t>(childFaceOffsets[f]);
        for (int b = 0; b < nb; ++b) {
            for (int i = 0; i < na; ++i) {
                const int a = (b % 2 == 0) ? i : na - 1 - i;
                faceVerts[out] = grid[b * row + a];
                faceVerts[out + 1] = grid[b * row + a + 1];
                faceVerts[out + 2] = grid[(b + 1) * row + a + 1];
                faceVerts[out + 3] = grid[(b + 1) * row + a];
                if (withEdges) {
                    faceEdges[out] = horizontal(a, b);
                    faceEdges[out + 1] = vertical(a + 1, b);
                    faceEdges[out + 2] = horizontal(a, b + 1);
                    faceEdges[out + 3] = vertical(a, b);
                }
                out += 4;
            }
        }
    }
}

namespace {

// Sdc's uniform rule: one level less, fractional sharpness ends, infinite stays.
float Decrement(float s) {
    if (s >= QuadTopology::kInfiniteSharpness) {
        return QuadTopology::kInfiniteSharpness;
    }
    return s > 1.0f ? s - 1.0f : 0.0f;
}

// OpenSubdiv's Chaikin rule (Sdc::Crease::SubdivideEdgeSharpnessAtVertex) for the child
// segment of `edge` at its end `vertex`: 3/4 of its sharpness plus 1/4 of the mean of the
// other semi-sharp edges there, less one.
float ChaikinAtVertex(const QuadTopology& parent, int edge, int vertex) {
    const float s = parent.GetEdgeSharpness(edge);
    const int n = parent.GetNumVertexEdges(vertex);
    if (n < 2 || s <= 0.0f || s >= QuadTopology::kInfiniteSharpness) {
        return Decrement(s);
    }
    float sum = 0.0f;
    int count = 0;
    for (int i = 0; i < n; ++i) {
        const float x = parent.GetEdgeSharpness(parent.GetVertexEdge(vertex, i));
        if (x > 0.0f && x < QuadTopology::kInfiniteSharpness) {
            sum += x;
            ++count;
        }
    }
    float child = s;
    if (count > 1) {
        child = 0.75f * s + 0.25f * ((sum - s) / static_cast<float>(count - 1));
    }
    child -= 1.0f;
    return child > 0.0f ? child : 0.0f;
}

} // namespace

// Tags passed to the child: every segment of an edge gets its sharpness decremented (Sdc's
// uniform rule; with Chaikin, the end segments follow OpenSubdiv's rule at their parent
// vertex and the middle segments of an edge of arity > 2, which touch no parent vertex,
// the uniform one); vertices keep theirs, decremented. Interior segments of faces are
// smooth. The children of a hole are holes.
void QuadRefinement::PropagateTags(const std::vector<int>& childFaceOffsets) {
    const QuadTopology& parent = *_parent;
    _child.SetChaikin(parent.IsChaikin());
    if (parent.HasSharpEdges() && _childTopology == ChildTopology::Full) {
        for (int e = 0; e < parent.GetNumEdges(); ++e) {
            const float s = parent.GetEdgeSharpness(e);
            if (!(s > 0.0f)) {
                continue;
            }
            const int k = EdgeArity(e);
            const auto ev = parent.GetEdgeVertices(e);
            for (int t = 0; t < k; ++t) {
                float child = Decrement(s);
                if (parent.IsChaikin() && (t == 0 || t == k - 1)) {
                    child = ChaikinAtVertex(parent, e, ev[t == 0 ? 0 : 1]);
                }
                _child.SetEdgeSharpness(EdgeChildEdgeOffset(e) + t, child);
            }
        }
    }
    if (parent.HasCornerVertices()) {
        for (int v = 0; v < parent.GetNumVertices(); ++v) {
            _child.SetVertexSharpness(v, Decrement(parent.GetVertexSharpness(v)));
        }
    }
    if (parent.HasHoles()) {
        for (int f = 0; f < parent.GetNumFaces(); ++f) {
            if (parent.IsFaceHole(f)) {
                for (int c = childFaceOffsets[f]; c < childFaceOffsets[f + 1]; ++c) {
                    _child.SetFaceHole(c, true);
                }
            }
        }
    }
    if (parent.HasTwins()) {
        PropagateTwins();
    }
}

// Vertex twins stay; the children of twin edges are twins, matched along the edges'
// directions (a twin may run the other way). A child of a cut edge is a vertex of two
// non-manifold edges (its halves) with a fan per face of the edge: with three faces or
// more, more faces than edges, so it is on an interior non-manifold crease and a crease
// vertex of each fan, as its halves are; otherwise (two faces that traverse the edge the
// same way) a corner of each fan (docs/kobbelt.md section 7), its children's curves ending
// there too.
void QuadRefinement::PropagateTwins() {
    const QuadTopology& parent = *_parent;
    std::unordered_map<int, int> original;
    for (const auto& t : parent.GetVertexTwins()) {
        original.emplace(t[0], t[1]);
    }
    auto originalOf = [&](int v) {
        auto it = original.find(v);
        return it == original.end() ? v : it->second;
    };
    std::vector<std::array<int, 2>> vertexTwins = parent.GetVertexTwins(), edgeTwins;
    std::vector<unsigned char> onCrease;
    const std::vector<std::array<int, 2>>& parentTwins = parent.GetEdgeTwins();
    for (std::size_t i = 0; i < parentTwins.size(); ++i) {
        const int e = parentTwins[i][0], o = parentTwins[i][1];
        const bool crease = parent.IsEdgeTwinOnCrease(i);
        const int k = EdgeArity(e);
        if (k != EdgeArity(o)) {
            throw std::invalid_argument("the copies of a cut edge have different arities");
        }
        const bool same =
            originalOf(parent.GetEdgeVertices(e)[0]) == originalOf(parent.GetEdgeVertices(o)[0]);
        for (int p = 1; p < k; ++p) {
            const int twin = EdgeChildVertexOffset(e) + p - 1;
            const int of = EdgeChildVertexOffset(o) + (same ? p : k - p) - 1;
            vertexTwins.push_back({twin, of});
            if (!crease) {
                _child.SetVertexCorner(twin, true);
                _child.SetVertexCorner(of, true);
            }
        }
        for (int s = 0; s < k; ++s) {
            edgeTwins.push_back(
                {EdgeChildEdgeOffset(e) + s, EdgeChildEdgeOffset(o) + (same ? s : k - 1 - s)});
            onCrease.push_back(crease ? 1 : 0);
        }
    }
    _child.SetTwins(std::move(vertexTwins), std::move(edgeTwins), std::move(onCrease));
}

} // namespace topology
} // namespace isubd
