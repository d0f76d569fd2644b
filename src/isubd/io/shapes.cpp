#include "isubd/io/shapes.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace isubd {
namespace io {

PolygonMesh CreateGrid(int nu, int nv) {
    PolygonMesh mesh;
    for (int j = 0; j <= nv; ++j) {
        for (int i = 0; i <= nu; ++i) {
            mesh.points.push_back({{double(i), double(j), 0.1 * std::sin(i) * std::cos(j)}});
        }
    }
    topology::MeshTopology& t = mesh.topology;
    t.numVertices = static_cast<int>(mesh.points.size());
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const int v = j * (nu + 1) + i;
            t.faceSizes.push_back(4);
            t.faceVertices.insert(t.faceVertices.end(), {v, v + 1, v + nu + 2, v + nu + 1});
        }
    }
    return mesh;
}

PolygonMesh CreateTorus(int nu, int nv) {
    PolygonMesh mesh;
    const double pi = std::acos(-1.0);
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
            const double r = 1.0 + 0.4 * std::cos(v);
            mesh.points.push_back({{r * std::cos(u), r * std::sin(u), 0.4 * std::sin(v)}});
        }
    }
    topology::MeshTopology& t = mesh.topology;
    t.numVertices = static_cast<int>(mesh.points.size());
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const int i1 = (i + 1) % nu, j1 = (j + 1) % nv;
            t.faceSizes.push_back(4);
            t.faceVertices.insert(t.faceVertices.end(),
                                  {j * nu + i, j * nu + i1, j1 * nu + i1, j1 * nu + i});
        }
    }
    return mesh;
}

bool CreateFromSpec(const std::string& spec, PolygonMesh& mesh) {
    const std::size_t colon = spec.find(':');
    if (colon == std::string::npos) {
        return false;
    }
    const std::string kind = spec.substr(0, colon);
    if (kind != "grid" && kind != "torus") {
        return false;
    }
    int nu = 0, nv = 0;
    char tail = 0;
    if (std::sscanf(spec.c_str() + colon + 1, "%dx%d%c", &nu, &nv, &tail) != 2) {
        throw std::invalid_argument("'" + spec + "': expected " + kind + ":NUxNV, e.g. " + kind +
                                    ":8x8");
    }
    const int minimum = kind == "grid" ? 1 : 3;
    if (nu < minimum || nv < minimum || static_cast<long long>(nu) * nv > 50000000LL) {
        throw std::invalid_argument("'" + spec + "': sizes must be at least " +
                                    std::to_string(minimum) + " and at most 5e7 faces in all");
    }
    mesh = kind == "grid" ? CreateGrid(nu, nv) : CreateTorus(nu, nv);
    return true;
}

void CheckPositions(const PolygonMesh& mesh, const std::string& what) {
    if (static_cast<int>(mesh.points.size()) != mesh.topology.numVertices) {
        throw std::invalid_argument(what + " has " + std::to_string(mesh.points.size()) +
                                    " positions for " + std::to_string(mesh.topology.numVertices) +
                                    " vertices");
    }
    for (std::size_t v = 0; v < mesh.points.size(); ++v) {
        for (int i = 0; i < 3; ++i) {
            if (!std::isfinite(mesh.points[v][i])) {
                throw std::invalid_argument("vertex " + std::to_string(v) + " of " + what +
                                            " has a coordinate that is not finite");
            }
        }
    }
    if (mesh.uvs.empty()) {
        return;
    }
    const std::vector<topology::FVarChannel>& channels = mesh.topology.fvarChannels;
    if (channels.empty() || channels[0].valueIndices.size() != mesh.topology.faceVertices.size() ||
        channels[0].numValues != static_cast<int>(mesh.uvs.size())) {
        throw std::invalid_argument(what + " has texture coordinates without an index per face "
                                           "corner");
    }
    for (int i : channels[0].valueIndices) {
        if (i < 0 || i >= channels[0].numValues) {
            throw std::invalid_argument(what + " indexes texture coordinate " + std::to_string(i) +
                                        " of " + std::to_string(channels[0].numValues));
        }
    }
    for (std::size_t v = 0; v < mesh.uvs.size(); ++v) {
        if (!std::isfinite(mesh.uvs[v][0]) || !std::isfinite(mesh.uvs[v][1])) {
            throw std::invalid_argument("texture coordinate " + std::to_string(v) + " of " + what +
                                        " is not finite");
        }
    }
}

} // namespace io
} // namespace isubd
