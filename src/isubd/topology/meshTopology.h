#ifndef ISUBD_TOPOLOGY_MESH_TOPOLOGY_H
#define ISUBD_TOPOLOGY_MESH_TOPOLOGY_H

#include "isubd/topology/compressedRows.h"
#include "isubd/topology/quadTopology.h"

#include <string>
#include <vector>

namespace isubd {
namespace topology {

/// OpenSubdiv's OBJ tags that isubd models: `t crease` (sharp edges), `t corner` and
/// `t creasemethod` (`t hole` goes to MeshTopology::holes). Indices are 0-based vertices;
/// `line` is the tag's line in its file (0 if none); sharpness as docs/kobbelt.md
/// section 8 gives it meaning.
struct CreaseTag {
    int a, b;
    double sharpness;
    int line;
};
struct CornerTag {
    int vertex;
    double sharpness;
    int line;
};
struct MeshTags {
    std::vector<CreaseTag> creases;
    std::vector<CornerTag> corners;
    /// `t creasemethod chaikin`: OpenSubdiv's Chaikin rule for the children's sharpness
    /// along crease curves (else uniform, `normal`).
    bool chaikin = false;
    /// No crease and no corner (the crease method alone changes nothing).
    bool IsEmpty() const { return creases.empty() && corners.empty(); }
};

/// Face-varying data (e.g. UVs): values of their own, indexed per face corner in the order
/// of MeshTopology::faceVertices, as Far::TopologyDescriptor::FVarChannel holds them. Where
/// two faces that share an edge index different values there, the channel has a seam.
struct FVarChannel {
    int numValues = 0;
    std::vector<int> valueIndices;
};

/// \brief The topology of a polygon mesh, without positions: what a Far::TopologyDescriptor
/// holds, in arrays that own their data. Mesh files, generators and
/// far::Refiner::Create(scheme, const Far::TopologyDescriptor&) all produce one.
struct MeshTopology {
    int numVertices = 0;
    std::vector<int> faceSizes;
    std::vector<int> faceVertices;
    MeshTags tags;
    /// Faces that take part in the rules of their neighbours but are not emitted (Far's
    /// holes): their children are holes at every level.
    std::vector<int> holes;
    /// Face-varying channels (topology::GetChannelTopology refines each on its own).
    std::vector<FVarChannel> fvarChannels;

    int GetNumFaces() const { return static_cast<int>(faceSizes.size()); }
    bool IsAllQuads() const;
};

/// Whether ValidateTopology refuses non-manifold edges and vertices: schemes of arbitrary
/// topology refine them (topology/nonManifold.h), grid schemes cannot.
enum class NonManifold { Refuse, Allow };

/// Refuses, with a message naming the element: a face index out of range, a face that
/// repeats a vertex, a hole index out of range, and unless allowed an edge with more than
/// two faces or traversed the same way by two faces and a vertex whose faces form more than
/// one fan, a face-varying channel with an index count other than the faces' or a value
/// index out of range. Returns one warning for the isolated vertices (they are kept and
/// copied). `manifold`, if given, is set to whether every vertex's faces form one fan: then
/// CutNonManifold(mesh) is the identity (the same fans), and need not be asked.
std::vector<std::string> ValidateTopology(const MeshTopology& mesh,
                                          NonManifold policy = NonManifold::Refuse,
                                          bool* manifold = nullptr);

/// Linear split of every face (quads included, so that no edge is left with a hanging
/// midpoint): a k-gon becomes k quads through its centroid and its edge midpoints, in Far's
/// order (original vertices, then one centroid per face, then one midpoint per edge in the
/// order edges first appear). The result's `rows` express each of its vertices over the
/// original ones; crease tags carry over to both halves of an edge with their sharpness
/// (the split is not a level: nothing is decremented), and the quads of a hole are holes.
struct SplitMesh {
    MeshTopology mesh;
    CompressedRows rows; ///< row v: vertex v of `mesh` over the original vertices
};
SplitMesh SplitLinear(const MeshTopology& mesh);

/// The quad topology of an all-quad mesh, holes marked. Throws std::invalid_argument naming
/// the first face that is not a quad (`why` says who needs quads), or what
/// QuadTopology::Create refuses.
QuadTopology ToQuadTopology(const MeshTopology& mesh, const std::string& why);

/// Sets the tagged edges' and vertices' sharpness (as given, in float; not above 0 is 0)
/// and the crease method on the quad topology of the same vertices. Repeated tags: the
/// last wins. Throws
/// std::invalid_argument, naming the tag's line, for a crease on two vertices that share no
/// edge (even at sharpness 0). Returns warnings: a corner on a vertex with no sharp or
/// boundary edge has no effect.
std::vector<std::string> ApplyTags(const MeshTags& tags, QuadTopology& topology);

} // namespace topology
} // namespace isubd

#endif // ISUBD_TOPOLOGY_MESH_TOPOLOGY_H
