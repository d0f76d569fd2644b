// isubd's evaluator against Osd::CpuEvaluator, on isubd's tables and on OpenSubdiv's own
// Catmull-Clark table: every length, stride, offset, range and thread count.

#include "isubd/osd/stencilEvaluator.h"
#include "isubd/far/farTopology.h"
#include "isubd/far/refiner.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/polygonMesh.h"
#include "isubd/io/shapes.h"
#include "isubd/stencils/scheme.h"

#include "testHelpers.h"

#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/osd/cpuEvaluator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <tuple>
#include <vector>

namespace Far = OpenSubdiv::Far;
using OpenSubdiv::Osd::BufferDescriptor;

namespace {

// Tables as Far::StencilTableReal<float>: what OpenSubdiv's factory really creates (its
// Far::StencilTableFactory::Create downcasts that to Far::StencilTable, which UBSan's vptr
// check rejects in OpenSubdiv 3.5), and what isubd's tables are too.
using Table = Far::StencilTableReal<float>;

std::shared_ptr<const Table> IsubdTable(const std::string& scheme, int levels) {
    auto s = isubd::test::CreateScheme(scheme);
    auto refiner = isubd::far::Refiner::Create(*s, isubd::io::CreateGrid(12, 10).topology);
    isubd::far::StencilTableFactory::Options options;
    options.maxLevel = levels;
    options.generateIntermediateLevels = false;
    return std::shared_ptr<const Table>(
        isubd::test::BuildTables(*refiner, options).table.release());
}

std::shared_ptr<const Table> CatmarkTable(int levels) {
    std::unique_ptr<Far::TopologyRefiner> refiner = isubd::far::CreateFarTopologyRefiner(
        isubd::io::CreateGrid(12, 10).topology, OpenSubdiv::Sdc::SCHEME_CATMARK);
    refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));
    Far::StencilTableFactoryReal<float>::Options options;
    options.generateIntermediateLevels = false;
    options.generateOffsets = true;
    return std::shared_ptr<const Table>(
        Far::StencilTableFactoryReal<float>::Create(*refiner, options));
}

} // namespace

TEST(StencilEvaluator, MatchesOsdCpuEvaluator) {
    for (const auto& table :
         {IsubdTable("lagrange", 3), IsubdTable("kobbelt", 2), CatmarkTable(3)}) {
        const int numControl = table->GetNumControlVertices();
        const int numStencils = table->GetNumStencils();
        for (int length : {1, 2, 3, 4, 5}) {
            for (int pad : {0, 2}) {
                const int stride = length + pad, offset = pad;
                std::vector<float> src(static_cast<std::size_t>(numControl) * stride + offset);
                for (std::size_t i = 0; i < src.size(); ++i) {
                    src[i] = static_cast<float>(std::sin(0.1 * i) * 10);
                }
                const BufferDescriptor srcDesc(offset, length, stride);
                // The reference: Osd over the whole table. (Osd's xyzw fast path mishandles
                // a range that does not start at 0 in OpenSubdiv 3.5 and 3.6: it offsets
                // `sizes` twice and reads past the table, so ranges are cut from this.)
                std::vector<float> reference(
                    static_cast<std::size_t>(numStencils) * stride + offset, -1.0f);
                OpenSubdiv::Osd::CpuEvaluator::EvalStencils(
                    src.data(), srcDesc, reference.data(), BufferDescriptor(offset, length, stride),
                    &table->GetSizes()[0], &table->GetOffsets()[0], &table->GetControlIndices()[0],
                    &table->GetWeights()[0], 0, numStencils);
                for (int threads : {1, 2, 3}) {
                    for (auto range : {std::make_pair(0, numStencils),
                                       std::make_pair(numStencils / 3, numStencils - 17)}) {
                        const int count = range.second - range.first;
                        const BufferDescriptor dstDesc(offset, length, stride);
                        std::vector<float> actual(static_cast<std::size_t>(count) * stride + offset,
                                                  -1.0f);
                        ASSERT_TRUE(isubd::osd::StencilEvaluator::EvalStencils(
                            src.data(), srcDesc, actual.data(), dstDesc, &table->GetSizes()[0],
                            &table->GetOffsets()[0], &table->GetControlIndices()[0],
                            &table->GetWeights()[0], range.first, range.second, threads));
                        for (int v = 0; v < count; ++v) {
                            for (int c = 0; c < stride; ++c) {
                                const std::size_t at =
                                    offset + static_cast<std::size_t>(v) * stride + c;
                                // Up to float rounding; padding is left alone.
                                const float expected =
                                    c < length
                                        ? reference[offset +
                                                    static_cast<std::size_t>(range.first + v) *
                                                        stride +
                                                    c]
                                        : -1.0f;
                                ASSERT_NEAR(actual[at], expected, 2e-5 * (1 + std::abs(expected)))
                                    << "length " << length << " stride " << stride << " threads "
                                    << threads << " stencil " << range.first + v;
                            }
                        }
                    }
                }
            }
        }
    }
}

// Texture coordinates (2 floats) are summed in entry order, as the generic path sums any
// length: the first two of 5-float data give the same floats, bit for bit.
TEST(StencilEvaluator, TwoFloatsKeepTheGenericPathsValues) {
    const auto table = IsubdTable("kobbelt", 2);
    const int numControl = table->GetNumControlVertices();
    const int numStencils = table->GetNumStencils();
    std::vector<float> uv(static_cast<std::size_t>(numControl) * 2),
        wide(static_cast<std::size_t>(numControl) * 5);
    for (int v = 0; v < numControl; ++v) {
        for (int c = 0; c < 5; ++c) {
            const float x = static_cast<float>(std::sin(0.37 * v + c) * 3);
            wide[std::size_t(v) * 5 + c] = x;
            if (c < 2) {
                uv[std::size_t(v) * 2 + c] = x;
            }
        }
    }
    std::vector<float> uvOut(static_cast<std::size_t>(numStencils) * 2),
        wideOut(static_cast<std::size_t>(numStencils) * 5);
    for (auto [src, dst, length] :
         {std::make_tuple(&uv, &uvOut, 2), std::make_tuple(&wide, &wideOut, 5)}) {
        ASSERT_TRUE(isubd::osd::StencilEvaluator::EvalStencils(
            src->data(), BufferDescriptor(0, length, length), dst->data(),
            BufferDescriptor(0, length, length), &table->GetSizes()[0], &table->GetOffsets()[0],
            &table->GetControlIndices()[0], &table->GetWeights()[0], 0, numStencils, 1));
    }
    for (int s = 0; s < numStencils; ++s) {
        for (int c = 0; c < 2; ++c) {
            ASSERT_EQ(uvOut[std::size_t(s) * 2 + c], wideOut[std::size_t(s) * 5 + c]) << s;
        }
    }
}

// xyz data is summed in four interleaved sums (entries 0, 1, 2, 3 mod 4; the last n mod 4
// entries into the first), joined as (a + b) + (c + d): whichever kernel the CPU runs (the
// AVX2 one or the scalar one), the floats are these, bit for bit, packed or strided.
TEST(StencilEvaluator, XyzKeepsItsFourSumsOrder) {
    const auto table = IsubdTable("kobbelt", 2);
    const int numControl = table->GetNumControlVertices();
    const int numStencils = table->GetNumStencils();
    for (int stride : {3, 4, 5}) { // the kernels for strides 3 and 4, and any other
        std::vector<float> src(static_cast<std::size_t>(numControl) * stride);
        for (std::size_t i = 0; i < src.size(); ++i) {
            src[i] = static_cast<float>(std::cos(0.21 * double(i)) * 7);
        }
        std::vector<float> out(static_cast<std::size_t>(numStencils) * 3);
        ASSERT_TRUE(isubd::osd::StencilEvaluator::EvalStencils(
            src.data(), BufferDescriptor(0, 3, stride), out.data(), BufferDescriptor(0, 3, 3),
            &table->GetSizes()[0], &table->GetOffsets()[0], &table->GetControlIndices()[0],
            &table->GetWeights()[0], 0, numStencils, 1));
        for (int s = 0; s < numStencils; ++s) {
            const int n = table->GetSizes()[std::size_t(s)];
            const int offset = table->GetOffsets()[std::size_t(s)];
            for (int c = 0; c < 3; ++c) {
                float sums[4] = {0, 0, 0, 0};
                for (int k = 0; k < n; ++k) {
                    const int lane = k < n - n % 4 ? k % 4 : 0;
                    const std::size_t entry = std::size_t(offset) + std::size_t(k);
                    const float w = table->GetWeights()[entry];
                    const float p =
                        src[std::size_t(table->GetControlIndices()[entry]) * std::size_t(stride) +
                            std::size_t(c)];
                    const float product = w * p;
                    sums[lane] = sums[lane] + product;
                }
                ASSERT_EQ(out[std::size_t(s) * 3 + std::size_t(c)],
                          (sums[0] + sums[1]) + (sums[2] + sums[3]))
                    << "stride " << stride << " stencil " << s << " coordinate " << c;
            }
        }
    }
}

TEST(StencilEvaluator, RefusesBadDescriptors) {
    auto table = IsubdTable("lagrange", 1);
    std::vector<float> src(3 * table->GetNumControlVertices()), dst(3 * table->GetNumStencils());
    EXPECT_FALSE(isubd::osd::StencilEvaluator::EvalStencils(
        src.data(), BufferDescriptor(0, 4, 3), dst.data(), BufferDescriptor(0, 4, 3),
        &table->GetSizes()[0], &table->GetOffsets()[0], &table->GetControlIndices()[0],
        &table->GetWeights()[0], 0, table->GetNumStencils()));
    EXPECT_FALSE(isubd::osd::StencilEvaluator::EvalStencils(
        src.data(), BufferDescriptor(0, 3, 3), dst.data(), BufferDescriptor(0, 2, 3),
        &table->GetSizes()[0], &table->GetOffsets()[0], &table->GetControlIndices()[0],
        &table->GetWeights()[0], 0, table->GetNumStencils()));
}
