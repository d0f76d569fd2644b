#include "isubd/far/primvarRefiner.h"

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
        // The scheme's rules on identity stencils: each child over its parents.
        using Stencil = stencils::SparseStencil<double>;
        const int numParents = _refiner.GetLevel(level - 1).GetNumVertices();
        std::vector<Stencil> parents(numParents);
        std::vector<Stencil> children(_refiner.GetLevel(level).GetNumVertices());
        for (int i = 0; i < numParents; ++i) {
            parents[i] = Stencil::Control(i);
        }
        Interpolate(level, parents.data(), children.data());
        auto s = std::make_unique<topology::CompressedRows>();
        for (Stencil& c : children) {
            c.Finalize();
            for (const auto& e : c.GetEntries()) {
                s->Add(e.first, e.second);
            }
            s->EndRow();
        }
        slot = std::move(s);
    }
    return *slot;
}

} // namespace far
} // namespace isubd
