#include "scanMesh.h"

#include "isubd/io/shapes.h"

#include <cstdint>

namespace isubd_bench {

// A fixed integer hash (splitmix64's finaliser): the same mesh on every machine.
static std::uint64_t Hash(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

isubd::io::PolygonMesh ScanMesh() {
    const int n = 190;
    isubd::io::PolygonMesh mesh = isubd::io::CreateTorus(n, n);
    for (std::size_t v = 0; v < mesh.points.size(); ++v) {
        const double noise = 1.0 + 0.002 * (double(Hash(v) % 2001) / 1000.0 - 1.0);
        for (double& c : mesh.points[v].coords) {
            c *= noise;
        }
    }
    std::vector<int> fv;
    fv.reserve(6 * mesh.topology.faceSizes.size());
    for (std::size_t f = 0; f < mesh.topology.faceSizes.size(); ++f) {
        const int* q = &mesh.topology.faceVertices[4 * f];
        if (Hash(f + (std::uint64_t(1) << 40)) & 1) {
            fv.insert(fv.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
        } else {
            fv.insert(fv.end(), {q[0], q[1], q[3], q[1], q[2], q[3]});
        }
    }
    mesh.topology.faceVertices = std::move(fv);
    mesh.topology.faceSizes.assign(2 * mesh.topology.faceSizes.size(), 3);
    return mesh;
}

} // namespace isubd_bench
