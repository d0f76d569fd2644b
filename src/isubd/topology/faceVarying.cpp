#include "isubd/topology/faceVarying.h"

#include "isubd/topology/halfEdges.h"

#include <unordered_map>
#include <unordered_set>

namespace isubd {
namespace topology {

using internal::EdgeKey;

namespace {

// The channel's value per face corner, a repeat within a face replaced by a new copy.
std::vector<int> CornerValues(const MeshTopology& mesh, const FVarChannel& c,
                              std::vector<int>& copyOf) {
    std::vector<int> values = c.valueIndices;
    std::size_t offset = 0;
    for (int size : mesh.faceSizes) {
        for (int k = 1; k < size; ++k) {
            for (int j = 0; j < k; ++j) {
                if (values[offset + j] == values[offset + k]) {
                    copyOf.push_back(values[offset + k]);
                    values[offset + k] = c.numValues + static_cast<int>(copyOf.size()) - 1;
                    break;
                }
            }
        }
        offset += size;
    }
    return values;
}

} // namespace

MeshTopology GetChannelTopology(const MeshTopology& mesh, int channel, FVarLinear mode,
                                std::vector<int>* copyOf) {
    const FVarChannel& input = mesh.fvarChannels.at(static_cast<std::size_t>(channel));
    std::vector<int> copies;
    FVarChannel c;
    c.valueIndices = CornerValues(mesh, input, copies);
    c.numValues = input.numValues + static_cast<int>(copies.size());
    if (copyOf) {
        *copyOf = std::move(copies);
    }
    MeshTopology out;
    out.numVertices = c.numValues;
    out.faceSizes = mesh.faceSizes;
    out.faceVertices = c.valueIndices;
    out.holes = mesh.holes;
    // Each face edge's value pair, by the vertex pair it stands on; and how often each
    // value edge is used (once: a boundary of the channel).
    std::unordered_map<std::uint64_t, std::vector<std::uint64_t>> valueEdges;
    std::unordered_set<std::uint64_t> tagged;
    for (const CreaseTag& t : mesh.tags.creases) {
        tagged.insert(EdgeKey(t.a, t.b));
    }
    std::unordered_map<std::uint64_t, int> uses;
    std::size_t offset = 0;
    for (int size : mesh.faceSizes) {
        for (int k = 0; k < size; ++k) {
            const std::size_t i = offset + k, j = offset + (k + 1) % size;
            const std::uint64_t vertexEdge = EdgeKey(mesh.faceVertices[i], mesh.faceVertices[j]);
            const std::uint64_t valueEdge = EdgeKey(c.valueIndices[i], c.valueIndices[j]);
            if (tagged.count(vertexEdge)) {
                valueEdges[vertexEdge].push_back(valueEdge);
            }
            if (mode == FVarLinear::Boundaries) {
                ++uses[valueEdge];
            }
        }
        offset += size;
    }
    auto ends = [](std::uint64_t key) {
        return std::array<int, 2>{static_cast<int>(key & 0xffffffffu), static_cast<int>(key >> 32)};
    };
    for (const CreaseTag& t : mesh.tags.creases) {
        auto it = valueEdges.find(EdgeKey(t.a, t.b));
        if (it == valueEdges.end()) {
            continue; // not an edge: the vertex refiner names it
        }
        for (std::uint64_t key : it->second) {
            out.tags.creases.push_back(CreaseTag{ends(key)[0], ends(key)[1], t.sharpness, t.line});
        }
    }
    // Corner tags: every value at the tagged vertex.
    std::unordered_map<int, double> cornerSharpness;
    for (const CornerTag& t : mesh.tags.corners) {
        cornerSharpness[t.vertex] = t.sharpness;
    }
    std::vector<char> cornered(c.numValues, 0);
    for (std::size_t i = 0; i < mesh.faceVertices.size(); ++i) {
        auto it = cornerSharpness.find(mesh.faceVertices[i]);
        const int value = c.valueIndices[i];
        if (it != cornerSharpness.end() && !cornered[value]) {
            cornered[value] = 1;
            out.tags.corners.push_back(CornerTag{value, it->second, 0});
        }
    }
    for (const auto& u : uses) {
        if (u.second == 1) {
            for (int value : ends(u.first)) {
                if (cornered[value] != 2) {
                    cornered[value] = 2;
                    out.tags.corners.push_back(CornerTag{value, 10.0, 0});
                }
            }
        }
    }
    out.tags.chaikin = mesh.tags.chaikin;
    return out;
}

} // namespace topology
} // namespace isubd
