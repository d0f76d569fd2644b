#include "isubd/far/stencilTableFactory.h"

#include "isubd/far/sparseStencil.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace isubd {
namespace far {

namespace {

using Stencil = internal::SparseStencil<double>;

// Appends stencils to the flat arrays of a table, sources shifted by `sourceBase`.
struct TableData {
    std::vector<int> offsets, sizes, sources;
    std::vector<double> weights;

    void Append(const std::vector<Stencil>& stencils, int sourceBase, double tolerance) {
        for (Stencil s : stencils) {
            if (tolerance > 0) {
                s.DropBelow(tolerance);
            }
            offsets.push_back(static_cast<int>(sources.size()));
            sizes.push_back(static_cast<int>(s.GetEntries().size()));
            for (const auto& e : s.GetEntries()) {
                sources.push_back(e.first + sourceBase);
                weights.push_back(e.second);
            }
        }
    }

    void AppendIdentity(int count) {
        for (int i = 0; i < count; ++i) {
            offsets.push_back(static_cast<int>(sources.size()));
            sizes.push_back(1);
            sources.push_back(i);
            weights.push_back(1.0);
        }
    }
};

std::vector<Stencil> Identity(int count) {
    std::vector<Stencil> s(count);
    for (int i = 0; i < count; ++i) {
        s[i] = Stencil::Control(i);
    }
    return s;
}

// Counts of vertices, faces and edges of each direction class, level by level.
struct Counts {
    double vertices, faces, edges[2];
};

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

std::uint64_t StencilTableFactory::EstimateMemory(const stencils::Scheme& scheme,
                                                  const topology::QuadTopology& level0,
                                                  const Options& o) {
    const double n = scheme.GetArity(0), m = scheme.GetArity(1);
    Counts c{static_cast<double>(level0.GetNumVertices()),
             static_cast<double>(level0.GetNumFaces()),
             {0, 0}};
    for (int e = 0; e < level0.GetNumEdges(); ++e) {
        c.edges[level0.GetEdgeDirection(e)] += 1;
    }
    const double factorized = scheme.GetFactorizedReach(0) * scheme.GetFactorizedReach(1);
    const double perLevel = scheme.GetMaxLevelStencilSize();
    double topologyBytes = c.faces * 4 * 2 * sizeof(int) * 2 + c.vertices * 16;
    double entries = 0, stencils = 0, compose = 0;
    for (int level = 1; level <= o.maxLevel; ++level) {
        Counts next;
        next.vertices =
            c.vertices + c.faces * (n - 1) * (m - 1) + c.edges[0] * (n - 1) + c.edges[1] * (m - 1);
        next.faces = c.faces * n * m;
        next.edges[0] = c.edges[0] * n + c.faces * n * (m - 1);
        next.edges[1] = c.edges[1] * m + c.faces * m * (n - 1);
        c = next;
        // Faces: vertices, edges, adjacency, one-rings; the refinement's vertex homes.
        topologyBytes += c.faces * 4 * sizeof(int) * 5 + c.vertices * sizeof(int) * 6;
        const double size = (o.generateIntermediateLevels && !o.factorizeIntermediateLevels)
                                ? perLevel
                                : factorized;
        const double levelEntries = c.vertices * size;
        if (level == o.maxLevel || o.generateIntermediateLevels) {
            entries += levelEntries;
            stencils += c.vertices;
        }
        // Composition holds this level's and the previous level's sparse stencils.
        compose = std::max(compose, levelEntries * 2.0 * sizeof(std::pair<int, double>) +
                                        c.vertices * 2 * sizeof(Stencil));
    }
    if (o.generateControlVerts) {
        entries += level0.GetNumVertices();
        stencils += level0.GetNumVertices();
    }
    // Flat arrays in double while assembling, then the float and the double table.
    const double tables = entries * (sizeof(int) + sizeof(double)) * 2 +
                          entries * (sizeof(int) + sizeof(float)) + stencils * 2 * sizeof(int) * 3;
    return static_cast<std::uint64_t>(topologyBytes + compose + tables);
}

void StencilTableFactory::CheckMemory(const stencils::Scheme& scheme,
                                      const topology::QuadTopology& level0, const Options& o) {
    const std::uint64_t estimate = EstimateMemory(scheme, level0, o);
    if (estimate > o.memoryLimit) {
        throw std::length_error(std::to_string(o.maxLevel) + " level(s) of " + scheme.GetName() +
                                " on " + std::to_string(level0.GetNumFaces()) +
                                " faces would need about " + FormatBytes(estimate) +
                                ", over the memory limit of " + FormatBytes(o.memoryLimit));
    }
}

StencilTableFactory::Result StencilTableFactory::Create(Refiner& refiner, const Options& o) {
    if (o.maxLevel < 1) {
        throw std::invalid_argument("maxLevel must be at least 1");
    }
    CheckMemory(refiner.GetScheme(), refiner.GetLevel(0), o);
    refiner.RefineUniform(o.maxLevel);

    const int numControl = refiner.GetLevel(0).GetNumVertices();
    const bool cascade = o.generateIntermediateLevels && !o.factorizeIntermediateLevels;
    StencilLayout layout;
    layout.numControlVertices = numControl;
    layout.controlVertexStencils = o.generateControlVerts;
    layout.factorized = !cascade;
    layout.firstLevel = o.generateIntermediateLevels ? 1 : o.maxLevel;
    layout.lastLevel = o.maxLevel;

    TableData data;
    if (o.generateControlVerts) {
        data.AppendIdentity(numControl);
    }
    std::vector<Stencil> previous = Identity(numControl), current;
    int levelBase = 0; // index of the previous level's first vertex in the cascaded buffer
    for (int level = 1; level <= o.maxLevel; ++level) {
        const int count = refiner.GetLevel(level).GetNumVertices();
        current.assign(count, Stencil());
        if (cascade && level > 1) {
            previous = Identity(refiner.GetLevel(level - 1).GetNumVertices());
        }
        refiner.Interpolate(level, previous.data(), current.data());
        if (level == o.maxLevel || o.generateIntermediateLevels) {
            layout.levelBegin.push_back(static_cast<int>(data.sizes.size()));
            data.Append(current, cascade ? levelBase : 0, o.weightTolerance);
        }
        if (cascade) {
            levelBase += refiner.GetLevel(level - 1).GetNumVertices();
        }
        previous.swap(current);
    }
    layout.levelBegin.push_back(static_cast<int>(data.sizes.size()));

    std::vector<float> weightsFloat(data.weights.begin(), data.weights.end());
    Result result;
    result.table = std::make_unique<StencilTable>(numControl, data.offsets, data.sizes,
                                                  data.sources, weightsFloat, layout);
    result.tableDouble = std::make_unique<StencilTableDouble>(numControl, data.offsets, data.sizes,
                                                              data.sources, data.weights, layout);
    return result;
}

} // namespace far
} // namespace isubd
