#ifndef ISUBD_IO_MESH_IO_H
#define ISUBD_IO_MESH_IO_H

#include "isubd/topology/polygonMesh.h"

#include <string>

namespace isubd {
namespace io {

/// Reads a polygon mesh: OBJ with isubd's own reader (which names the line of any error),
/// PLY, OFF, STL and OM through OpenMesh, or a generator spec ("grid:8x8", "torus:16x8").
/// Throws std::runtime_error naming the file and, where known, the line.
topology::PolygonMesh ReadMesh(const std::string& path);

/// Writes positions and faces; the format follows the extension (OBJ written by isubd,
/// others through OpenMesh). Written to a temporary file and renamed, so that a failure
/// leaves no partial file. Throws std::runtime_error naming the path.
void WriteMesh(const std::string& path, const topology::PolygonMesh& mesh);

} // namespace io
} // namespace isubd

#endif // ISUBD_IO_MESH_IO_H
