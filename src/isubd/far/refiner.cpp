#include "isubd/far/refiner.h"

namespace isubd {
namespace far {

Refiner::Refiner(const stencils::Scheme& scheme, topology::QuadTopology level0)
    : _scheme(&scheme)
    , _level0(std::make_unique<topology::QuadTopology>(std::move(level0))) {
    scheme.Prepare(*_level0);
}

const topology::QuadTopology& Refiner::GetLevel(int level) const {
    return level == 0 ? *_level0 : _refinements.at(level - 1)->GetChild();
}

void Refiner::RefineUniform(int maxLevel, bool fullTopologyInLastLevel) {
    while (GetMaxLevel() < maxLevel) {
        if (!_refinements.empty()) {
            _refinements.back()->CompleteChild();
        }
        const bool last = GetMaxLevel() + 1 == maxLevel;
        _refinements.push_back(std::make_unique<topology::QuadRefinement>(
            GetLevel(GetMaxLevel()), _scheme->GetArity(0), _scheme->GetArity(1),
            !last || fullTopologyInLastLevel));
    }
    if (fullTopologyInLastLevel && !_refinements.empty()) {
        _refinements.back()->CompleteChild();
    }
}

} // namespace far
} // namespace isubd
