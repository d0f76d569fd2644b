// A renderer's view of an isubd stencil table: load it with the dependency-free reader and
// apply it to control points with a plain loop. Builds with nothing but the reader header:
//   c++ -std=c++11 -I src/isubd/io examples/applyStencils.cpp -o applyStencils
// Usage: applyStencils TABLE
// It makes up control points (a renderer passes its own) and checks that the refined
// points keep z = 1, as affine invariance requires; the same for the texture coordinates of
// a "uv" channel, if the table has one (v = 1 kept).

#include "stencilReader.h"

#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s TABLE\n", argv[0]);
        return 2;
    }
    isubd_reader::StencilFile table;
    std::string error;
    if (!isubd_reader::ReadStencilFile(argv[1], table, error)) {
        std::fprintf(stderr, "applyStencils: %s\n", error.c_str());
        return 1;
    }
    // Control points: anything with numControlVertices xyz triples.
    std::vector<float> control(3 * table.numControlVertices);
    for (std::uint32_t i = 0; i < table.numControlVertices; ++i) {
        control[3 * i + 0] = static_cast<float>(i);
        control[3 * i + 1] = static_cast<float>(i % 7);
        control[3 * i + 2] = 1.0f;
    }
    std::vector<float> refined(3 * static_cast<std::size_t>(table.numStencils));
    isubd_reader::ApplyStencils(table, control.data(), 3, refined.data());
    // Affine invariance: every stencil sums to 1, so z stays 1.
    double worst = 0;
    for (std::uint32_t s = 0; s < table.numStencils; ++s) {
        const double d = refined[3 * s + 2] - 1.0;
        worst = d * d > worst ? d * d : worst;
    }
    std::printf("applyStencils: %u stencils, %llu weights, %zu faces; max |z - 1| = %.2g\n",
                table.numStencils, static_cast<unsigned long long>(table.numWeights),
                table.faceVertices.size() / 4, worst > 0 ? std::sqrt(worst) : 0.0);
    // Texture coordinates: the channel's table over its own control values, (u, v) pairs;
    // face corner k of face f takes value uv->faceValues[4 * f + k] of the last level.
    const isubd_reader::FVarChannel* uv = table.FindChannel("uv");
    if (uv) {
        std::vector<float> values(2 * uv->numControlVertices);
        for (std::uint32_t i = 0; i < uv->numControlVertices; ++i) {
            values[2 * i + 0] = static_cast<float>(i % 5) / 4.0f;
            values[2 * i + 1] = 1.0f;
        }
        std::vector<float> refinedUv(2 * static_cast<std::size_t>(uv->numStencils));
        isubd_reader::ApplyStencils(*uv, values.data(), 2, refinedUv.data());
        double worstUv = 0;
        for (std::uint32_t s = 0; s < uv->numStencils; ++s) {
            const double d = refinedUv[2 * s + 1] - 1.0;
            worstUv = d * d > worstUv ? d * d : worstUv;
        }
        std::printf("applyStencils: uv channel, %u stencils over %u values; max |v - 1| = %.2g\n",
                    uv->numStencils, uv->numControlVertices,
                    worstUv > 0 ? std::sqrt(worstUv) : 0.0);
        worst = worstUv > worst ? worstUv : worst;
    }
    return worst < 1e-8 ? 0 : 1;
}
