#include "isubd/far/topologyLevel.h"

#include "isubd/topology/quadTopology.h"

#include <utility>

namespace isubd {
namespace far {

int TopologyLevel::GetNumVertices() const {
    return _level->GetNumVertices();
}
int TopologyLevel::GetNumFaces() const {
    return _level->GetNumFaces();
}
int TopologyLevel::GetNumEdges() const {
    return _level->GetNumEdges();
}

std::array<int, 4> TopologyLevel::GetFaceVertices(int face) const {
    const int* v = _level->GetFaceVertices(face);
    return {v[0], v[1], v[2], v[3]};
}

const std::vector<int>& TopologyLevel::GetFaceVertexIndices() const {
    return _level->GetFaceVertexIndices();
}

bool TopologyLevel::IsFaceHole(int face) const {
    return _level->IsFaceHole(face);
}
int TopologyLevel::FindEdge(int v0, int v1) const {
    return _level->FindEdge(v0, v1);
}
float TopologyLevel::GetEdgeSharpness(int edge) const {
    return _level->GetEdgeSharpness(edge);
}

float TopologyLevel::GetVertexSharpness(int vertex) const {
    return _level->GetVertexSharpness(vertex);
}

std::vector<int> TopologyLevel::GetEmittedFaceVertices() const {
    return _level->GetEmittedFaceVertices();
}

TopologyLevel::EmittedMesh TopologyLevel::GetEmittedMesh() const {
    topology::QuadTopology::EmittedMesh mesh = _level->GetEmittedMesh();
    return {std::move(mesh.vertices), std::move(mesh.faceVertices)};
}

} // namespace far
} // namespace isubd
