// StencilTableFactory's memory estimate (EstimateMemory, CheckMemory): a build's peak from
// the level counts (levelCounts.h), without building anything.

#include "isubd/far/stencilTableFactory.h"

#include "isubd/far/levelCounts.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/stencils/scheme.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace isubd {
namespace far {

namespace {

using internal::CountChild;
using internal::CountLevel0;
using internal::Counts;
using internal::IsDirect;
using internal::TopologyBytes;

// Bytes per stored entry: an index and a double weight in rows; index and float in the
// float table; a sparse stencil entry while a level's own rules run (with the slack of its
// vector), and per sparse stencil its vector and heap block.
constexpr double kRowBytes = sizeof(int) + sizeof(double);
constexpr double kFloatBytes = sizeof(int) + sizeof(float);
constexpr double kStencilBytes = 1.25 * sizeof(std::pair<int, double>);
constexpr double kPerStencil = sizeof(std::vector<std::pair<int, double>>) + 16;

// What the levels of a build need: their topology, the peak of composing them, and the
// entries and stencils they leave in the table.
struct LevelsEstimate {
    double topologyBytes, tableEntries, stencils, peak;
};

// Level by level: the child topology, running the rules, and composing.
LevelsEstimate EstimateLevels(const stencils::Scheme& scheme, const topology::QuadTopology& level0,
                              const StencilTableFactory::Options& o) {
    const double n = scheme.GetArity(0), m = scheme.GetArity(1);
    Counts c = CountLevel0(level0);
    const bool cascade = o.generateIntermediateLevels && !o.factorizeIntermediateLevels;
    // A level's own stencils (over the level before it) have the shape of level 1's
    // factorized stencils.
    const double levelSize = scheme.GetFactorizedStencilSize(1);
    // Topology: level 0's, which the refiner holds throughout, and every child level's.
    LevelsEstimate estimate{TopologyBytes(c), 0, 0, 0};
    double previous = 0;
    for (int level = 1; level <= o.maxLevel; ++level) {
        const Counts next = CountChild(c, n, m);
        estimate.topologyBytes += TopologyBytes(next);
        const double own = next.vertices * levelSize;
        const double entries =
            cascade || level == 1 ? own : next.vertices * scheme.GetFactorizedStencilSize(level);
        // Held through the level: the table's earlier levels and the previous level's rows.
        const double held = estimate.tableEntries * kRowBytes + previous * kRowBytes;
        // Running the rules: parent identity stencils, child sparse stencils, then their
        // rows, all at once.
        const double rules = c.vertices * (kPerStencil + kStencilBytes) +
                             next.vertices * kPerStencil + own * (kStencilBytes + kRowBytes);
        // Composing: this level's own rows and its rows over the control vertices (straight
        // in float for the last level of a direct build).
        const double outBytes = (IsDirect(o) && level == o.maxLevel) ? kFloatBytes : kRowBytes;
        const double compose = level == 1 && !cascade ? 0 : own * kRowBytes + entries * outBytes;
        estimate.peak = std::max(estimate.peak, held + std::max(rules, compose));
        if (level == o.maxLevel || o.generateIntermediateLevels) {
            estimate.tableEntries += entries;
            estimate.stencils += next.vertices;
        }
        previous = entries;
        c = next;
    }
    return estimate;
}

// At the end: the assembled rows (kept as the double table, if asked) and the float table;
// a direct build holds only the float table.
double EstimateTables(const LevelsEstimate& levels, const topology::QuadTopology& level0,
                      const StencilTableFactory::Options& o) {
    double tableEntries = levels.tableEntries, stencils = levels.stencils;
    if (o.generateControlVerts) {
        tableEntries += level0.GetNumVertices();
        stencils += level0.GetNumVertices();
    }
    // The double table copies the indices, sizes and offsets.
    return tableEntries * (IsDirect(o) ? kFloatBytes : kRowBytes + kFloatBytes) +
           stencils * 4 * sizeof(int) +
           (o.generateDoubleTable ? (tableEntries + 2 * stencils) * sizeof(int) : 0);
}

} // namespace

std::string FormatBytes(std::uint64_t bytes) {
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
    double value = static_cast<double>(bytes);
    int unit = 0;
    while (value >= 1024 && unit < 5) {
        value /= 1024;
        ++unit;
    }
    char text[32];
    std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", value, units[unit]);
    return text;
}

std::uint64_t StencilTableFactory::EstimateMemory(const Refiner& refiner, const Options& o) {
    const stencils::Scheme& scheme = refiner.GetScheme();
    const topology::QuadTopology& level0 = internal::RefinerAccess::GetLevel(refiner, 0);
    const LevelsEstimate levels = EstimateLevels(scheme, level0, o);
    const double tables = EstimateTables(levels, level0, o);
    // Saturates: deep levels overflow every count (a double reaches infinity, and a cast of
    // a double past 2^64 to an integer is undefined).
    return internal::SaturateBytes(levels.topologyBytes + std::max(levels.peak, tables));
}

void StencilTableFactory::CheckMemory(const Refiner& refiner, const Options& o) {
    internal::CheckLevelLimit(refiner.GetScheme(), o.maxLevel);
    internal::CheckEstimate(refiner.GetScheme(), internal::RefinerAccess::GetLevel(refiner, 0),
                            o.maxLevel, EstimateMemory(refiner, o), o.memoryLimit);
}

} // namespace far
} // namespace isubd
