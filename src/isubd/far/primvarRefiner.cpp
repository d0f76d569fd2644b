#include "isubd/far/primvarRefiner.h"

#include "isubd/far/levelRows.h"

#include <stdexcept>

namespace isubd {
namespace far {

PrimvarRefiner::PrimvarRefiner(const Refiner& refiner)
    : _refiner(refiner) {}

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
