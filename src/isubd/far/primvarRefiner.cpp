#include "isubd/far/primvarRefiner.h"

#include <stdexcept>

namespace isubd {
namespace far {

PrimvarRefiner::PrimvarRefiner(const Refiner& refiner)
    : _refiner(refiner) {}

const PrimvarRefiner::LevelStencils& PrimvarRefiner::GetLevelStencils(int level) const {
    if (level < 1 || level > _refiner.GetMaxLevel()) {
        throw std::out_of_range("level " + std::to_string(level) + " is not refined (1 to " +
                                std::to_string(_refiner.GetMaxLevel()) + ")");
    }
    const std::lock_guard<std::mutex> lock(_mutex);
    if (_levels.size() < static_cast<std::size_t>(level)) {
        _levels.resize(level);
    }
    std::unique_ptr<LevelStencils>& slot = _levels[level - 1];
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
        auto s = std::make_unique<LevelStencils>();
        s->offsets.push_back(0);
        for (Stencil& c : children) {
            c.Finalize();
            for (const auto& e : c.GetEntries()) {
                s->indices.push_back(e.first);
                s->weights.push_back(e.second);
            }
            s->offsets.push_back(static_cast<int>(s->indices.size()));
        }
        slot = std::move(s);
    }
    return *slot;
}

} // namespace far
} // namespace isubd
