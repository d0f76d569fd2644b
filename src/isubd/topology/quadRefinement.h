#ifndef ISUBD_TOPOLOGY_QUAD_REFINEMENT_H
#define ISUBD_TOPOLOGY_QUAD_REFINEMENT_H

#include "isubd/topology/quadTopology.h"

#include <vector>

namespace isubd {
namespace topology {

/// \brief n x m topological refinement of a quad mesh: every quad becomes n*m quads.
///
/// The arity of an edge is given by its direction class (QuadTopology::GetEdgeDirection):
/// arity[0] along class-0 edges, arity[1] along class-1 edges. A face has na x nb cells,
/// na the arity of its local edge 0, nb that of its local edge 1; its local grid point
/// (a, b), 0 <= a <= na, 0 <= b <= nb, is corner0 + a/na (corner1 - corner0) +
/// b/nb (corner3 - corner0).
///
/// Numbering, in the groups of Far's uniform refinement (vertices first):
/// - child vertices: one per parent vertex (same index); then, per parent face, its
///   (na-1)(nb-1) interior points, b outer and a inner; then, per parent edge, its k-1
///   interior points (k its arity) from its first vertex to its second;
/// - child faces: per parent face, its na*nb cells in boustrophedon order (row b = 0 with a
///   rising, row 1 with a falling, ...), each cell's vertices counter-clockwise from its
///   (a, b) corner;
/// - child edges: per parent face its interior segments, then per parent edge its k
///   segments from its first vertex to its second.
/// For n = m = 2 this is exactly Far::TopologyRefiner's uniform refinement (tested against
/// the Bilinear scheme): faces, face-vertices and vertex order, and edge order.
class QuadRefinement {
public:
    /// Where a child vertex lies: a parent face (-1 for the child of an isolated vertex)
    /// and the point (a, b) of its local grid.
    struct Home {
        int face;
        int a, b;
    };

    /// What the constructor builds of the child.
    enum class ChildTopology {
        Full,      ///< faces, edges and the derived relations: to refine it further
        FacesOnly, ///< its faces (Far's minimal last level); CompleteChild() adds the rest
        /// its vertex count only: the rules can run, and BuildDeferredFaces() adds the faces
        /// afterwards, once the parent needs no more than its faces and edges (one-shot
        /// refinement: the faces then reuse the memory of the parent's rings)
        Deferred,
    };

    /// The parent must be complete (QuadTopology::IsComplete).
    QuadRefinement(const QuadTopology& parent, int arity0, int arity1,
                   ChildTopology child = ChildTopology::Full);

    const QuadTopology& GetParent() const { return *_parent; }
    const QuadTopology& GetChild() const { return _child; }
    /// Derives the rest of the child's topology, to refine it further.
    void CompleteChild();
    /// The faces of a ChildTopology::Deferred child (then as FacesOnly). Reads only the
    /// parent's faces, edges and tags (QuadTopology::ReleaseDerived may have run).
    void BuildDeferredFaces();
    /// Frees what only the rules of this refinement use (the child offsets), keeping the
    /// child: once the child's vertex data exists, only a further refinement of the child
    /// needs anything of it.
    void ReleaseRules();
    /// The child's emitted mesh, moved out (QuadTopology::TakeEmittedMesh).
    QuadTopology::EmittedMesh TakeChildMesh() { return _child.TakeEmittedMesh(); }
    /// Frees the child's derived relations (QuadTopology::ReleaseDerived).
    void ReleaseChildDerived() { _child.ReleaseDerived(); }
    /// Frees the child topology too (QuadTopology::Release), once it has been refined.
    void ReleaseChild() {
        ReleaseRules();
        _child.Release();
    }

    int GetArity(int directionClass) const { return _arity[directionClass]; }
    /// na, nb of a parent face.
    int GetFaceArityA(int face) const { return GetFaceArity(face, 0); }
    int GetFaceArityB(int face) const { return GetFaceArity(face, 1); }

    int GetNumChildVertices() const { return _child.GetNumVertices(); }
    int GetFirstChildVertexFromFaces() const { return _parent->GetNumVertices(); }
    int GetFirstChildVertexFromEdges() const { return _firstFromEdges; }
    /// Derived from the offsets when asked (not stored: one-shot refinement does not need
    /// them); O(1) when both arities are equal, else a binary search.
    Home GetChildVertexHome(int childVertex) const;

    /// The child vertex at local grid point (a, b) of a parent face.
    int GetGridVertex(int face, int a, int b) const {
        const int na = GetFaceArityA(face), nb = GetFaceArityB(face);
        const int* fv = _parent->GetFaceVertices(face);
        if (b == 0) {
            return a == 0 ? fv[0] : a == na ? fv[1] : EdgeChildVertex(face, 0, a);
        }
        if (b == nb) {
            return a == 0 ? fv[3] : a == na ? fv[2] : EdgeChildVertex(face, 2, na - a);
        }
        if (a == na) {
            return EdgeChildVertex(face, 1, b);
        }
        if (a == 0) {
            return EdgeChildVertex(face, 3, nb - b);
        }
        return FaceChildVertexOffset(face) + (b - 1) * (na - 1) + (a - 1);
    }
    /// The child vertex at parameter t of a parent face's local edge k, counted from the
    /// edge's first corner in the face's order (t = 0 and t = the edge's arity are the
    /// corners): GetGridVertex along the face's boundary, without its case analysis.
    int GetFaceEdgeVertex(int face, int k, int t) const {
        const int n = GetFaceArity(face, k);
        const int* fv = _parent->GetFaceVertices(face);
        return t == 0 ? fv[k] : t == n ? fv[(k + 1) & 3] : EdgeChildVertex(face, k, t);
    }
    /// The child vertex at parameter s (1 .. arity-1) of a parent edge, counted from its
    /// first vertex.
    int GetEdgeChildVertex(int edge, int s) const { return EdgeChildVertexOffset(edge) + s - 1; }

private:
    // The phases of the constructor, in order; each names what it produces.
    // The first child vertex and edge of every parent face and edge, and the child counts;
    // returns the first child face of every parent face (numFaces + 1 entries).
    std::vector<int> PopulateChildOffsets();
    // The child's edge vertices and direction classes, sized here.
    void PopulateChildEdges(std::vector<int>& edgeVerts,
                            std::vector<unsigned char>& edgeDirs) const;
    // Those of the interior segments of every parent face.
    void PopulateChildEdgesFromFaces(std::vector<int>& edgeVerts,
                                     std::vector<unsigned char>& edgeDirs) const;
    // Those of the segments of every parent edge.
    void PopulateChildEdgesFromEdges(std::vector<int>& edgeVerts,
                                     std::vector<unsigned char>& edgeDirs) const;
    // GetGridVertex(f, a, b) at grid[b (na + 1) + a] for all 0 <= a <= na, 0 <= b <= nb.
    void FillGrid(int f, int na, int nb, int* grid) const;
    // The child's face vertices and face edges, sized here.
    void PopulateChildFaces(const std::vector<int>& childFaceOffsets, std::vector<int>& faceVerts,
                            std::vector<int>* faceEdgesOrNull) const;
    // _child in full from the offsets.
    void BuildChild(const std::vector<int>& childFaceOffsets);
    // _child with its faces and tags only.
    void BuildFacesOnly(const std::vector<int>& childFaceOffsets);
    // The first child face of every parent face (numFaces + 1 entries).
    std::vector<int> GetChildFaceOffsets() const;
    // The child's sharp edges, corners and holes, from the parent's.
    void PropagateTags(const std::vector<int>& childFaceOffsets);
    // The child's twins, from the parent's: corners but on interior non-manifold creases.
    void PropagateTwins();

    // Inline: every child face and rule asks for them. With equal arities (the usual case)
    // no direction class is read.
    bool IsUniform() const { return _arity[0] == _arity[1]; }
    int EdgeArity(int edge) const {
        return IsUniform() ? _arity[0] : _arity[_parent->GetEdgeDirection(edge)];
    }
    int GetFaceArity(int face, int local) const {
        return EdgeArity(_parent->GetFaceEdges(face)[local]);
    }
    int EdgeChildVertex(int face, int localEdge, int param) const {
        const int e = _parent->GetFaceEdges(face)[localEdge];
        const bool forward =
            _parent->GetEdgeVertices(e)[0] == _parent->GetFaceVertices(face)[localEdge];
        return EdgeChildVertexOffset(e) + (forward ? param : EdgeArity(e) - param) - 1;
    }
    int EdgeChildSegment(int face, int localEdge, int segmentFromCorner) const;
    // The first child vertex (edge) of each parent face and edge: arithmetic with equal
    // arities (no arrays: they were a tenth of a one-shot level's memory), else stored.
    int FaceChildVertexOffset(int face) const {
        return IsUniform() ? _parent->GetNumVertices() + face * (_arity[0] - 1) * (_arity[0] - 1)
                           : _faceChildVertexOffsets[face];
    }
    int FaceChildEdgeOffset(int face) const {
        return IsUniform() ? face * 2 * _arity[0] * (_arity[0] - 1) : _faceChildEdgeOffsets[face];
    }
    int EdgeChildVertexOffset(int edge) const {
        return IsUniform() ? _firstFromEdges + edge * (_arity[0] - 1)
                           : _edgeChildVertexOffsets[edge];
    }
    int EdgeChildEdgeOffset(int edge) const {
        return IsUniform() ? _firstChildEdgeFromEdges + edge * _arity[0]
                           : _edgeChildEdgeOffsets[edge];
    }

    const QuadTopology* _parent;
    int _arity[2];
    // Empty with equal arities (see FaceChildVertexOffset).
    std::vector<int> _faceChildVertexOffsets; // first interior child vertex of each face
    std::vector<int> _faceChildEdgeOffsets;   // first interior child edge of each face
    std::vector<int> _edgeChildVertexOffsets; // first child vertex of each edge
    std::vector<int> _edgeChildEdgeOffsets;   // first child edge of each edge
    int _firstFromEdges = 0, _firstChildEdgeFromEdges = 0;
    int _numChildVertices = 0, _numChildEdges = 0;
    QuadTopology _child;
    ChildTopology _childTopology = ChildTopology::Full; // what _child holds so far
};

/// Number of child vertices, faces and edges of an n x m refinement, without building it.
struct RefinedCounts {
    long long vertices, faces, edges;
};
RefinedCounts CountRefined(const QuadTopology& parent, int arity0, int arity1);

} // namespace topology
} // namespace isubd

#endif // ISUBD_TOPOLOGY_QUAD_REFINEMENT_H
