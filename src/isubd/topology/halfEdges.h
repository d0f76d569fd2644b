#ifndef ISUBD_TOPOLOGY_HALF_EDGES_H
#define ISUBD_TOPOLOGY_HALF_EDGES_H

// Grouping a mesh's half-edges by edge without hashing, shared by ValidateTopology and
// QuadTopology::Create (both run on every mesh a scheme refines). Internal: not installed.

#include <algorithm>
#include <cstdint>
#include <vector>

namespace isubd {
namespace topology {
namespace internal {

/// The corner after each corner in its face: corner i starts the half-edge from
/// faceVertices[i] to faceVertices[next[i]]. faceOffsets[f] .. faceOffsets[f + 1] are face
/// f's corners.
inline std::vector<int> NextCorners(const std::vector<int>& faceOffsets) {
    std::vector<int> next(faceOffsets.empty() ? 0 : faceOffsets.back());
    for (std::size_t f = 0; f + 1 < faceOffsets.size(); ++f) {
        for (int i = faceOffsets[f]; i < faceOffsets[f + 1]; ++i) {
            next[i] = i + 1 < faceOffsets[f + 1] ? i + 1 : faceOffsets[f];
        }
    }
    return next;
}

/// Calls visit(uses, count) once per edge with the corners [0, numCorners) that start it,
/// in corner order: half-edges bucketed by their lower vertex, matched within the bucket
/// (linear in the mesh, cache-friendly). \pre those corners' vertices are in range.
template <class VISIT>
void ForEachEdge(const std::vector<int>& faceVertices, const std::vector<int>& next, int numCorners,
                 int numVertices, VISIT visit) {
    auto lo = [&](int i) { return std::min(faceVertices[i], faceVertices[next[i]]); };
    auto hi = [&](int i) { return std::max(faceVertices[i], faceVertices[next[i]]); };
    std::vector<int> offsets(numVertices + 1, 0);
    for (int i = 0; i < numCorners; ++i) {
        ++offsets[lo(i) + 1];
    }
    for (int v = 0; v < numVertices; ++v) {
        offsets[v + 1] += offsets[v];
    }
    std::vector<int> bucket(numCorners), fill(offsets.begin(), offsets.end() - 1);
    for (int i = 0; i < numCorners; ++i) {
        bucket[fill[lo(i)]++] = i; // corner order within a bucket
    }
    std::vector<int> uses;
    std::vector<char> done;
    for (int v = 0; v < numVertices; ++v) {
        const int begin = offsets[v], end = offsets[v + 1];
        done.assign(end - begin, 0);
        for (int j = begin; j < end; ++j) {
            if (done[j - begin]) {
                continue;
            }
            const int other = hi(bucket[j]);
            uses.clear();
            for (int k = j; k < end; ++k) {
                if (!done[k - begin] && hi(bucket[k]) == other) {
                    done[k - begin] = 1;
                    uses.push_back(bucket[k]);
                }
            }
            visit(uses.data(), static_cast<int>(uses.size()));
        }
    }
}

/// A key for the edge joining two vertices, whichever way round.
inline std::uint64_t EdgeKey(int a, int b) {
    const std::uint32_t lo = static_cast<std::uint32_t>(std::min(a, b));
    const std::uint32_t hi = static_cast<std::uint32_t>(std::max(a, b));
    return (std::uint64_t(hi) << 32) | lo;
}

/// Union-find over face corners, so that the corners of one fan at a vertex end in one
/// group: FindFan gives a corner's group.
inline int FindFan(std::vector<int>& parent, int x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

/// Joins the fans across a manifold edge: uses[0] and uses[1] start it and traverse it
/// oppositely, so the second face's corner at a is the one after its corner at b.
inline void JoinAcross(const std::vector<int>& next, const int* uses, std::vector<int>& parent) {
    parent[FindFan(parent, uses[0])] = FindFan(parent, next[uses[1]]);
    parent[FindFan(parent, next[uses[0]])] = FindFan(parent, uses[1]);
}

} // namespace internal
} // namespace topology
} // namespace isubd

#endif // ISUBD_TOPOLOGY_HALF_EDGES_H
