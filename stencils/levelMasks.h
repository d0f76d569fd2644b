#ifndef ISUBD_STENCILS_LEVEL_MASKS_H
#define ISUBD_STENCILS_LEVEL_MASKS_H

// The interface between a scheme and the driver (refineLevel.h): what a scheme's
// CreateLevelMasks returns. Schemes and the driver include it; a renderer, which only
// names a scheme, does not need it (scheme.h forward-declares LevelMasks).

#include <cstddef>
#include <memory>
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
/// with readsChildren, the children that earlier phases made. A phase that keepsParents
/// is interpolation's: child v is parent v for v < numGroups, which the driver copies
/// without asking for masks (a mask per old vertex was a tenth of a level's work).
struct MaskPhase {
    int numGroups = 0;
    bool readsChildren = false;
    bool keepsParents = false;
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

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_LEVEL_MASKS_H
