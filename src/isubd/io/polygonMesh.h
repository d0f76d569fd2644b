#ifndef ISUBD_IO_POLYGON_MESH_H
#define ISUBD_IO_POLYGON_MESH_H

#include "isubd/stencils/point.h"
#include "isubd/topology/meshTopology.h"

#include <array>
#include <string>
#include <vector>

namespace isubd {
namespace io {

/// \brief A polygon mesh as files carry it: positions beside a positions-free topology
/// (what far::Refiner::Create takes). Keep topology.numVertices equal to points.size().
struct PolygonMesh {
    std::vector<stencils::Point3d> points;
    topology::MeshTopology topology;
    /// Texture coordinates (OBJ `vt`), the values of face-varying channel 0 when there is one
    /// (topology.fvarChannels[0]).
    std::vector<std::array<double, 2>> uvs;
    /// Vertex normals (OBJ `vn`, PLY `nx ny nz`, OFF `NOFF`), one per point when present;
    /// written, not read.
    std::vector<stencils::Point3d> normals;

    int GetNumFaces() const { return topology.GetNumFaces(); }
};

/// Throws std::invalid_argument naming the first vertex with a coordinate that is not
/// finite, or a vertex count that differs from the topology's; `what` names the data in the
/// message (e.g. "the refined mesh").
void CheckPositions(const PolygonMesh& mesh, const std::string& what);

} // namespace io
} // namespace isubd

#endif // ISUBD_IO_POLYGON_MESH_H
