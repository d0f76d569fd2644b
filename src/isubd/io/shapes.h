#ifndef ISUBD_IO_SHAPES_H
#define ISUBD_IO_SHAPES_H

#include "isubd/io/polygonMesh.h"

#include <string>

namespace isubd {
namespace io {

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

} // namespace io
} // namespace isubd

#endif // ISUBD_IO_SHAPES_H
