#ifndef ISUBD_IO_OBJ_READER_H
#define ISUBD_IO_OBJ_READER_H

#include "isubd/io/polygonMesh.h"
#include "isubd/stencils/point.h"

#include <array>
#include <istream>
#include <string>
#include <vector>

namespace isubd {
namespace io {

/// What isubd reads of an OBJ file: positions, faces, polylines and OpenSubdiv's `t` tag
/// lines (which OpenMesh ignores). Indices are 0-based; each element keeps its line number
/// for error messages.
struct ObjData {
    std::vector<stencils::Point3d> vertices;
    std::vector<int> faceSizes;
    std::vector<int> faceVertices;
    std::vector<int> faceLines;
    /// `vt` values (u, v; a third coordinate is read and dropped) and, if any face has
    /// them, one texture coordinate index per face corner (faceVertices' layout).
    std::vector<std::array<double, 2>> texcoords;
    std::vector<int> faceTexcoords;
    std::vector<std::vector<int>> polylines;
    std::vector<int> polylineLines;
    std::vector<std::string> tags; ///< the text after "t ", one per tag line
    std::vector<int> tagLines;
};

/// Reads `v`, `vt`, `f`, `l` and `t` lines (`v/vt/vn` index forms and negative, relative
/// indices accepted); other statements are ignored. Throws std::runtime_error with
/// "file:line: reason" for a missing file, a malformed line, a non-finite coordinate, an
/// index out of range, a face with fewer than three vertices, or faces that give texture
/// coordinates next to faces that do not.
ObjData ReadObj(const std::string& path);

/// The same from a stream; `name` stands for the file in messages.
ObjData ReadObj(std::istream& in, const std::string& name);

/// ReadMesh() of an OBJ stream: ReadObj()'s vertices, faces and texture coordinates (as
/// face-varying channel 0) in a PolygonMesh, and its `t` lines parsed by ParseTags()
/// (meshIO.h) into the topology's tags and holes, warnings appended to `warnings` if given.
PolygonMesh ReadObjMesh(std::istream& in, const std::string& name,
                        std::vector<std::string>* warnings);

} // namespace io
} // namespace isubd

#endif // ISUBD_IO_OBJ_READER_H
