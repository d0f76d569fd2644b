#include "isubd/topology/nonManifold.h"

#include "isubd/topology/halfEdges.h"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

namespace isubd {
namespace topology {

using internal::EdgeKey;

namespace {

// The corners (positions 0 .. size-1 in a face) kept without the face's degenerate parts:
// consecutive repeats (a collapsed edge) and spikes a, b, a (an edge walked there and back),
// cyclically, until none is left.
std::vector<int> KeptCorners(const int* vertices, int size) {
    std::vector<int> corners(size);
    for (int k = 0; k < size; ++k) {
        corners[k] = k;
    }
    auto same = [&](std::size_t i, std::size_t j) {
        return vertices[corners[i]] == vertices[corners[j]];
    };
    bool changed = true;
    while (changed && corners.size() >= 2) {
        changed = false;
        const std::size_t n = corners.size();
        for (std::size_t i = 0; i < n && !changed; ++i) {
            if (same(i, (i + 1) % n)) {
                corners.erase(corners.begin() + static_cast<std::ptrdiff_t>((i + 1) % n));
                changed = true;
            } else if (n >= 3 && same(i, (i + 2) % n)) {
                const std::size_t b = (i + 1) % n, c = (i + 2) % n;
                corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(std::max(b, c)));
                corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(std::min(b, c)));
                changed = true;
            }
        }
    }
    return corners;
}

bool RepeatsAVertex(const int* corners, int size) {
    for (int k = 1; k < size; ++k) {
        for (int j = 0; j < k; ++j) {
            if (corners[j] == corners[k]) {
                return true;
            }
        }
    }
    return false;
}

} // namespace

std::vector<std::string> CollapseRepeatedVertices(MeshTopology& mesh) {
    std::vector<int>& fv = mesh.faceVertices;
    std::size_t total = 0;
    for (int size : mesh.faceSizes) {
        if (size < 3 || total + size > fv.size()) {
            return {}; // ValidateTopology names the face
        }
        total += size;
    }
    std::size_t in = 0, out = 0;
    int firstCollapsed = -1, numCollapsed = 0, firstDropped = -1, numDropped = 0;
    std::vector<int> newIndex(mesh.GetNumFaces(), -1), corners;
    int numFaces = 0;
    // Face-varying indices move with their corners (a channel of the wrong size is left
    // for ValidateTopology).
    std::vector<std::vector<int>*> channels;
    for (FVarChannel& c : mesh.fvarChannels) {
        if (c.valueIndices.size() == fv.size()) {
            channels.push_back(&c.valueIndices);
        }
    }
    for (int f = 0; f < mesh.GetNumFaces(); ++f) {
        const int size = mesh.faceSizes[f];
        const bool degenerate = RepeatsAVertex(&fv[in], size);
        if (degenerate) {
            corners = KeptCorners(&fv[in], size);
        }
        const int kept = degenerate ? static_cast<int>(corners.size()) : size;
        auto move = [&](std::vector<int>& data) {
            for (int k = 0; k < kept; ++k) {
                data[out + k] = data[in + (degenerate ? corners[k] : k)];
            }
        };
        if (degenerate || out != in) {
            move(fv);
            for (std::vector<int>* c : channels) {
                move(*c);
            }
        }
        in += size;
        if (kept < 3) {
            firstDropped = firstDropped < 0 ? f : firstDropped;
            ++numDropped;
            continue;
        }
        if (kept != size) {
            firstCollapsed = firstCollapsed < 0 ? f : firstCollapsed;
            ++numCollapsed;
        }
        newIndex[f] = numFaces;
        mesh.faceSizes[numFaces++] = kept;
        out += kept;
    }
    if (numCollapsed == 0 && numDropped == 0) {
        return {};
    }
    fv.resize(out);
    for (std::vector<int>* c : channels) {
        c->resize(out);
    }
    mesh.faceSizes.resize(numFaces);
    std::vector<int> holes;
    for (int h : mesh.holes) {
        if (h < 0 || h >= static_cast<int>(newIndex.size())) {
            holes.push_back(h); // ValidateTopology names it
        } else if (newIndex[h] >= 0) {
            holes.push_back(newIndex[h]);
        }
    }
    mesh.holes = std::move(holes);
    std::vector<std::string> warnings;
    if (numCollapsed > 0) {
        warnings.push_back(
            std::to_string(numCollapsed) +
            " face(s) with a collapsed edge or an edge walked there and back (the first: face " +
            std::to_string(firstCollapsed) + ") are taken without the repeats");
    }
    if (numDropped > 0) {
        warnings.push_back(std::to_string(numDropped) +
                           " face(s) with fewer than 3 distinct vertices (the first: face " +
                           std::to_string(firstDropped) +
                           ") are left out; faces after it are numbered without them");
    }
    return warnings;
}

namespace {

// The edges that are cut, as runs of the corners that start them, and the corners' fans.
struct Fans {
    std::vector<int> faceOffsets, next, parent;
    std::vector<int> cutUses, cutOffsets{0};
    std::vector<int> boundaryUses; // the corner that starts each boundary edge
    int firstCut = -1;             // the first edge reported: the cut edge of the lowest corner
    std::string firstCutText;
};

int FaceOfCorner(const std::vector<int>& faceOffsets, int corner) {
    return static_cast<int>(std::upper_bound(faceOffsets.begin(), faceOffsets.end(), corner) -
                            faceOffsets.begin() - 1);
}

Fans FindFans(const MeshTopology& mesh) {
    Fans fans;
    fans.faceOffsets.assign(mesh.GetNumFaces() + 1, 0);
    for (int f = 0; f < mesh.GetNumFaces(); ++f) {
        fans.faceOffsets[f + 1] = fans.faceOffsets[f] + mesh.faceSizes[f];
    }
    fans.next = internal::NextCorners(fans.faceOffsets);
    const std::vector<int>& fv = mesh.faceVertices;
    const int numCorners = static_cast<int>(fv.size());
    fans.parent.resize(numCorners);
    for (int i = 0; i < numCorners; ++i) {
        fans.parent[i] = i;
    }
    internal::ForEachEdge(
        fv, fans.next, numCorners, mesh.numVertices, [&](const int* uses, int count) {
            const bool sameWay = count == 2 && fv[uses[0]] == fv[uses[1]];
            if (count == 1) {
                fans.boundaryUses.push_back(uses[0]);
                return;
            }
            if (count == 2 && !sameWay) {
                internal::JoinAcross(fans.next, uses, fans.parent);
                return;
            }
            fans.cutUses.insert(fans.cutUses.end(), uses, uses + count);
            fans.cutOffsets.push_back(static_cast<int>(fans.cutUses.size()));
            if (fans.firstCut >= 0 && uses[0] > fans.firstCut) {
                return;
            }
            fans.firstCut = uses[0];
            std::string faces;
            const int named = count > 4 ? 3 : count;
            for (int k = 0; k < named; ++k) {
                faces += (k == 0           ? ""
                          : k + 1 == count ? " and "
                                           : ", ") +
                         std::to_string(FaceOfCorner(fans.faceOffsets, uses[k]));
            }
            if (named < count) {
                faces += " and " + std::to_string(count - named) + " more";
            }
            fans.firstCutText = "edge (" + std::to_string(fv[uses[0]]) + ", " +
                                std::to_string(fv[fans.next[uses[0]]]) + "), faces " + faces +
                                (sameWay ? " traverse it the same way" : " share it");
        });
    return fans;
}

// The split vertices on an interior non-manifold crease (docs/kobbelt.md section 7, after
// OpenSubdiv's far/topologyRefinerFactory.cpp): exactly two cut edges, no boundary edge,
// three or more fans (more faces than edges), and every fan a run of faces from one of the
// two edges to the other. Then each fan's copy of the vertex is a boundary vertex whose two
// boundary edges are copies of the seam's, and every fan's curve rule reads the seam's
// vertices alone. Ours on top, so that every fan sees the vertex alike, the vertex a corner
// of all its fans or of none (docs/schemes.md): a fan of a single face (its copy would end
// the curve as a boundary vertex with one face), or another edge at the vertex tagged
// sharp (a junction in the fans that hold it), make it a corner.
std::vector<char> CreaseVertices(const MeshTopology& mesh, Fans& fans,
                                 const std::vector<char>& split) {
    const std::vector<int>& fv = mesh.faceVertices;
    const int numCorners = static_cast<int>(fv.size());
    const int numCuts = static_cast<int>(fans.cutOffsets.size()) - 1;
    // Per vertex: its first two cut edges and their count, whether a boundary edge ends there.
    std::vector<std::array<int, 2>> cuts(mesh.numVertices, {{-1, -1}});
    std::vector<int> numCutsAt(mesh.numVertices, 0);
    std::vector<char> boundary(mesh.numVertices, 0);
    for (int u : fans.boundaryUses) {
        boundary[fv[u]] = boundary[fv[fans.next[u]]] = 1;
    }
    // Per fan (its root corner): the cut edges that end it (a run of faces has two ends, a
    // closed fan none) and its faces.
    std::vector<std::array<int, 2>> ends(numCorners, {{-1, -1}});
    std::vector<int> numEnds(numCorners, 0), numFaces(numCorners, 0), numFans(mesh.numVertices, 0);
    auto addEnd = [&](int corner, int cutEdge) {
        const int root = internal::FindFan(fans.parent, corner);
        if (numEnds[root] < 2) {
            ends[root][numEnds[root]] = cutEdge;
        }
        ++numEnds[root];
    };
    for (int c = 0; c < numCuts; ++c) {
        const int first = fans.cutUses[fans.cutOffsets[c]];
        for (int v : {fv[first], fv[fans.next[first]]}) {
            if (numCutsAt[v] < 2) {
                cuts[v][numCutsAt[v]] = c;
            }
            ++numCutsAt[v];
        }
        for (int i = fans.cutOffsets[c]; i < fans.cutOffsets[c + 1]; ++i) {
            addEnd(fans.cutUses[i], c);
            addEnd(fans.next[fans.cutUses[i]], c);
        }
    }
    for (int i = 0; i < numCorners; ++i) {
        const int root = internal::FindFan(fans.parent, i);
        ++numFaces[root];
        numFans[fv[i]] += root == i;
    }
    std::vector<char> crease(mesh.numVertices, 0);
    for (int v = 0; v < mesh.numVertices; ++v) {
        crease[v] = split[v] && numCutsAt[v] == 2 && !boundary[v] && numFans[v] >= 3;
    }
    for (int i = 0; i < numCorners; ++i) {
        const int v = fv[i];
        if (!crease[v] || internal::FindFan(fans.parent, i) != i) {
            continue;
        }
        const std::array<int, 2>& e = ends[i];
        const bool bothSeamEdges = (e[0] == cuts[v][0] && e[1] == cuts[v][1]) ||
                                   (e[0] == cuts[v][1] && e[1] == cuts[v][0]);
        if (numEnds[i] != 2 || !bothSeamEdges || numFaces[i] < 2) {
            crease[v] = 0;
        }
    }
    // The other end of a vertex's seam edges, for the tags.
    auto onSeam = [&](int v, int w) {
        for (int c : cuts[v]) {
            const int first = fans.cutUses[fans.cutOffsets[c]];
            if (fv[first] == w || fv[fans.next[first]] == w) {
                return true;
            }
        }
        return false;
    };
    for (const CreaseTag& t : mesh.tags.creases) {
        const bool inRange =
            t.a >= 0 && t.b >= 0 && t.a < mesh.numVertices && t.b < mesh.numVertices;
        if (!inRange || !(t.sharpness > 0)) {
            continue;
        }
        for (const auto& ab : {std::array<int, 2>{{t.a, t.b}}, std::array<int, 2>{{t.b, t.a}}}) {
            if (crease[ab[0]] && !onSeam(ab[0], ab[1])) {
                crease[ab[0]] = 0;
            }
        }
    }
    return crease;
}

// Crease tags over the copies: a tag on an edge at a split vertex names every copy of it.
std::vector<CreaseTag> CutCreases(const MeshTopology& mesh, const ManifoldCut& cut,
                                  const std::vector<char>& split) {
    std::unordered_map<std::uint64_t, std::vector<std::array<int, 2>>> copies;
    for (const CreaseTag& t : mesh.tags.creases) {
        const bool inRange =
            t.a >= 0 && t.b >= 0 && t.a < mesh.numVertices && t.b < mesh.numVertices;
        if (inRange && (split[t.a] || split[t.b])) {
            copies.emplace(EdgeKey(t.a, t.b), std::vector<std::array<int, 2>>());
        }
    }
    std::vector<CreaseTag> creases;
    if (copies.empty()) {
        return mesh.tags.creases;
    }
    const std::vector<int>& fv = cut.mesh.faceVertices;
    std::size_t offset = 0;
    for (int size : cut.mesh.faceSizes) {
        for (int k = 0; k < size; ++k) {
            const int a = fv[offset + k], b = fv[offset + (k + 1) % size];
            auto it = copies.find(EdgeKey(cut.origin[a], cut.origin[b]));
            if (it != copies.end()) {
                const std::array<int, 2> pair = {std::min(a, b), std::max(a, b)};
                if (std::find(it->second.begin(), it->second.end(), pair) == it->second.end()) {
                    it->second.push_back(pair);
                }
            }
        }
        offset += size;
    }
    for (const CreaseTag& t : mesh.tags.creases) {
        auto it = copies.find(EdgeKey(t.a, t.b));
        if (it == copies.end() || it->second.empty()) {
            creases.push_back(t); // not at a split vertex, or no edge: ApplyTags says so
            continue;
        }
        for (const auto& pair : it->second) {
            creases.push_back(CreaseTag{pair[0], pair[1], t.sharpness, t.line});
        }
    }
    return creases;
}

} // namespace

ManifoldCut CutNonManifold(const MeshTopology& mesh) {
    ManifoldCut cut;
    Fans fans = FindFans(mesh);
    const std::vector<int>& fv = mesh.faceVertices;
    const int numCorners = static_cast<int>(fv.size());
    // A vertex is split when its corners fall in more than one fan.
    std::vector<int> firstFan(mesh.numVertices, -1);
    std::vector<char> split(mesh.numVertices, 0);
    bool any = false;
    for (int i = 0; i < numCorners; ++i) {
        const int v = fv[i], fan = internal::FindFan(fans.parent, i);
        if (firstFan[v] < 0) {
            firstFan[v] = fan;
        } else if (firstFan[v] != fan) {
            split[v] = 1;
            any = true;
        }
    }
    if (!any) {
        return cut; // no cut edge either: its ends would be split
    }
    // The first fan keeps the vertex; every other fan gets a copy, in corner order.
    cut.mesh = mesh;
    cut.numInputVertices = mesh.numVertices;
    cut.origin.resize(mesh.numVertices);
    for (int v = 0; v < mesh.numVertices; ++v) {
        cut.origin[v] = v;
    }
    std::unordered_map<int, int> copyOfFan;
    std::vector<int> numFans(mesh.numVertices, 1);
    for (int i = 0; i < numCorners; ++i) {
        const int v = fv[i], fan = internal::FindFan(fans.parent, i);
        if (!split[v] || fan == firstFan[v]) {
            continue;
        }
        auto inserted = copyOfFan.emplace(fan, static_cast<int>(cut.origin.size()));
        if (inserted.second) {
            cut.origin.push_back(v);
            ++numFans[v];
        }
        cut.mesh.faceVertices[i] = inserted.first->second;
    }
    cut.mesh.numVertices = static_cast<int>(cut.origin.size());
    // Two uses of a cut edge in one fan at both ends stay joined in the cut mesh.
    for (std::size_t e = 0; e + 1 < fans.cutOffsets.size(); ++e) {
        for (int i = fans.cutOffsets[e]; i < fans.cutOffsets[e + 1]; ++i) {
            for (int j = i + 1; j < fans.cutOffsets[e + 1]; ++j) {
                const int* nf = cut.mesh.faceVertices.data();
                const int ui = fans.cutUses[i], uj = fans.cutUses[j];
                const int ai = nf[ui], bi = nf[fans.next[ui]], aj = nf[uj], bj = nf[fans.next[uj]];
                if (EdgeKey(ai, bi) == EdgeKey(aj, bj)) {
                    cut.sharpEdges.push_back({ai, bi});
                }
            }
        }
    }
    cut.mesh.tags.creases = CutCreases(mesh, cut, split);
    const std::vector<char> crease = CreaseVertices(mesh, fans, split);
    cut.corner.resize(cut.origin.size());
    for (std::size_t v = 0; v < cut.origin.size(); ++v) {
        cut.corner[v] = split[cut.origin[v]] && !crease[cut.origin[v]];
    }
    cut.numNonManifoldEdges = static_cast<int>(fans.cutOffsets.size()) - 1;
    int firstSplit = -1;
    for (int v = 0; v < mesh.numVertices; ++v) {
        cut.numNonManifoldVertices += split[v];
        cut.numCreaseVertices += crease[v];
        firstSplit = firstSplit < 0 && split[v] ? v : firstSplit;
    }
    cut.warning = "non-manifold input, refined cut open with a corner per fan: " +
                  std::to_string(cut.numNonManifoldEdges) + " edge(s)" +
                  (fans.firstCut >= 0 ? " (the first: " + fans.firstCutText + ")" : "") + " and " +
                  std::to_string(cut.numNonManifoldVertices) +
                  " vertex(es) with more than one fan (the first: vertex " +
                  std::to_string(firstSplit) + ", " + std::to_string(numFans[firstSplit]) +
                  " fans)";
    if (cut.numCreaseVertices > 0) {
        cut.warning += "; " + std::to_string(cut.numCreaseVertices) +
                       " of those vertices are on interior non-manifold creases, refined as "
                       "crease vertices (no corners unless tagged)";
    }
    return cut;
}

void MarkCut(const ManifoldCut& cut, QuadTopology& level0) {
    const int numInput = cut.numInputVertices;
    const int numVertices = static_cast<int>(cut.origin.size());
    std::vector<char> copied(numVertices, 0);
    std::vector<std::array<int, 2>> vertexTwins, edgeTwins;
    for (int v = numInput; v < numVertices; ++v) {
        copied[v] = copied[cut.origin[v]] = 1;
        vertexTwins.push_back({v, cut.origin[v]});
    }
    for (int v = 0; v < numVertices; ++v) {
        if (cut.corner[v]) {
            level0.SetVertexCorner(v, true);
        } else if (v >= numInput) {
            // On a crease: the copy is as sharp as the vertex (a `t corner` tag names it).
            level0.SetVertexSharpness(v, level0.GetVertexSharpness(cut.origin[v]));
        }
    }
    for (const auto& e : cut.sharpEdges) {
        const int edge = level0.FindEdge(e[0], e[1]);
        if (edge < 0) {
            throw std::logic_error("a shared cut edge is not an edge of the cut mesh");
        }
        level0.SetEdgeSharp(edge, true);
    }
    // The copies of a cut edge join copies of its ends; the first edge found is the original.
    // Its faces, over all copies, say what its children are (QuadTopology::SetTwins).
    struct Copies {
        int first, faces;
    };
    std::unordered_map<std::uint64_t, Copies> copies;
    std::vector<std::uint64_t> twinKeys;
    for (int e = 0; e < level0.GetNumEdges(); ++e) {
        const auto ev = level0.GetEdgeVertices(e);
        if (copied[ev[0]] && copied[ev[1]]) {
            const std::uint64_t key = EdgeKey(cut.origin[ev[0]], cut.origin[ev[1]]);
            auto inserted = copies.emplace(key, Copies{e, 0});
            inserted.first->second.faces += level0.IsEdgeBoundary(e) ? 1 : 2;
            if (!inserted.second) {
                edgeTwins.push_back({e, inserted.first->second.first});
                twinKeys.push_back(key);
            }
        }
    }
    std::vector<unsigned char> onCrease(edgeTwins.size());
    for (std::size_t i = 0; i < edgeTwins.size(); ++i) {
        onCrease[i] = copies[twinKeys[i]].faces >= 3;
    }
    level0.SetTwins(std::move(vertexTwins), std::move(edgeTwins), std::move(onCrease));
}

} // namespace topology
} // namespace isubd
