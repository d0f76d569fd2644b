#ifndef ISUBD_BENCH_SCAN_MESH_H
#define ISUBD_BENCH_SCAN_MESH_H

#include "isubd/io/meshIO.h"

namespace isubd_bench {

/// A scan-like triangle mesh: a closed 190 x 190 torus grid (36,100 vertices), each square cut
/// along a diagonal picked by a fixed hash, so that valences run from 4 to 8 as in a
/// remeshed scan rather than the all-6 of a regular cut, and every point moved off the torus
/// by a deterministic 0.2 % "scanner noise". 72,200 triangles.
isubd::io::PolygonMesh ScanMesh();

/// A quad mesh of the size of OpenSubdiv's catmark_car shape (about 1.6 k faces, 101 k
/// vertices at level 3), generated so that nothing is downloaded: a closed 22 x 16 torus
/// grid whose squares are split into 4 quads, or, for a hashed quarter of them, cut along a
/// diagonal into two triangles of 3 quads each. Valences 3 to 6, the irregular vertices
/// scattered as on a modelled car body. 1,562 quads.
isubd::io::PolygonMesh CarSizedMesh();

} // namespace isubd_bench

#endif // ISUBD_BENCH_SCAN_MESH_H
