#ifndef ISUBD_TOPOLOGY_POLYGON_MESH_H
#define ISUBD_TOPOLOGY_POLYGON_MESH_H

#include "isubd/far/point.h"
#include "isubd/topology/quadTopology.h"

#include <string>
#include <vector>

namespace isubd {
namespace topology {

/// A polygon mesh as files carry it: positions and faces of any size.
struct PolygonMesh {
    std::vector<far::Point3d> points;
    std::vector<int> faceSizes;
    std::vector<int> faceVertices;

    int GetNumFaces() const { return static_cast<int>(faceSizes.size()); }
};

/// The quad topology of an all-quad mesh. Throws std::invalid_argument naming the first
/// face that is not a quad (`why` says who needs quads), or what QuadTopology::Create
/// refuses.
QuadTopology ToQuadTopology(const PolygonMesh& mesh, const std::string& why);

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
