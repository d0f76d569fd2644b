#include "isubd/topology/meshTopology.h"

#include "isubd/topology/halfEdges.h"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

namespace isubd {
namespace topology {

bool MeshTopology::IsAllQuads() const {
    for (int size : faceSizes) {
        if (size != 4) {
            return false;
        }
    }
    return true;
}

namespace {

using internal::EdgeKey;

// The first bad face (CheckFace) in face order, or the number of faces; its message.
int FindBadFace(const MeshTopology& mesh, const std::vector<int>& faceOffsets, std::string& error) {
    for (int f = 0; f < mesh.GetNumFaces(); ++f) {
        try {
            CheckFace(f, &mesh.faceVertices[faceOffsets[f]], mesh.faceSizes[f], mesh.numVertices);
        } catch (const std::invalid_argument& e) {
            error = e.what();
            return f;
        }
    }
    return mesh.GetNumFaces();
}

// One pass over the edges of the faces before the first bad one. It finds the first edge
// error a face-by-face walk meets (an edge's second use in the direction of its first:
// inconsistent orientation; else its third use: non-manifold) and throws it, else the bad
// face's error; and it joins the corners at either end of each manifold edge, so that a
// manifold vertex's corners end in one group (cornerParent).
void CheckEdges(const MeshTopology& mesh, const std::vector<int>& faceOffsets,
                std::vector<int>& cornerParent, NonManifold policy) {
    std::string faceError;
    const int badFace = FindBadFace(mesh, faceOffsets, faceError);
    const std::vector<int> next = internal::NextCorners(faceOffsets);
    const std::vector<int>& fv = mesh.faceVertices;
    auto face = [&](int corner) {
        return static_cast<int>(std::upper_bound(faceOffsets.begin(), faceOffsets.end(), corner) -
                                faceOffsets.begin() - 1);
    };
    int first = -1; // the corner where the first error shows
    std::string error;
    internal::ForEachEdge(
        fv, next, faceOffsets[badFace], mesh.numVertices, [&](const int* uses, int count) {
            if (count == 2 && fv[uses[0]] != fv[uses[1]]) {
                internal::JoinAcross(next, uses, cornerParent);
            }
            if (count < 2) {
                return;
            }
            const bool sameWay = fv[uses[0]] == fv[uses[1]];
            const int at = sameWay ? uses[1] : count > 2 ? uses[2] : -1;
            if (at < 0 || (first >= 0 && at > first)) {
                return;
            }
            first = at;
            const std::string name =
                "edge (" + std::to_string(fv[at]) + ", " + std::to_string(fv[next[at]]) + ")";
            error = sameWay ? "faces " + std::to_string(face(uses[0])) + " and " +
                                  std::to_string(face(at)) + " traverse " + name +
                                  " in the same direction (inconsistent orientation)"
                            : "non-manifold " + name + ": faces " + std::to_string(face(uses[0])) +
                                  ", " + std::to_string(face(uses[1])) + " and " +
                                  std::to_string(face(at)) + " share it";
        });
    if (first >= 0 && policy == NonManifold::Refuse) {
        throw std::invalid_argument(error);
    }
    if (badFace < mesh.GetNumFaces()) {
        throw std::invalid_argument(faceError);
    }
}

} // namespace

std::vector<std::string> ValidateTopology(const MeshTopology& mesh, NonManifold policy,
                                          bool* manifold) {
    const int numVertices = mesh.numVertices;
    if (numVertices < 0) {
        throw std::invalid_argument("the vertex count " + std::to_string(numVertices) +
                                    " is negative");
    }
    std::vector<int> faceOffsets(mesh.GetNumFaces() + 1, 0);
    for (int f = 0; f < mesh.GetNumFaces(); ++f) {
        if (mesh.faceSizes[f] < 3) {
            throw std::invalid_argument("face " + std::to_string(f) + " has " +
                                        std::to_string(mesh.faceSizes[f]) +
                                        " vertices (a face needs at least 3)");
        }
        if (faceOffsets[f] > INT_MAX - mesh.faceSizes[f]) {
            throw std::invalid_argument("the faces have more than 2^31 vertex indices");
        }
        faceOffsets[f + 1] = faceOffsets[f] + mesh.faceSizes[f];
    }
    if (static_cast<std::size_t>(faceOffsets.back()) != mesh.faceVertices.size()) {
        throw std::invalid_argument("the face sizes add up to " +
                                    std::to_string(faceOffsets.back()) + " vertex indices, but " +
                                    std::to_string(mesh.faceVertices.size()) + " are given");
    }
    for (int h : mesh.holes) {
        if (h < 0 || h >= mesh.GetNumFaces()) {
            throw std::invalid_argument("hole " + std::to_string(h) +
                                        " names no face (the mesh has " +
                                        std::to_string(mesh.GetNumFaces()) + ")");
        }
    }
    for (std::size_t c = 0; c < mesh.fvarChannels.size(); ++c) {
        const FVarChannel& channel = mesh.fvarChannels[c];
        const std::string name = "face-varying channel " + std::to_string(c);
        if (channel.valueIndices.size() != mesh.faceVertices.size()) {
            throw std::invalid_argument(
                name + " has " + std::to_string(channel.valueIndices.size()) +
                " value indices for " + std::to_string(mesh.faceVertices.size()) + " face corners");
        }
        for (std::size_t i = 0; i < channel.valueIndices.size(); ++i) {
            const int value = channel.valueIndices[i];
            if (value < 0 || value >= channel.numValues) {
                const int f = static_cast<int>(
                    std::upper_bound(faceOffsets.begin(), faceOffsets.end(), static_cast<int>(i)) -
                    faceOffsets.begin() - 1);
                throw std::invalid_argument("face " + std::to_string(f) + ": " + name +
                                            " value index " + std::to_string(value) +
                                            " is out of range (" +
                                            std::to_string(channel.numValues) + " values)");
            }
        }
    }
    // Each face corner is a node; corners at one vertex that share an edge are joined.
    const std::size_t numCorners = mesh.faceVertices.size();
    std::vector<int> cornerParent(numCorners);
    for (std::size_t i = 0; i < numCorners; ++i) {
        cornerParent[i] = static_cast<int>(i);
    }
    CheckEdges(mesh, faceOffsets, cornerParent, policy);
    std::vector<char> used(numVertices, 0);
    std::vector<int> group(numVertices, -1);
    bool oneFanEach = true;
    for (std::size_t i = 0; i < numCorners; ++i) {
        const int v = mesh.faceVertices[i];
        used[v] = 1;
        const int root = internal::FindFan(cornerParent, static_cast<int>(i));
        if (group[v] < 0) {
            group[v] = root;
        } else if (group[v] != root) {
            if (policy == NonManifold::Refuse) {
                throw std::invalid_argument("non-manifold vertex " + std::to_string(v) +
                                            ": its faces form more than one fan");
            }
            oneFanEach = false;
        }
    }
    if (manifold) {
        *manifold = oneFanEach;
    }
    std::vector<std::string> warnings;
    const int numIsolated = static_cast<int>(std::count(used.begin(), used.end(), 0));
    const int first = static_cast<int>(std::find(used.begin(), used.end(), 0) - used.begin());
    if (numIsolated == 1) {
        warnings.push_back("vertex " + std::to_string(first) +
                           " belongs to no face; it is kept as it is");
    } else if (numIsolated > 1) {
        warnings.push_back(std::to_string(numIsolated) +
                           " vertices belong to no face (the first: vertex " +
                           std::to_string(first) + "); they are kept as they are");
    }
    return warnings;
}

SplitMesh SplitLinear(const MeshTopology& mesh) {
    SplitMesh split;
    const int numVertices = mesh.numVertices;
    const int numFaces = mesh.GetNumFaces();
    MeshTopology& out = split.mesh;
    // The mean of `count` sources.
    auto addRow = [&](const int* sources, int count) {
        const double w = 1.0 / static_cast<double>(count);
        for (int k = 0; k < count; ++k) {
            split.rows.Add(sources[k], w);
        }
        split.rows.EndRow();
        return out.numVertices++;
    };
    const std::size_t numEdgesEstimate = mesh.faceVertices.size() / 2 + 1;
    split.rows.offsets.reserve(std::size_t(numVertices + numFaces) + numEdgesEstimate + 1);
    split.rows.indices.reserve(std::size_t(numVertices) + 2 * mesh.faceVertices.size() + 2);
    split.rows.weights.reserve(split.rows.indices.capacity());
    for (int v = 0; v < numVertices; ++v) {
        addRow(&v, 1);
    }
    // Centroids, then midpoints in the order edges first appear.
    std::vector<int> faceOffsets(numFaces + 1, 0);
    for (int f = 0; f < numFaces; ++f) {
        faceOffsets[f + 1] = faceOffsets[f] + mesh.faceSizes[f];
        addRow(mesh.faceVertices.data() + faceOffsets[f], mesh.faceSizes[f]);
    }
    std::unordered_map<std::uint64_t, int> midpoints;
    midpoints.reserve(numEdgesEstimate);
    std::vector<int> faceEdgeMid(mesh.faceVertices.size());
    for (int f = 0; f < numFaces; ++f) {
        const int size = mesh.faceSizes[f];
        for (int k = 0; k < size; ++k) {
            const int ab[2] = {mesh.faceVertices[faceOffsets[f] + k],
                               mesh.faceVertices[faceOffsets[f] + (k + 1) % size]};
            auto inserted = midpoints.emplace(EdgeKey(ab[0], ab[1]), out.numVertices);
            if (inserted.second) {
                addRow(ab, 2);
            }
            faceEdgeMid[faceOffsets[f] + k] = inserted.first->second;
        }
    }
    out.faceSizes.reserve(mesh.faceVertices.size());
    out.faceVertices.reserve(4 * mesh.faceVertices.size());
    std::vector<int> firstQuad(numFaces);
    for (int f = 0; f < numFaces; ++f) {
        const int size = mesh.faceSizes[f];
        const int centroid = numVertices + f;
        firstQuad[f] = out.GetNumFaces();
        for (int k = 0; k < size; ++k) {
            out.faceSizes.push_back(4);
            out.faceVertices.insert(out.faceVertices.end(),
                                    {mesh.faceVertices[faceOffsets[f] + k],
                                     faceEdgeMid[faceOffsets[f] + k], centroid,
                                     faceEdgeMid[faceOffsets[f] + (k + size - 1) % size]});
        }
    }
    for (int h : mesh.holes) {
        for (int k = 0; k < mesh.faceSizes[h]; ++k) {
            out.holes.push_back(firstQuad[h] + k);
        }
    }
    // Tags: a sharp edge is sharp in both halves; corners stay.
    for (const CreaseTag& t : mesh.tags.creases) {
        auto it = midpoints.find(EdgeKey(t.a, t.b));
        if (it == midpoints.end()) {
            out.tags.creases.push_back(t); // not an edge: left for validation to report
            continue;
        }
        out.tags.creases.push_back(CreaseTag{t.a, it->second, t.sharpness, t.line});
        out.tags.creases.push_back(CreaseTag{it->second, t.b, t.sharpness, t.line});
    }
    out.tags.corners = mesh.tags.corners;
    out.tags.chaikin = mesh.tags.chaikin;
    return split;
}

namespace {

// Where a tag came from: its line in a file, or nothing (a descriptor's tag).
std::string Where(int line) {
    return line > 0 ? "line " + std::to_string(line) + ": t " : "";
}

// A tag's sharpness as the topology stores it: in float, as Sdc; not above 0 (negative,
// NaN from a descriptor) is smooth.
float Sharpness(double s) {
    return s > 0 ? static_cast<float>(s) : 0.0f;
}

} // namespace

std::vector<std::string> ApplyTags(const MeshTags& tags, QuadTopology& topology) {
    std::vector<std::string> warnings;
    for (const CreaseTag& t : tags.creases) {
        const int e = topology.FindEdge(t.a, t.b);
        if (e < 0) {
            throw std::invalid_argument(Where(t.line) + "crease names " + std::to_string(t.a) +
                                        " and " + std::to_string(t.b) + ", which share no edge");
        }
        topology.SetEdgeSharpness(e, Sharpness(t.sharpness));
    }
    for (const CornerTag& t : tags.corners) {
        topology.SetVertexSharpness(t.vertex, Sharpness(t.sharpness));
    }
    topology.SetChaikin(tags.chaikin);
    for (const CornerTag& t : tags.corners) {
        bool onCurve = false;
        for (int i = 0; i < topology.GetNumVertexEdges(t.vertex); ++i) {
            const int e = topology.GetVertexEdge(t.vertex, i);
            onCurve = onCurve || topology.GetEdgeSharpness(e) > 0 || topology.IsEdgeBoundary(e);
        }
        if (!onCurve && t.sharpness > 0) {
            warnings.push_back(Where(t.line) + "corner on vertex " + std::to_string(t.vertex) +
                               ", which has no sharp or boundary edge, has no effect");
        }
    }
    return warnings;
}

QuadTopology ToQuadTopology(const MeshTopology& mesh, const std::string& why) {
    for (int f = 0; f < mesh.GetNumFaces(); ++f) {
        if (mesh.faceSizes[f] != 4) {
            throw std::invalid_argument("face " + std::to_string(f) + " has " +
                                        std::to_string(mesh.faceSizes[f]) + " vertices: " + why +
                                        " needs quads");
        }
    }
    QuadTopology quads = QuadTopology::Create(mesh.numVertices, mesh.faceVertices);
    for (int h : mesh.holes) {
        quads.SetFaceHole(h, true);
    }
    return quads;
}

} // namespace topology
} // namespace isubd
