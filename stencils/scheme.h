#ifndef ISUBD_STENCILS_SCHEME_H
#define ISUBD_STENCILS_SCHEME_H

#include <memory>
#include <string>
#include <vector>

namespace isubd {
namespace mask {
class LagrangeMask;
}
namespace topology {
class QuadRefinement;
class QuadTopology;
} // namespace topology
namespace stencils {

class LevelMasks;     // levelMasks.h: the masks of one step, for the driver
struct LimitTangents; // limitTangents.h

/// \brief A subdivision scheme for quad meshes: the rules of one refinement step.
///
/// A scheme states its rules as masks (LevelMasks): which points, with which weights,
/// make each child, as Sdc's schemes do for Far. One driver applies them
/// (stencils::RefineLevel): to positions (direct refinement) and to sparse stencils (stencil
/// tables); far::PrimvarRefiner serves any other point type from the latter. The factory
/// and the tools only see this interface, so adding a scheme means adding a file of masks in
/// stencils/ and registering it in schemeRegistry.cpp (docs/architecture.md).
class Scheme {
public:
    virtual ~Scheme() = default;

    /// A copy (refiners keep their own, so that a scheme may be a temporary).
    virtual std::unique_ptr<Scheme> Clone() const = 0;

    /// The scheme's name with its parameters, e.g. "lagrange-3ary-4pt".
    virtual std::string GetName() const = 0;

    /// Checks that the scheme can refine this level-0 mesh, and prepares it (e.g. labels
    /// edge directions). Throws std::invalid_argument naming the first offending vertex or
    /// face and saying why.
    virtual void Prepare(topology::QuadTopology& level0) const = 0;

    /// Whether the scheme refines meshes with faces other than quads (after a split into
    /// quads: stencils::SplitPolygons).
    virtual bool AcceptsAnyPolygons() const { return false; }
    /// The tension omega of Kobbelt's rules that the split of non-quad input uses (its
    /// first level is binary whatever the scheme's arity): the binary 4-point rule's.
    virtual double GetSplitOmega() const { return 1.0; }
    /// Whether the scheme models sharp edges and corners (OBJ `t crease`, `t corner`).
    virtual bool ModelsTags() const { return false; }
    /// Warnings about this mesh that do not stop refinement (e.g. a parameter outside the
    /// range where smoothness is proven for the mesh's valences).
    virtual std::vector<std::string> GetWarnings(const topology::QuadTopology&) const { return {}; }

    /// The arity along edges of direction class 0 and 1.
    virtual int GetArity(int directionClass) const = 0;

    /// Upper bound on the entries of a per-level stencil (for memory estimates).
    virtual int GetLevelStencilSizeBound() const = 0;
    /// The average number of entries of a factorized stencil after `level` levels, on a
    /// regular region (for memory estimates).
    virtual double GetFactorizedStencilSize(int level) const = 0;

    /// The curve scheme whose tensor product the rules are on a regular region (interior
    /// vertices of valence 4, no tags), for edges of a direction class; nullptr if the rules
    /// are no tensor product there. Limit evaluation at any (face, u, v) reads it
    /// (far::LimitStencilTableFactory, docs/limit.md).
    virtual const mask::LagrangeMask* GetRegularCurveMask(int /*directionClass*/) const {
        return nullptr;
    }

    /// The masks of one refinement step (the refinement outlives them).
    virtual std::unique_ptr<LevelMasks>
    CreateLevelMasks(const topology::QuadRefinement& refinement) const = 0;

    /// The limit tangents at `vertex` of a refined level (complete topology), as weights
    /// over the level's vertices (limitTangents.h, docs/limit.md). The schemes interpolate,
    /// so the vertex is its own limit position.
    virtual LimitTangents GetLimitTangents(const topology::QuadTopology& level,
                                           int vertex) const = 0;
};

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_SCHEME_H
