#ifndef ISUBD_TOPOLOGY_NON_MANIFOLD_H
#define ISUBD_TOPOLOGY_NON_MANIFOLD_H

#include "isubd/topology/meshTopology.h"

#include <array>
#include <string>
#include <vector>

namespace isubd {
namespace topology {

/// Takes a face whose repeated vertices are consecutive (a collapsed edge, `f 4 3 5 5`) as
/// the polygon without the repeats, and leaves out a face that has fewer than 3 vertices
/// then (`f 1 1 2 2`: no area), renumbering the faces and holes after it. Returns a warning
/// for each kind, naming the first face. A face that repeats a vertex otherwise (`f 1 2 1
/// 3`) is left for ValidateTopology to refuse, as is any malformed face.
std::vector<std::string> CollapseRepeatedVertices(MeshTopology& mesh);

/// \brief Non-manifold input made manifold, as docs/kobbelt.md section 7 refines it.
///
/// Each non-manifold edge (more than two faces, or two faces that traverse it the same
/// way) is cut open: every face keeps its own copy. Then each vertex whose faces form more
/// than one fan gets one copy per fan (the first fan keeps the vertex's index, the others
/// get new ones after the last vertex) and every copy is a corner, except on an interior
/// non-manifold crease: a vertex with exactly two non-manifold edges, no boundary edge and
/// three or more fans, each of them of two faces or more, running from one of those edges
/// to the other, and no other edge of it tagged sharp. There each fan sees the two edges
/// as its boundary, so that every fan's curve rule reads the seam alone and the seam is a
/// curve through the vertex. Refining `mesh` with those corners is section 7's semantics;
/// MarkCut() puts them on its quad topology, with the copies as twins that a refined mesh
/// emits once (QuadTopology::SetTwins).
struct ManifoldCut {
    MeshTopology mesh; ///< the same faces, holes and tags, over the copies
    int numInputVertices = 0;
    std::vector<int> origin; ///< the input vertex each vertex of `mesh` copies
    /// Per vertex of `mesh`: whether it is a corner of each of its fans (the copies of a
    /// fan-split vertex, and the vertex itself, unless it is on an interior non-manifold
    /// crease).
    std::vector<char> corner;
    /// Vertex pairs of `mesh` joined by the two uses of a non-manifold edge that share a fan
    /// at both ends: manifold in `mesh`, so they are made infinitely sharp instead.
    std::vector<std::array<int, 2>> sharpEdges;
    int numNonManifoldEdges = 0, numNonManifoldVertices = 0;
    int numCreaseVertices = 0; ///< of the non-manifold vertices, those on interior creases
    std::string warning;       ///< counts and the first of each named; empty if manifold

    bool IsIdentity() const { return warning.empty(); }
};

/// \pre mesh passed ValidateTopology(mesh, NonManifold::Allow). Cheap when the mesh is
/// manifold: the result is then the identity (mesh empty).
ManifoldCut CutNonManifold(const MeshTopology& mesh);

/// Marks the cut on the quad topology of cut.mesh (after its tags): the corners
/// (cut.corner), the shared uses infinitely sharp, and the copies of vertices and of cut
/// edges as twins of the first. The copies of a vertex on an interior non-manifold crease
/// get its own sharpness (a `t corner` tag names the first), so that every fan sees it
/// alike; the children of a cut edge of three or more faces are crease vertices, those of
/// other cut edges corners (QuadTopology::SetTwins).
void MarkCut(const ManifoldCut& cut, QuadTopology& level0);

} // namespace topology
} // namespace isubd

#endif // ISUBD_TOPOLOGY_NON_MANIFOLD_H
