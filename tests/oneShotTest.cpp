// One-shot refinement (far::RefineOneShot, the default of `isubd refine`) against the
// factorized stencil table of the same last level, on every scheme: the two paths run the
// same rules, the table composes them first.

#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/far/oneShotRefinement.h"
#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/shapes.h"
#include "isubd/mask/lagrangeMask.h"
#include "isubd/stencils/kobbelt.h"
#include "isubd/stencils/lagrangeFourPoint.h"
#include "isubd/stencils/lagrangeGrid.h"

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

using isubd::far::internal::RefinerAccess;

using isubd::far::OneShotOptions;
using isubd::far::Refiner;
using isubd::io::PolygonMesh;
using isubd::stencils::Point3d;
using isubd::test::Apply;
using isubd::test::Asset;
using isubd::test::BuildTables;
using isubd::test::LastLevel;

namespace {

struct Case {
    std::string what;
    std::shared_ptr<isubd::stencils::Scheme> scheme;
    PolygonMesh mesh;
    int levels;
};

std::vector<Case> Cases() {
    using isubd::stencils::EndMode;
    using isubd::stencils::LagrangeGrid;
    const isubd::mask::LagrangeMask six(2, 6), ternary(3, 4);
    return {
        {"binary 4-point, open grid", std::make_shared<LagrangeGrid>(2, 2, 4, 4),
         isubd::io::CreateGrid(6, 5), 3},
        {"ternary 4-point, open grid", std::make_shared<LagrangeGrid>(3, 3, 4, 4),
         isubd::io::ReadMesh(Asset("grid-open.obj")), 2},
        {"2 x 3, 6 x 4 points, torus, polynomial ends",
         std::make_shared<LagrangeGrid>(six, ternary, EndMode::Polynomial),
         isubd::io::CreateTorus(8, 6), 2},
        {"kobbelt, irregular closed mesh", std::make_shared<isubd::stencils::Kobbelt>(1.0),
         isubd::io::ReadMesh(Asset("closed-valences.obj")), 3},
        {"kobbelt, mixed polygons (split)", std::make_shared<isubd::stencils::Kobbelt>(1.5),
         isubd::io::ReadMesh(Asset("prism-mixed.obj")), 2},
        {"kobbelt, creases and boundaries", std::make_shared<isubd::stencils::Kobbelt>(1.0),
         isubd::io::ReadMesh(Asset("creased-grid.obj")), 3},
        // The last level's faces come after its positions (deferred): holes, twins and
        // semi-sharp tags pass to them as to a table's level.
        {"kobbelt, a hole", std::make_shared<isubd::stencils::Kobbelt>(1.0),
         isubd::io::ReadMesh(Asset("hole.obj")), 2},
        {"kobbelt, non-manifold fin (twins)", std::make_shared<isubd::stencils::Kobbelt>(1.0),
         isubd::io::ReadMesh(Asset("fin.obj")), 2},
        {"kobbelt, semi-sharp creases", std::make_shared<isubd::stencils::Kobbelt>(1.0),
         isubd::io::ReadMesh(Asset("semisharp-cubes.obj")), 2},
        {"ternary 4-point, irregular closed mesh",
         std::make_shared<isubd::stencils::LagrangeFourPoint>(ternary, ternary),
         isubd::io::ReadMesh(Asset("closed-valences.obj")), 2},
        // Unequal arities keep the refinement's offsets in arrays (equal ones compute them).
        {"2 x 3 4-point, torus off the tensor path",
         std::make_shared<isubd::stencils::LagrangeFourPoint>(isubd::mask::LagrangeMask(2, 4),
                                                              ternary),
         isubd::io::CreateTorus(6, 4), 2},
    };
}

} // namespace

TEST(OneShot, EqualsTheFactorizedTableOnEveryScheme) {
    for (const Case& c : Cases()) {
        auto tabled = Refiner::Create(*c.scheme, c.mesh.topology);
        const auto tables = BuildTables(*tabled, LastLevel(c.levels));
        const std::vector<Point3d> expected = Apply(*tables.tableDouble, c.mesh.points);

        auto direct = Refiner::Create(*c.scheme, c.mesh.topology);
        OneShotOptions options;
        options.maxLevel = c.levels;
        int progress = 0;
        options.progress = [&progress](int level, int maxLevel) {
            EXPECT_EQ(level, ++progress);
            EXPECT_GE(maxLevel, level);
        };
        const std::vector<Point3d> points =
            isubd::far::RefineOneShot(*direct, c.mesh.points, options);
        EXPECT_EQ(progress, c.levels) << c.what;
        ASSERT_EQ(points.size(), expected.size()) << c.what;
        double worst = 0;
        for (std::size_t v = 0; v < points.size(); ++v) {
            for (int i = 0; i < 3; ++i) {
                worst = std::max(worst, std::abs(points[v][i] - expected[v][i]));
            }
        }
        // Composition reorders the sums: differences of rounding only.
        EXPECT_LT(worst, 1e-12) << c.what;
        // The faces the output needs are there, numbered as the table's.
        EXPECT_EQ(RefinerAccess::GetLevel(*direct, c.levels).GetFaceVertexIndices(),
                  RefinerAccess::GetLevel(*tabled, c.levels).GetFaceVertexIndices())
            << c.what;
        // And the levels below were released.
        for (int level = 0; level < c.levels; ++level) {
            EXPECT_EQ(RefinerAccess::GetLevel(*direct, level).GetNumFaces(), 0)
                << c.what << " level " << level;
        }
        // The emitted meshes (holes left out, twins once) are the same.
        const auto directMesh = RefinerAccess::TakeLastLevelMesh(*direct);
        const auto tabledMesh = RefinerAccess::TakeLastLevelMesh(*tabled);
        EXPECT_EQ(directMesh.vertices, tabledMesh.vertices) << c.what;
        EXPECT_EQ(directMesh.faceVertices, tabledMesh.faceVertices) << c.what;
    }
}

// The refiner's steps under RefineOneShot, for a loop of one's own: a deferred last level
// has its vertex count only, until FinishLastLevel builds the faces Far's minimal last
// level would have and frees the level before it.
TEST(OneShot, DeferredLastLevelGetsItsFacesWhenFinished) {
    const isubd::stencils::Kobbelt kobbelt(1.0);
    const PolygonMesh mesh = isubd::io::ReadMesh(Asset("closed-valences.obj"));
    auto expected = Refiner::Create(kobbelt, mesh.topology);
    expected->RefineUniform(2);
    auto refiner = Refiner::Create(kobbelt, mesh.topology);
    EXPECT_THROW(RefinerAccess::FinishLastLevel(*refiner), std::out_of_range);
    RefinerAccess::RefineUniformDeferringLastFaces(*refiner, 2);
    EXPECT_THROW(RefinerAccess::RefineUniformDeferringLastFaces(*refiner, 2), std::logic_error);
    EXPECT_EQ(RefinerAccess::GetLevel(*refiner, 2).GetNumVertices(),
              RefinerAccess::GetLevel(*expected, 2).GetNumVertices());
    EXPECT_EQ(RefinerAccess::GetLevel(*refiner, 2).GetNumFaces(), 0);
    EXPECT_GT(RefinerAccess::GetLevel(*refiner, 1).GetNumFaces(), 0);
    RefinerAccess::FinishLastLevel(*refiner);
    EXPECT_EQ(RefinerAccess::GetLevel(*refiner, 1).GetNumFaces(), 0);
    EXPECT_EQ(RefinerAccess::GetLevel(*refiner, 2).GetFaceVertexIndices(),
              RefinerAccess::GetLevel(*expected, 2).GetFaceVertexIndices());
    // 66 quads, four times per level.
    EXPECT_EQ(RefinerAccess::GetLevel(*refiner, 2).GetNumFaces(), 66 * 16);
}

TEST(OneShot, RefusesBeforeAnyWork) {
    const isubd::stencils::Kobbelt kobbelt(1.0);
    const PolygonMesh grid = isubd::io::CreateGrid(64, 64);
    auto refiner = Refiner::Create(kobbelt, grid.topology);
    OneShotOptions options;
    options.maxLevel = 6;
    options.memoryLimit = 1 << 20;
    EXPECT_THROW(isubd::far::RefineOneShot(*refiner, grid.points, options), std::length_error);
    options.maxLevel = 16;
    options.memoryLimit = UINT64_MAX;
    EXPECT_THROW(isubd::far::RefineOneShot(*refiner, grid.points, options), std::length_error);
    EXPECT_EQ(refiner->GetMaxLevel(), 0);
    const std::vector<Point3d> tooFew(3);
    options.maxLevel = 1;
    EXPECT_THROW(isubd::far::RefineOneShot(*refiner, tooFew, options), std::invalid_argument);
    // The estimate grows with the levels, and stays below the table's.
    std::uint64_t previous = 0;
    for (int level = 1; level <= 5; ++level) {
        const std::uint64_t estimate = isubd::far::EstimateOneShotMemory(*refiner, level);
        EXPECT_GT(estimate, previous);
        EXPECT_LT(estimate,
                  isubd::far::StencilTableFactory::EstimateMemory(*refiner, LastLevel(level)));
        previous = estimate;
    }
}

// OpenMP splits the rules, the topology and the stencil composition; the results must not
// depend on how: one thread and two give the same bits (positions, tables, limit tangents).
TEST(OneShot, ResultsDoNotDependOnTheThreadCount) {
    std::vector<Case> cases = Cases();
    cases.push_back({"kobbelt, 1k irregular quads", std::make_shared<isubd::stencils::Kobbelt>(1.0),
                     isubd::io::ReadMesh(Asset("closed-valences-1k.obj")), 3});
    const int defaultThreads = omp_get_max_threads();
    for (const Case& c : cases) {
        std::vector<Point3d> points[2];
        std::vector<float> weights[2];
        std::vector<Point3d> du[2];
        for (int threads = 1; threads <= 2; ++threads) {
            omp_set_num_threads(threads);
            auto refiner = Refiner::Create(*c.scheme, c.mesh.topology);
            OneShotOptions o;
            o.maxLevel = c.levels;
            o.fullTopologyInLastLevel = true;
            points[threads - 1] = isubd::far::RefineOneShot(*refiner, c.mesh.points, o);
            std::vector<Point3d> dv;
            isubd::far::EvaluateLimitTangents(*refiner, points[threads - 1], {}, du[threads - 1],
                                              dv);
            auto tableRefiner = Refiner::Create(*c.scheme, c.mesh.topology);
            weights[threads - 1] =
                BuildTables(*tableRefiner, LastLevel(c.levels)).table->GetWeights();
        }
        omp_set_num_threads(defaultThreads);
        ASSERT_EQ(points[0].size(), points[1].size()) << c.what;
        for (std::size_t i = 0; i < points[0].size(); ++i) {
            for (int k = 0; k < 3; ++k) {
                ASSERT_EQ(points[0][i][k], points[1][i][k]) << c.what << " vertex " << i;
                ASSERT_EQ(du[0][i][k], du[1][i][k]) << c.what << " vertex " << i;
            }
        }
        EXPECT_EQ(weights[0], weights[1]) << c.what;
    }
}
