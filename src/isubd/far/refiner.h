#ifndef ISUBD_FAR_REFINER_H
#define ISUBD_FAR_REFINER_H

#include "isubd/stencils/scheme.h"
#include "isubd/topology/quadRefinement.h"

#include <memory>
#include <vector>

namespace isubd {
namespace far {

/// \brief Uniform refinement of a quad mesh's topology by a scheme, level by level, and
/// interpolation of vertex data through the scheme's rules (the roles of
/// Far::TopologyRefiner and Far::PrimvarRefiner).
class Refiner {
public:
    /// Prepares level 0 for the scheme (Scheme::Prepare); throws std::invalid_argument
    /// naming the offending vertex or face if the scheme cannot refine it.
    Refiner(const stencils::Scheme& scheme, topology::QuadTopology level0);

    /// Refines to maxLevel (adds the missing levels). As in Far, the last level gets only
    /// faces and edges unless fullTopologyInLastLevel; refining further completes it.
    void RefineUniform(int maxLevel, bool fullTopologyInLastLevel = false);

    const stencils::Scheme& GetScheme() const { return *_scheme; }
    int GetMaxLevel() const { return static_cast<int>(_refinements.size()); }
    const topology::QuadTopology& GetLevel(int level) const;
    /// The refinement from level - 1 to level (level >= 1).
    const topology::QuadRefinement& GetRefinement(int level) const {
        return *_refinements.at(level - 1);
    }

    /// One level of the rules: dst holds the vertices of `level`, src those of level - 1.
    template <class T>
    void Interpolate(int level, const T* src, T* dst) const {
        _scheme->Refine(GetRefinement(level), src, dst);
    }

private:
    const stencils::Scheme* _scheme;
    std::unique_ptr<topology::QuadTopology> _level0;
    std::vector<std::unique_ptr<topology::QuadRefinement>> _refinements;
};

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_REFINER_H
