#ifndef ISUBD_BENCH_SCAN_MESH_H
#define ISUBD_BENCH_SCAN_MESH_H

#include "isubd/io/meshIO.h"

namespace isubd_bench {

/// A scan-like triangle mesh: a closed 190 x 190 torus grid (36,100 vertices), each square cut
/// along a diagonal picked by a fixed hash, so that valences run from 4 to 8 as in a
/// remeshed scan rather than the all-6 of a regular cut, and every point moved off the torus
/// by a deterministic 0.2 % "scanner noise". 72,200 triangles.
isubd::io::PolygonMesh ScanMesh();

} // namespace isubd_bench

#endif // ISUBD_BENCH_SCAN_MESH_H
