#ifndef ISUBD_IO_MESH_IO_H
#define ISUBD_IO_MESH_IO_H

#include "isubd/io/polygonMesh.h"

#include <istream>
#include <string>
#include <vector>

namespace isubd {
namespace io {

/// Reads a polygon mesh: OBJ with isubd's own reader (which names the line of any error,
/// and reads OpenSubdiv's `t crease`, `t corner`, `t hole` and `t creasemethod` tags that
/// OpenMesh ignores), PLY, OFF, STL and OM through OpenMesh, or a generator spec
/// ("grid:8x8", "torus:16x8"). Texture coordinates (OBJ `vt` with `f v/vt`; PLY vertex
/// `u v` or `s t`, OFF `ST` per vertex, in float) become mesh.uvs and face-varying channel 0
/// (per-vertex ones with the vertices' topology).
/// Throws std::runtime_error naming the file and, where known, the line. Warnings (tags
/// that are ignored, negative sharpness) are appended to `warnings` if given.
PolygonMesh ReadMesh(const std::string& path, std::vector<std::string>* warnings = nullptr);

/// The same from a stream holding a file's bytes (e.g. in memory): `format` is the
/// extension that picks the reader ("obj", "off", "ply", ...), `name` stands for the file
/// in messages. ReadMesh() of a file comes here too, so both share one code path.
PolygonMesh ReadMesh(std::istream& in, const std::string& format, const std::string& name,
                     std::vector<std::string>* warnings = nullptr);

/// Parses the text of OBJ `t` lines (after the "t ") into mesh.tags and mesh.holes, for
/// the mesh's vertices and faces (read first): `crease 2k/1/0 a1 b1 .. ak bk s` or `2k/k/0`
/// with one sharpness per edge, `corner k/1/0 v1 .. vk s` (0-based vertices), `hole k/0/0
/// f1 .. fk` (0-based faces, as OpenSubdiv's shapes) and `creasemethod 0/0/1 chaikin` (or
/// `normal`, uniform). Other tags are ignored with a warning each; negative sharpness
/// counts as 0 with a warning; NaN sharpness, malformed tags, indices out of range and
/// other crease methods throw std::runtime_error with "file:line: reason".
void ParseTags(const std::vector<std::string>& tags, const std::vector<int>& lines,
               const std::string& path, topology::MeshTopology& mesh,
               std::vector<std::string>* warnings);

/// The precision the positions were computed in: OBJ output writes the shortest text that
/// reads back as the same value of that type.
enum class Precision { Double, Float };

/// Writes positions, faces and texture coordinates; the format follows the extension (OBJ
/// written by isubd, in `precision`, texture coordinates as `vt` and `f v/vt`; others through
/// OpenMesh, in float, texture coordinates per vertex, which they can be only without seams:
/// with seams they are left out, with a warning appended to `warnings`). Written to a
/// temporary file and renamed, so that a failure leaves no partial file. Throws
/// std::runtime_error naming the path, and the first vertex if a coordinate is not finite
/// (nothing is written then).
void WriteMesh(const std::string& path, const PolygonMesh& mesh,
               Precision precision = Precision::Double,
               std::vector<std::string>* warnings = nullptr);

} // namespace io
} // namespace isubd

#endif // ISUBD_IO_MESH_IO_H
