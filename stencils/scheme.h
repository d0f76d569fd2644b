#ifndef ISUBD_STENCILS_SCHEME_H
#define ISUBD_STENCILS_SCHEME_H

#include "isubd/stencils/limitTangents.h"
#include "isubd/topology/quadRefinement.h"
#include "isubd/topology/quadTopology.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace isubd {
namespace stencils {

/// Which tags a mask sees: in the sharp evaluation of a level with fractional sharpness
/// (0 < s < 1) every tagged element counts as sharp, in the smooth one only those with
/// s >= 1; levels without fractional sharpness have the smooth evaluation only.
enum class MaskEvaluation { Smooth, Sharp };

/// The children of one refinement step are made in phases, in order; phase p's in groups
/// (work a scheme shares between a group's children, such as gathering a face's
/// neighbourhood, it does once per group). A mask reads the parent level's vertices, or,
/// with readsChildren, the children that earlier phases made.
struct MaskPhase {
    int numGroups = 0;
    bool readsChildren = false;
};

/// The masks of one group: per child vertex, weighted points (parent or child vertices, as
/// the phase reads).
class MaskRows {
public:
    using Terms = std::vector<std::pair<int, double>>;

    void Clear() {
        _children.clear();
        _begins.clear();
        _terms.clear();
    }
    /// Starts the mask of child vertex `child`: the terms appended next are its.
    void BeginChild(int child) {
        _children.push_back(child);
        _begins.push_back(_terms.size());
    }
    /// The terms of the current mask, to append to.
    Terms& GetTerms() { return _terms; }

    int GetNumRows() const { return static_cast<int>(_children.size()); }
    int GetChild(int row) const { return _children[std::size_t(row)]; }
    std::size_t GetBegin(int row) const { return _begins[std::size_t(row)]; }
    std::size_t GetEnd(int row) const {
        return row + 1 < GetNumRows() ? _begins[std::size_t(row) + 1] : _terms.size();
    }
    const Terms& GetAllTerms() const { return _terms; }

private:
    std::vector<int> _children;
    std::vector<std::size_t> _begins;
    Terms _terms;
};

/// Per-thread working memory of a LevelMasks (e.g. a gathered grid neighbourhood).
class MaskScratch {
public:
    virtual ~MaskScratch() = default;
};

/// \brief The rules of one refinement step as masks, for one refinement: made once per
/// step by Scheme::CreateLevelMasks, then asked for every group from parallel loops (so
/// Compute is const and keeps its state in the scratch). stencils::RefineLevel (the
/// driver, refineLevel.h) evaluates them, on positions and on stencils alike.
class LevelMasks {
public:
    virtual ~LevelMasks() = default;

    virtual const std::vector<MaskPhase>& GetPhases() const = 0;
    /// The fraction of the sharp evaluation in group `group` of `phase` (0: the smooth
    /// evaluation alone, the only one asked for then). The driver blends: a group that
    /// reads parents is evaluated in both, each kept for the children that later phases
    /// make from it, and its children are (1 - s) smooth + s sharp; a group that reads
    /// children evaluates each with that evaluation's children, weighted 1 - s and s.
    virtual float GetBlend(int /*phase*/, int /*group*/) const { return 0.0f; }
    /// Whether a mask may name a point twice (the driver then merges them for stencils).
    virtual bool RepeatsPoints() const { return false; }
    virtual std::unique_ptr<MaskScratch> CreateScratch() const { return nullptr; }

    /// Appends the masks of the children of group `group` of `phase`, every weight times
    /// `weight`.
    virtual void Compute(MaskEvaluation evaluation, int phase, int group, double weight,
                         MaskScratch* scratch, MaskRows& out) const = 0;
};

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
