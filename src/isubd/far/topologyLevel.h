#ifndef ISUBD_FAR_TOPOLOGY_LEVEL_H
#define ISUBD_FAR_TOPOLOGY_LEVEL_H

#include <array>
#include <vector>

namespace isubd {
namespace topology {
class QuadTopology;
}
namespace far {

class Refiner;

/// \brief A read-only view of one level of a Refiner, in the manner of Far::TopologyLevel:
/// counts, a quad's vertices, tags and the faces a refined mesh emits, without the
/// refinement's internals. Valid while the refiner keeps the level.
class TopologyLevel {
public:
    int GetNumVertices() const;
    int GetNumFaces() const;
    /// Valid once the level is complete (every level but the last, unless it was refined
    /// with fullTopologyInLastLevel).
    int GetNumEdges() const;

    /// The four vertices of quad `face`, in order.
    std::array<int, 4> GetFaceVertices(int face) const;
    /// Four vertices per face, holes included: face f's at 4f.
    const std::vector<int>& GetFaceVertexIndices() const;
    bool IsFaceHole(int face) const;

    /// The edge between two vertices, or -1 (the level must be complete).
    int FindEdge(int v0, int v1) const;
    /// OpenSubdiv's sharpness: 0 smooth, >= 1 sharp (a crease, a corner), in between
    /// semi-sharp.
    float GetEdgeSharpness(int edge) const;
    float GetVertexSharpness(int vertex) const;

    /// Four vertices per face that is not a hole, the copies that non-manifold input was
    /// cut into replaced by their originals: the faces a refined mesh emits, over this
    /// level's vertices (a stencil table's rows).
    std::vector<int> GetEmittedFaceVertices() const;
    /// The mesh a refined level emits: its vertices but the copies that non-manifold input
    /// was cut into, and the faces that are not holes over them. Its numbering is a limit
    /// table's rows (LimitStencilTableFactory::Result::vertices is `vertices`) and
    /// `isubd refine`'s output.
    struct EmittedMesh {
        std::vector<int> vertices;     ///< emitted vertex i is level vertex vertices[i]; empty: all
        std::vector<int> faceVertices; ///< four per face, over the emitted vertices
    };
    EmittedMesh GetEmittedMesh() const;

private:
    friend class Refiner;
    explicit TopologyLevel(const topology::QuadTopology& level)
        : _level(&level) {}

    const topology::QuadTopology* _level;
};

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_TOPOLOGY_LEVEL_H
