#include "isubd/far/primvarRefiner.h"

#include "isubd/far/levelRows.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/stencils/refineLevel.h"
#include "isubd/stencils/scheme.h"

#include <stdexcept>

namespace isubd {
namespace far {

PrimvarRefiner::PrimvarRefiner(const Refiner& refiner)
    : _refiner(refiner) {}

void PrimvarRefiner::InterpolateDirect(int level, const stencils::Point3d* src,
                                       stencils::Point3d* dst) const {
    stencils::RefineLevel(_refiner.GetScheme(),
                          internal::RefinerAccess::GetRefinement(_refiner, level), src, dst);
}

void PrimvarRefiner::InterpolateDirect(int level, const stencils::SparseStencil<double>* src,
                                       stencils::SparseStencil<double>* dst) const {
    stencils::RefineLevel(_refiner.GetScheme(),
                          internal::RefinerAccess::GetRefinement(_refiner, level), src, dst);
}

const topology::CompressedRows& PrimvarRefiner::GetLevelStencils(int level) const {
    if (level < 1 || level > _refiner.GetMaxLevel()) {
        throw std::out_of_range("level " + std::to_string(level) + " is not refined (1 to " +
                                std::to_string(_refiner.GetMaxLevel()) + ")");
    }
    const std::lock_guard<std::mutex> lock(_mutex);
    if (_levels.size() < static_cast<std::size_t>(level)) {
        _levels.resize(level);
    }
    std::unique_ptr<topology::CompressedRows>& slot = _levels[level - 1];
    if (!slot) {
        slot =
            std::make_unique<topology::CompressedRows>(internal::BuildLevelRows(_refiner, level));
    }
    return *slot;
}

} // namespace far
} // namespace isubd
