#ifndef ISUBD_TOPOLOGY_POLYGON_MESH_H
#define ISUBD_TOPOLOGY_POLYGON_MESH_H

#include "isubd/far/point.h"
#include "isubd/topology/quadTopology.h"

#include <string>
#include <vector>

namespace isubd {
namespace topology {

/// OpenSubdiv's OBJ tags that isubd models: `t crease` (sharp edges) and `t corner`.
/// Indices are 0-based vertices; `line` is the tag's line in its file (0 if none).
struct CreaseTag {
    int a, b;
    double sharpness;
    int line;
};
struct CornerTag {
    int vertex;
    double sharpness;
    int line;
};
struct MeshTags {
    std::vector<CreaseTag> creases;
    std::vector<CornerTag> corners;
    bool IsEmpty() const { return creases.empty() && corners.empty(); }
};

/// A polygon mesh as files carry it: positions, faces of any size, and tags.
struct PolygonMesh {
    std::vector<far::Point3d> points;
    std::vector<int> faceSizes;
    std::vector<int> faceVertices;
    MeshTags tags;

    int GetNumFaces() const { return static_cast<int>(faceSizes.size()); }
    bool IsAllQuads() const;
};

/// Refuses, with a message naming the element: a face index out of range, a face that
/// repeats a vertex, an edge with more than two faces or traversed the same way by two
/// faces, a vertex whose faces form more than one fan, and a non-finite coordinate.
/// Returns one warning per isolated vertex (they are kept and copied).
std::vector<std::string> ValidatePolygonMesh(const PolygonMesh& mesh);

/// Linear split of every face (quads included, so that no edge is left with a hanging
/// midpoint): a k-gon becomes k quads through its centroid and its edge midpoints, in Far's
/// order (original vertices, then one centroid per face, then one midpoint per edge in the
/// order edges first appear). The result's `controlWeights` express each of its vertices
/// over the original ones; sharp tags carry over to both halves of an edge.
struct SplitMesh {
    PolygonMesh mesh;
    std::vector<int> offsets{0}; ///< row v: controlIndices/Weights[offsets[v] .. offsets[v+1])
    std::vector<int> controlIndices;
    std::vector<double> controlWeights;
};
SplitMesh SplitLinear(const PolygonMesh& mesh);

/// The quad topology of an all-quad mesh. Throws std::invalid_argument naming the first
/// face that is not a quad (`why` says who needs quads), or what QuadTopology::Create
/// refuses.
QuadTopology ToQuadTopology(const PolygonMesh& mesh, const std::string& why);

/// Marks the tagged edges sharp (sharpness > 0) and the tagged vertices corners on the quad
/// topology of the same vertices. Repeated tags: the last wins. Throws
/// std::invalid_argument, naming the tag's line, for a crease on two vertices that share no
/// edge (even at sharpness 0). Returns warnings: a corner on a vertex with no sharp or
/// boundary edge has no effect.
std::vector<std::string> ApplyTags(const MeshTags& tags, QuadTopology& topology);

/// An open grid of nu x nv quads over [0, nu] x [0, nv] in the xy plane, with a gentle
/// height z = 0.1 sin(x) cos(y) so that renderings and tests see curvature. Vertices row by
/// row, faces counter-clockwise seen from +z; edge 0 of face 0 runs along +x.
PolygonMesh CreateGrid(int nu, int nv);

/// A closed torus of nu x nv quads (every vertex of valence 4), major radius 1, minor 0.4.
PolygonMesh CreateTorus(int nu, int nv);

/// Creates a mesh from a generator spec "grid:NUxNV" or "torus:NUxNV". Returns false when
/// `spec` is not of that form (so that it may be a file name); throws std::invalid_argument
/// for a generator spec with bad sizes.
bool CreateFromSpec(const std::string& spec, PolygonMesh& mesh);

} // namespace topology
} // namespace isubd

#endif // ISUBD_TOPOLOGY_POLYGON_MESH_H
