#ifndef ISUBD_FAR_REFINER_H
#define ISUBD_FAR_REFINER_H

#include "isubd/far/topologyLevel.h"
#include "isubd/topology/compressedRows.h"
#include "isubd/topology/fvarLinear.h"

#include <opensubdiv/version.h>

#include <memory>
#include <string>
#include <vector>

namespace OpenSubdiv {
namespace OPENSUBDIV_VERSION {
namespace Far {
struct TopologyDescriptor;
}
} // namespace OPENSUBDIV_VERSION
} // namespace OpenSubdiv

namespace isubd {
namespace stencils {
class Scheme;
}
namespace topology {
class QuadRefinement;
class QuadTopology;
struct MeshTopology;
} // namespace topology
namespace far {
namespace internal {
struct RefinerAccess;
}

/// Level-0 vertices as combinations of the control vertices, when they differ (e.g. the
/// split that turns non-quad input into quads): row v of `rows` is level-0 vertex v. No
/// rows: level 0 is the control mesh itself.
struct ControlMap {
    int numControlVertices = 0;
    topology::CompressedRows rows;

    bool IsIdentity() const { return rows.GetNumRows() == 0; }
};

/// How a mesh with faces other than quads becomes quads (docs/schemes.md, "Triangles and
/// n-gons"). Smooth: the split is the first level, its new points placed by interpolatory
/// rules (stencils::SplitPolygons), so that level L has the faces OpenSubdiv gives at level
/// L. Linear: edge midpoints and centroids before the first level, which the limit then
/// interpolates too; not counted as a level.
enum class SplitRule { Smooth, Linear };

/// \brief Uniform refinement of a quad mesh's topology by a scheme, level by level: the
/// role of Far::TopologyRefiner. Vertex data is refined by far::PrimvarRefiner and
/// stencil tables are built by far::StencilTableFactory, both from a const Refiner.
class Refiner {
public:
    /// The deepest level RefineUniform() accepts: a single binary quad refined this often
    /// has 4^15 = 2^30 faces, the most that int indices hold (Far's limit is lower).
    static constexpr int kDeepestBinaryLevel = 15;

    /// Keeps a copy of the scheme and prepares level 0 for it (Scheme::Prepare).
    /// \throw std::invalid_argument naming the offending vertex or face if the scheme
    /// cannot refine it.
    Refiner(const stencils::Scheme& scheme, topology::QuadTopology level0, ControlMap map = {});
    ~Refiner();
    Refiner(const Refiner&) = delete;
    Refiner& operator=(const Refiner&) = delete;

    /// From a polygon mesh's topology (positions are not needed): takes faces with a
    /// collapsed edge without the repeat, validates it (topology::ValidateTopology), and if
    /// the scheme takes any topology splits it unless it is all quads (as `split` says) and cuts
    /// its non-manifold parts open (topology::CutNonManifold); applies its tags if the scheme
    /// models them, marks its holes and prepares level 0. Warnings (isolated vertices,
    /// collapsed edges, non-manifold parts, ignored tags, parameters outside the scheme's
    /// proven range) are appended to `warnings`.
    /// \throw std::invalid_argument naming the element the scheme cannot refine.
    /// Non-quad input is split by `split`; with SplitRule::Smooth the split is level 1 of
    /// OpenSubdiv's numbering and this refiner's level 0 (GetNumSplitLevels()).
    static std::unique_ptr<Refiner> Create(const stencils::Scheme& scheme,
                                           const topology::MeshTopology& mesh,
                                           std::vector<std::string>* warnings = nullptr,
                                           SplitRule split = SplitRule::Smooth);

    /// The same from the descriptor a renderer fills for OpenSubdiv: faces, crease edges
    /// and corner vertices with their sharpness (OpenSubdiv's semi-sharp semantics; see
    /// docs/schemes.md), holes, and face-varying channels (which CreateFaceVarying refines;
    /// this refiner ignores them).
    static std::unique_ptr<Refiner> Create(const stencils::Scheme& scheme,
                                           const OpenSubdiv::Far::TopologyDescriptor& descriptor,
                                           std::vector<std::string>* warnings = nullptr,
                                           SplitRule split = SplitRule::Smooth);

    /// The refiner of face-varying channel `channel` of `mesh` (e.g. UVs): the same scheme on
    /// the channel's own topology (topology::GetChannelTopology), whose seams are boundaries,
    /// with the channel's values as its control vertices; FVarLinear::All refines with
    /// Kobbelt's rules at omega = 0 (bilinear) instead. Its levels have the faces of the
    /// vertex refiner's levels in the same order, so a face's corners index both.
    /// \throw std::invalid_argument naming the element if the channel cannot be refined
    /// (e.g. a grid scheme on a channel with seams), or if it does not keep the vertices'
    /// faces (a face that degenerates in one of them only).
    static std::unique_ptr<Refiner> CreateFaceVarying(const stencils::Scheme& scheme,
                                                      const topology::MeshTopology& mesh,
                                                      int channel, topology::FVarLinear mode,
                                                      SplitRule split = SplitRule::Smooth);
    /// The same from a descriptor's FVarChannel (reversed with its faces if left-handed).
    static std::unique_ptr<Refiner>
    CreateFaceVarying(const stencils::Scheme& scheme,
                      const OpenSubdiv::Far::TopologyDescriptor& descriptor, int channel,
                      topology::FVarLinear mode, SplitRule split = SplitRule::Smooth);

    /// Refines to maxLevel (adds the missing levels). As in Far, the last level gets only
    /// its faces unless fullTopologyInLastLevel; refining further completes it.
    /// \throw std::length_error, before any work, if maxLevel > GetDeepestLevelAllowed().
    void RefineUniform(int maxLevel, bool fullTopologyInLastLevel = false);

    /// The deepest level this scheme may refine to: kDeepestBinaryLevel for binary schemes, fewer
    /// for higher arities, so that one face's children still fit int indices.
    int GetDeepestLevelAllowed() const;

    const stencils::Scheme& GetScheme() const { return *_scheme; }
    int GetMaxLevel() const { return static_cast<int>(_refinements.size()); }
    /// A view of `level` (0 <= level <= GetMaxLevel()), valid while the refiner keeps it.
    TopologyLevel GetLevel(int level) const { return TopologyLevel(GetQuadLevel(level)); }

    /// 1 when level 0 is the smooth split of non-quad input, which OpenSubdiv counts as
    /// level 1: this refiner's level k is then OpenSubdiv's level k + 1. 0 otherwise (all
    /// quads, or SplitRule::Linear).
    int GetNumSplitLevels() const { return _numSplitLevels; }
    /// The first level that refines the control mesh, the least a table or an output can
    /// be of: 1, or 0 when level 0 is the smooth split.
    int GetFirstRefinedLevel() const { return 1 - _numSplitLevels; }
    /// The sizes of the input faces when level 0 splits them (smooth or linear split): input
    /// face f of size k is level-0 quads first..first+k-1, first the sum of the sizes
    /// before it, quad i from corner i (s toward corner i+1, t toward corner i-1, as a
    /// Far::PtexIndices sub-face). Empty when level 0 is the input's own quads.
    const std::vector<int>& GetSplitFaceSizes() const { return _splitFaceSizes; }

    /// The control vertices: those of the input mesh (before any split or cut).
    int GetNumControlVertices() const;
    const ControlMap& GetControlMap() const { return _map; }

private:
    // isubd's own layers reach the levels' topology, the refinements and the one-shot
    // path that frees levels as it goes through internal::RefinerAccess (refinerAccess.h).
    friend struct internal::RefinerAccess;

    enum class LastLevel { Full, FacesOnly, DeferredFaces };
    // Adds the missing levels, the last one built as `last` says.
    void Refine(int maxLevel, LastLevel last);
    const topology::QuadTopology& GetQuadLevel(int level) const;

    std::unique_ptr<stencils::Scheme> _scheme;
    std::unique_ptr<topology::QuadTopology> _level0;
    ControlMap _map;
    int _numSplitLevels = 0;
    std::vector<int> _splitFaceSizes;
    std::vector<std::unique_ptr<topology::QuadRefinement>> _refinements;
};

/// The deepest level a scheme of these arities may refine to (see Refiner::kDeepestBinaryLevel).
int GetDeepestLevelAllowed(int arity0, int arity1);

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_REFINER_H
