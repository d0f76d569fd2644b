#include "scanMesh.h"

#include "isubd/io/shapes.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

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

namespace {

// Builds CarSizedMesh's faces: each edge of the torus gets one midpoint, shared by the two
// squares beside it, so that split and cut squares meet without T-junctions.
class CarBuilder {
public:
    explicit CarBuilder(isubd::io::PolygonMesh torus)
        : mesh_(std::move(torus)) {}

    int Point(const std::vector<int>& from) {
        std::array<double, 3> p{};
        for (int v : from) {
            for (int i = 0; i < 3; ++i) {
                p[i] += mesh_.points[v][i] / double(from.size());
            }
        }
        mesh_.points.push_back({{p[0], p[1], p[2]}});
        return static_cast<int>(mesh_.points.size()) - 1;
    }
    int Midpoint(int a, int b) {
        const auto key = std::minmax(a, b);
        const auto found = midpoints_.find(key);
        if (found != midpoints_.end()) {
            return found->second;
        }
        return midpoints_[key] = Point({a, b});
    }
    void Quad(int a, int b, int c, int d) { faces_.insert(faces_.end(), {a, b, c, d}); }
    // Triangle abc as 3 quads around its centre; mab, mbc, mca are its edges' midpoints.
    void Triangle(int a, int b, int c, int mab, int mbc, int mca) {
        const int t = Point({a, b, c});
        Quad(a, mab, t, mca);
        Quad(b, mbc, t, mab);
        Quad(c, mca, t, mbc);
    }
    isubd::io::PolygonMesh Finish() {
        mesh_.topology.faceVertices = std::move(faces_);
        mesh_.topology.faceSizes.assign(mesh_.topology.faceVertices.size() / 4, 4);
        mesh_.topology.numVertices = static_cast<int>(mesh_.points.size());
        return std::move(mesh_);
    }

private:
    isubd::io::PolygonMesh mesh_;
    std::map<std::pair<int, int>, int> midpoints_;
    std::vector<int> faces_;
};

} // namespace

isubd::io::PolygonMesh CarSizedMesh() {
    const isubd::io::PolygonMesh torus = isubd::io::CreateTorus(22, 16);
    const std::vector<int> squares = torus.topology.faceVertices;
    CarBuilder b(torus);
    for (std::size_t f = 0; f < squares.size() / 4; ++f) {
        const int* q = &squares[4 * f];
        const int m01 = b.Midpoint(q[0], q[1]), m12 = b.Midpoint(q[1], q[2]);
        const int m23 = b.Midpoint(q[2], q[3]), m30 = b.Midpoint(q[3], q[0]);
        const std::uint64_t h = Hash(f + (std::uint64_t(2) << 40));
        if (h % 4 != 0) {
            const int c = b.Point({q[0], q[1], q[2], q[3]});
            b.Quad(q[0], m01, c, m30);
            b.Quad(q[1], m12, c, m01);
            b.Quad(q[2], m23, c, m12);
            b.Quad(q[3], m30, c, m23);
        } else if (h & 4) {
            const int d = b.Point({q[0], q[2]});
            b.Triangle(q[0], q[1], q[2], m01, m12, d);
            b.Triangle(q[0], q[2], q[3], d, m23, m30);
        } else {
            const int d = b.Point({q[1], q[3]});
            b.Triangle(q[0], q[1], q[3], m01, d, m30);
            b.Triangle(q[1], q[2], q[3], m12, m23, d);
        }
    }
    return b.Finish();
}

} // namespace isubd_bench
