#ifndef ISUBD_TOPOLOGY_QUAD_TOPOLOGY_H
#define ISUBD_TOPOLOGY_QUAD_TOPOLOGY_H

#include <array>
#include <vector>

namespace isubd {
namespace topology {

/// Throws std::invalid_argument naming the face if one of its `size` vertex indices is out
/// of range or repeated.
void CheckFace(int face, const int* vertices, int size, int numVertices);

/// \brief Compact topology of a manifold, consistently oriented all-quad mesh.
///
/// Faces have four vertices, counter-clockwise; local edge k of a face joins its corners k
/// and k+1. Edges are numbered in the order Far's Vtr::Level creates them from face-vertices
/// (first appearance, iterating faces and their edges), so that an isubd level 0 lines up
/// with a Far::TopologyRefiner built from the same faces. One-rings are ordered
/// counter-clockwise, starting, at a boundary vertex, from the face whose outgoing edge is
/// on the boundary.
///
/// Each edge also carries a direction class (0 or 1): opposite edges of a face share it,
/// adjacent edges differ. Tensor-product schemes with different rules along the two
/// directions use it; see AssignDirections().
class QuadTopology {
public:
    QuadTopology() = default;

    /// Builds from four vertex indices per face. Throws std::invalid_argument with a
    /// one-line message naming the element for: an index out of range, a face that repeats
    /// a vertex, an edge with more than two faces, two faces that traverse an edge in the
    /// same direction, and a vertex whose faces form more than one fan. Vertices with no
    /// face are allowed (isolated).
    static QuadTopology Create(int numVertices, const std::vector<int>& faceVertices);

    /// Builds with the edges given (e.g. by a refinement, to keep Far's child-edge order):
    /// faceEdges holds four edge indices per face, edgeVertices two vertices per edge.
    /// With complete = false only faces, edges and directions are kept (what the last
    /// level of a refinement needs, as Far's minimal topology); Complete() derives the rest.
    static QuadTopology CreateWithEdges(int numVertices, std::vector<int> faceVertices,
                                        std::vector<int> faceEdges, std::vector<int> edgeVertices,
                                        std::vector<unsigned char> edgeDirections,
                                        bool complete = true);

    /// Whether edge-faces, adjacency and one-rings are available.
    bool IsComplete() const { return _complete; }
    /// Derives edge-faces, adjacency and one-rings if they are missing.
    void Complete();
    /// Frees the derived relations (edge-faces, adjacency, one-rings), keeping faces,
    /// edges, directions and tags: what a refinement's child faces read, once its rules
    /// have run. IsComplete() is then false.
    void ReleaseDerived();
    /// Frees everything but the vertex count (e.g. a level whose children exist and whose
    /// vertex data has been refined); the topology is then empty.
    void Release() {
        const int numVertices = _numVertices;
        *this = QuadTopology();
        _numVertices = numVertices;
    }

    int GetNumVertices() const { return _numVertices; }
    int GetNumFaces() const { return static_cast<int>(_faceVerts.size() / 4); }
    int GetNumEdges() const { return static_cast<int>(_edgeVerts.size() / 2); }

    const int* GetFaceVertices(int face) const { return &_faceVerts[4 * face]; }
    const int* GetFaceEdges(int face) const { return &_faceEdges[4 * face]; }
    const std::vector<int>& GetFaceVertexIndices() const { return _faceVerts; }
    std::array<int, 2> GetEdgeVertices(int edge) const {
        return {_edgeVerts[2 * edge], _edgeVerts[2 * edge + 1]};
    }
    /// The faces of an edge: the second is -1 on a boundary edge.
    std::array<int, 2> GetEdgeFaces(int edge) const {
        return {_edgeFaces[2 * edge], _edgeFaces[2 * edge + 1]};
    }
    bool IsEdgeBoundary(int edge) const { return _edgeFaces[2 * edge + 1] < 0; }

    /// The face across local edge k of a face (-1 on a boundary), and that edge's local
    /// index in it.
    int GetFaceNeighbor(int face, int k) const { return _faceAdjacency[4 * face + k] >> 2; }
    int GetFaceNeighborEdge(int face, int k) const { return _faceAdjacency[4 * face + k] & 3; }
    bool HasFaceNeighbor(int face, int k) const { return _faceAdjacency[4 * face + k] >= 0; }

    /// Faces around a vertex, counter-clockwise, with the vertex's corner in each.
    int GetNumVertexFaces(int vertex) const {
        return _vertFaceOffsets[vertex + 1] - _vertFaceOffsets[vertex];
    }
    int GetVertexFace(int vertex, int i) const { return _vertFaces[_vertFaceOffsets[vertex] + i]; }
    int GetVertexFaceCorner(int vertex, int i) const {
        return _vertFaceCorners[_vertFaceOffsets[vertex] + i];
    }
    /// Edges around a vertex, counter-clockwise: the valence.
    int GetNumVertexEdges(int vertex) const {
        return _vertEdgeOffsets[vertex + 1] - _vertEdgeOffsets[vertex];
    }
    int GetVertexEdge(int vertex, int i) const { return _vertEdges[_vertEdgeOffsets[vertex] + i]; }
    bool IsVertexBoundary(int vertex) const { return _vertBoundary[vertex] != 0; }
    /// Whether a vertex is regular in a grid: valence 4 inside, 3 on a boundary, 2 at a
    /// corner; isolated vertices count as regular.
    bool IsVertexRegular(int vertex) const {
        const int valence = GetNumVertexEdges(vertex);
        return valence == 0 ||
               (IsVertexBoundary(vertex) ? valence == 3 || valence == 2 : valence == 4);
    }
    /// The vertices that are not (IsVertexRegular), counted when the topology is completed.
    int GetNumIrregularVertices() const { return _numIrregular; }
    /// The edge joining two vertices, or -1.
    int FindEdge(int a, int b) const;

    /// Sharpness of edges (creases) and vertices (corners), as OpenSubdiv's `t crease` /
    /// `t corner` tags and Far's weights give it, in float as Sdc keeps it: s says for how
    /// many more levels the sharp rules apply (docs/kobbelt.md section 8). Empty (all 0)
    /// until one is set; refinement passes it on, decremented.
    static constexpr float kInfiniteSharpness = 10.0f; // Sdc::Crease::SHARPNESS_INFINITE
    float GetEdgeSharpness(int edge) const {
        return _edgeSharpness.empty() ? 0.0f : _edgeSharpness[edge];
    }
    void SetEdgeSharpness(int edge, float sharpness);
    float GetVertexSharpness(int vertex) const {
        return _vertexSharpness.empty() ? 0.0f : _vertexSharpness[vertex];
    }
    void SetVertexSharpness(int vertex, float sharpness);
    /// Sharp in this level's rules (s >= 1); 0 < s < 1 blends the level (see below).
    bool IsEdgeSharp(int edge) const { return GetEdgeSharpness(edge) >= 1.0f; }
    bool IsVertexCorner(int vertex) const { return GetVertexSharpness(vertex) >= 1.0f; }
    /// Convenience for callers that know only sharp or smooth: true is infinitely sharp.
    void SetEdgeSharp(int edge, bool sharp) {
        SetEdgeSharpness(edge, sharp ? kInfiniteSharpness : 0.0f);
    }
    void SetVertexCorner(int vertex, bool corner) {
        SetVertexSharpness(vertex, corner ? kInfiniteSharpness : 0.0f);
    }
    /// Whether any edge (vertex) sharpness has been set, even if it is 0 now.
    bool HasSharpEdges() const { return !_edgeSharpness.empty(); }
    bool HasCornerVertices() const { return !_vertexSharpness.empty(); }
    /// Whether an edge or vertex has 0 < s < 1: the schemes then blend this level's points
    /// between the rules with those elements smooth and sharp. Kept as a count by the
    /// setters, so that asking costs nothing.
    bool HasFractionalSharpness() const { return _numFractional > 0; }
    /// OpenSubdiv's Chaikin crease method (`t creasemethod chaikin`) for the children's
    /// edge sharpness, else uniform; children inherit it.
    bool IsChaikin() const { return _chaikin; }
    void SetChaikin(bool chaikin) { _chaikin = chaikin; }

    /// Holes (Far's): faces that take part in their neighbours' rules but are not emitted.
    bool IsFaceHole(int face) const { return !_faceHole.empty() && _faceHole[face] != 0; }
    void SetFaceHole(int face, bool hole);
    bool HasHoles() const { return !_faceHole.empty(); }
    /// Twins: vertices and edges that copy another one, (twin, original) pairs with
    /// original < twin, made where non-manifold input is cut open (topology/nonManifold.h).
    /// Refinement passes them on; a refined mesh emits a vertex and its twins once. The
    /// children of a twin edge and of its original are twins too, and corners, unless
    /// `onCrease` (one entry per edge twin; empty: none) says that the edge has three or
    /// more faces: its children are then on an interior non-manifold crease
    /// (docs/kobbelt.md section 7), crease vertices in each fan, and so are theirs.
    void SetTwins(std::vector<std::array<int, 2>> vertexTwins,
                  std::vector<std::array<int, 2>> edgeTwins,
                  std::vector<unsigned char> onCrease = {});
    const std::vector<std::array<int, 2>>& GetVertexTwins() const { return _vertexTwins; }
    const std::vector<std::array<int, 2>>& GetEdgeTwins() const { return _edgeTwins; }
    /// Whether edge twin i (of GetEdgeTwins()) is on an interior non-manifold crease.
    bool IsEdgeTwinOnCrease(std::size_t i) const {
        return i < _edgeTwinOnCrease.size() && _edgeTwinOnCrease[i] != 0;
    }
    bool HasTwins() const { return !_vertexTwins.empty(); }

    /// Four vertices per face that is not a hole, twins replaced by their originals: the
    /// faces a refined mesh emits, over this level's vertices (e.g. a stencil table's rows).
    std::vector<int> GetEmittedFaceVertices() const;

    /// The mesh a level emits: its vertices but the twins, and the faces that are not holes
    /// over them.
    struct EmittedMesh {
        std::vector<int> vertices; ///< emitted vertex i is vertex vertices[i]; empty: all
        std::vector<int> faceVertices;

        /// The emitted vertices' data from data of every vertex of the level (moved through
        /// when every vertex is emitted).
        template <class T>
        std::vector<T> Select(std::vector<T> all) const {
            if (vertices.empty()) {
                return all;
            }
            std::vector<T> out;
            out.reserve(vertices.size());
            for (int v : vertices) {
                out.push_back(all[v]);
            }
            return out;
        }
    };
    EmittedMesh GetEmittedMesh() const;
    /// The same, moved out (no copy without holes and twins); the topology is released.
    EmittedMesh TakeEmittedMesh();

    /// Direction class of an edge (0 or 1).
    int GetEdgeDirection(int edge) const { return _edgeDirections[edge]; }
    const std::vector<unsigned char>& GetEdgeDirections() const { return _edgeDirections; }

    /// Labels the edges with direction classes: edge 0 of face 0 gets 0, and labels spread
    /// across faces. Returns false, with the first face where the labels clash, when no
    /// consistent labelling exists (the directions are then left as far as they got).
    bool AssignDirections(int* clashFace = nullptr);

private:
    // Edge-faces, adjacency and one-rings from faces and edges, one phase each.
    void BuildDerived();
    void BuildEdgeFaces();
    void BuildFaceAdjacency();
    void BuildVertexFans();
    // Orders vertex v's fan counter-clockwise (its corners, 4 face + corner, are
    // incident[offsets[v] .. offsets[v + 1])) and appends its ring's edges; throws unless
    // they form one fan.
    void OrderFan(int v, const std::vector<int>& incident);

    int _numVertices = 0;
    bool _complete = false;
    std::vector<int> _faceVerts;
    std::vector<int> _faceEdges;
    std::vector<int> _edgeVerts;
    std::vector<int> _edgeFaces;
    std::vector<int> _faceAdjacency; // 4 * neighbour + local edge, or -1
    std::vector<int> _vertFaceOffsets, _vertFaces;
    std::vector<unsigned char> _vertFaceCorners; // 0..3
    std::vector<int> _vertEdgeOffsets, _vertEdges;
    std::vector<unsigned char> _vertBoundary;
    std::vector<unsigned char> _edgeDirections;
    std::vector<float> _edgeSharpness, _vertexSharpness; // empty: none
    int _numFractional = 0;                              // elements with 0 < s < 1
    int _numIrregular = 0;                               // see GetNumIrregularVertices()
    bool _chaikin = false;
    std::vector<unsigned char> _faceHole; // empty: none
    std::vector<std::array<int, 2>> _vertexTwins, _edgeTwins;
    std::vector<unsigned char> _edgeTwinOnCrease; // per edge twin; empty: none
};

} // namespace topology
} // namespace isubd

#endif // ISUBD_TOPOLOGY_QUAD_TOPOLOGY_H
