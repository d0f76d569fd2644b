// The tensor-product lagrange scheme as stencil tables: against the direct refinement,
// across OpenSubdiv's evaluators, and against independent facts (interpolation, affine
// invariance, polynomial reproduction, the paper's (3.10) and corrected (3.19)).

#include "isubd/stencils/lagrangeGrid.h"
#include "isubd/far/refiner.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/polygonMesh.h"
#include "isubd/io/shapes.h"
#include "isubd/mask/lagrangeMask.h"
#include "isubd/osd/evaluator.h"

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <tuple>

using isubd::far::Refiner;
using isubd::far::StencilTableFactory;
using isubd::io::PolygonMesh;
using isubd::mask::LagrangeMask;
using isubd::osd::EvaluatorKind;
using isubd::stencils::EndMode;
using isubd::stencils::LagrangeGrid;
using isubd::stencils::Point3d;
using isubd::test::Apply;
using isubd::test::BuildTables;
using isubd::test::Flatten;
using isubd::test::LastLevel;
using isubd::test::RefineDirect;

namespace {

double Extent(const std::vector<Point3d>& p) {
    double e = 0;
    for (const Point3d& q : p) {
        for (int i = 0; i < 3; ++i) {
            e = std::max(e, std::abs(q[i]));
        }
    }
    return e;
}

// n, m, 2N+4, 2M+4.
using Params = std::tuple<int, int, int, int>;

class LagrangeGridAllSchemes : public ::testing::TestWithParam<Params> {};

} // namespace

TEST_P(LagrangeGridAllSchemes, TablesMatchDirectRefinementOnEveryEvaluator) {
    const auto [n, m, p, q] = GetParam();
    for (EndMode ends : {EndMode::Paper, EndMode::Polynomial}) {
        LagrangeGrid scheme(LagrangeMask(n, p), LagrangeMask(m, q), ends);
        // Open 4 x 3 grid (enough points for every end mode here) and a closed 5 x 4 torus.
        for (const PolygonMesh& mesh :
             {isubd::io::CreateGrid(4, 3), isubd::io::CreateTorus(5, 4)}) {
            const int maxLevels = (n * m >= 12) ? 2 : 3; // keep the largest cases small
            for (int levels = 1; levels <= maxLevels; ++levels) {
                Refiner refiner(scheme, isubd::topology::ToQuadTopology(mesh.topology, "test"));
                auto tables = BuildTables(refiner, LastLevel(levels));
                const auto& table = *tables.table;
                const std::vector<Point3d> direct = RefineDirect(refiner, mesh.points, levels);
                ASSERT_EQ(table.GetNumStencils(), static_cast<int>(direct.size()));
                const double tol = 1e-6 * Extent(mesh.points);
                const std::vector<float> control = Flatten(mesh.points);
                const std::vector<float> cpu =
                    isubd::osd::EvaluateStencils(table, EvaluatorKind::OsdCpu, control);
                const std::vector<float> omp =
                    isubd::osd::EvaluateStencils(table, EvaluatorKind::OsdOmp, control);
                const std::vector<float> far =
                    isubd::osd::EvaluateStencils(table, EvaluatorKind::FarUpdateValues, control);
                for (std::size_t i = 0; i < direct.size(); ++i) {
                    for (int c = 0; c < 3; ++c) {
                        ASSERT_NEAR(cpu[3 * i + c], direct[i][c], tol)
                            << scheme.GetName() << " levels " << levels << " vertex " << i;
                        ASSERT_NEAR(omp[3 * i + c], cpu[3 * i + c], 1e-6 * tol);
                        ASSERT_NEAR(far[3 * i + c], cpu[3 * i + c], 1e-6 * tol);
                    }
                }
                // Rows sum to 1 (double table exactly enough); control points are kept.
                const auto& exact = *tables.tableDouble;
                for (int s = 0; s < exact.GetNumStencils(); ++s) {
                    double sum = 0;
                    const int offset = exact.GetOffsets()[s];
                    for (int k = 0; k < exact.GetSizes()[s]; ++k) {
                        sum += exact.GetWeights()[offset + k];
                    }
                    ASSERT_NEAR(sum, 1.0, 1e-12) << "stencil " << s;
                }
                for (std::size_t v = 0; v < mesh.points.size(); ++v) {
                    ASSERT_EQ(exact.GetSizes()[v], 1); // vertex children come first in Far order
                    ASSERT_EQ(exact.GetControlIndices()[exact.GetOffsets()[v]], int(v));
                    ASSERT_EQ(exact.GetWeights()[exact.GetOffsets()[v]], 1.0);
                }
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Arities, LagrangeGridAllSchemes,
                         ::testing::Combine(::testing::Values(2, 3, 4), ::testing::Values(2, 3, 4),
                                            ::testing::Values(4, 6), ::testing::Values(4, 6)),
                         [](const ::testing::TestParamInfo<Params>& info) {
                             return std::to_string(std::get<0>(info.param)) + "x" +
                                    std::to_string(std::get<1>(info.param)) + "ary_" +
                                    std::to_string(std::get<2>(info.param)) + "x" +
                                    std::to_string(std::get<3>(info.param)) + "pt";
                         });

namespace {

// z = P(x, y) on a planar grid; x, y are reproduced exactly everywhere (linear), so the
// refined x, y give each vertex's parameters.
double Polynomial(double x, double y, int degree) {
    double z = 0;
    for (int a = 0; a <= degree; ++a) {
        for (int b = 0; b <= degree; ++b) {
            z += std::pow(0.3 * x - 1.1, a) * std::pow(0.25 * y - 0.7, b) / (1 + a + 2 * b);
        }
    }
    return z;
}

void ExpectReproduction(int n, int points, int degree) {
    LagrangeGrid scheme(LagrangeMask(n, points), LagrangeMask(n, points), EndMode::Paper);
    // Wide enough that a band of points lies farther from the boundary than the support.
    const int size = 2 * static_cast<int>(std::ceil(scheme.GetFactorizedReach(0) / 2)) + 6;
    PolygonMesh mesh = isubd::io::CreateGrid(size, size);
    for (Point3d& p : mesh.points) {
        p[2] = Polynomial(p[0], p[1], degree);
    }
    Refiner refiner(scheme, isubd::topology::ToQuadTopology(mesh.topology, "test"));
    const int levels = 2;
    auto tables = BuildTables(refiner, LastLevel(levels));
    // Evaluate in double through Far's UpdateValues on the double table.
    const std::vector<Point3d> out = Apply(*tables.tableDouble, mesh.points);
    const double reach = scheme.GetFactorizedReach(0) / 2; // support radius, coarse units
    int checked = 0;
    for (const Point3d& p : out) {
        const double d = std::min({p[0], p[1], size - p[0], size - p[1]});
        if (d > reach) {
            EXPECT_NEAR(p[2], Polynomial(p[0], p[1], degree), 1e-10) << p[0] << ", " << p[1];
            ++checked;
        }
    }
    EXPECT_GT(checked, 100);
}

std::vector<std::vector<double>> Outer(const std::vector<double>& u, const std::vector<double>& v) {
    std::vector<std::vector<double>> w(v.size(), std::vector<double>(u.size()));
    for (std::size_t r = 0; r < v.size(); ++r) {
        for (std::size_t c = 0; c < u.size(); ++c) {
            w[r][c] = u[c] * v[r];
        }
    }
    return w;
}

// The stencil of the child vertex `child` on a closed nu x nv torus, as a dense grid
// around coarse vertex (i0, j0): weight[r][c] of vertex ((i0 - 1 + c) mod nu, (j0 - 1 + r)).
std::vector<std::vector<double>> TorusStencil(const isubd::far::StencilTableDouble& t, int child,
                                              int nu, int nv, int i0, int j0) {
    std::vector<std::vector<double>> w(4, std::vector<double>(4, 0.0));
    const int offset = t.GetOffsets()[child];
    for (int k = 0; k < t.GetSizes()[child]; ++k) {
        const int v = t.GetControlIndices()[offset + k];
        const int di = ((v % nu) - (i0 - 1) + nu) % nu, dj = ((v / nu) - (j0 - 1) + nv) % nv;
        EXPECT_LT(di, 4);
        EXPECT_LT(dj, 4);
        if (di < 4 && dj < 4) {
            w[dj][di] += t.GetWeights()[offset + k];
        }
    }
    return w;
}

void ExpectGridNear(const std::vector<std::vector<double>>& a,
                    const std::vector<std::vector<double>>& b) {
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            EXPECT_NEAR(a[r][c], b[r][c], 1e-15) << r << ", " << c;
        }
    }
}

} // namespace

TEST(LagrangeGrid, FourPointSchemesReproduceBicubics) {
    ExpectReproduction(2, 4, 3);
    ExpectReproduction(3, 4, 3);
}

TEST(LagrangeGrid, SixPointSchemesReproduceDegreeFive) {
    ExpectReproduction(2, 6, 5);
    ExpectReproduction(3, 6, 5);
}

TEST(LagrangeGrid, BinaryFourPointOnATorusIsThePapers3_10) {
    const int nu = 6, nv = 5;
    LagrangeGrid scheme(LagrangeMask(2, 4), LagrangeMask(2, 4), EndMode::Paper);
    Refiner refiner(scheme,
                    isubd::topology::ToQuadTopology(isubd::io::CreateTorus(nu, nv).topology, "t"));
    auto tables = BuildTables(refiner, LastLevel(1));
    const std::vector<double> u = {-1 / 16.0, 9 / 16.0, 9 / 16.0, -1 / 16.0};
    const int numV = nu * nv;
    for (int f : {0, 7, 29}) {
        const int i = f % nu, j = f / nu;
        // The face point (Far order: one per face after the vertices).
        ExpectGridNear(TorusStencil(*tables.tableDouble, numV + f, nu, nv, i, j), Outer(u, u));
    }
}

TEST(LagrangeGrid, TernaryFourPointOnATorusIsTheCorrected3_19) {
    const int nu = 5, nv = 6;
    LagrangeGrid scheme(LagrangeMask(3, 4), LagrangeMask(3, 4), EndMode::Paper);
    Refiner refiner(scheme,
                    isubd::topology::ToQuadTopology(isubd::io::CreateTorus(nu, nv).topology, "t"));
    auto tables = BuildTables(refiner, LastLevel(1));
    // (3.19) as corrected in math.md: f_{3i+1,3j+1}, rows j-1..j+2, columns i-1..i+2.
    const double f11[4][4] = {{25, -300, -150, 20},
                              {-300, 3600, 1800, -240},
                              {-150, 1800, 900, -120},
                              {20, -240, -120, 16}};
    // f_{3i+2,3j+1} as printed.
    const double f21[4][4] = {{20, -150, -300, 25},
                              {-240, 1800, 3600, -300},
                              {-120, 900, 1800, -150},
                              {16, -120, -240, 20}};
    auto grid = [](const double(*m)[4]) {
        std::vector<std::vector<double>> g(4, std::vector<double>(4));
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) {
                g[r][c] = m[r][c] / 6561.0;
            }
        }
        return g;
    };
    const int numV = nu * nv;
    for (int f : {0, 8, 29}) {
        const int i = f % nu, j = f / nu;
        // Interior children of face f: (a, b) in {1, 2}^2, b outer: (1,1), (2,1), (1,2), (2,2).
        ExpectGridNear(TorusStencil(*tables.tableDouble, numV + 4 * f + 0, nu, nv, i, j),
                       grid(f11));
        ExpectGridNear(TorusStencil(*tables.tableDouble, numV + 4 * f + 1, nu, nv, i, j),
                       grid(f21));
    }
}

TEST(LagrangeGrid, PerLevelTablesAndIntermediateLevelsAgree) {
    LagrangeGrid scheme(LagrangeMask(3, 4), LagrangeMask(2, 6), EndMode::Polynomial);
    const PolygonMesh mesh = isubd::io::CreateGrid(5, 4);
    Refiner refiner(scheme, isubd::topology::ToQuadTopology(mesh.topology, "test"));
    const int levels = 3;
    const std::vector<float> control = Flatten(mesh.points);
    for (bool controlVerts : {false, true}) {
        StencilTableFactory::Options cascade;
        cascade.maxLevel = levels;
        cascade.generateIntermediateLevels = true;
        cascade.factorizeIntermediateLevels = false;
        cascade.generateControlVerts = controlVerts;
        StencilTableFactory::Options factorized = cascade;
        factorized.factorizeIntermediateLevels = true;
        auto a = BuildTables(refiner, cascade);
        auto b = BuildTables(refiner, factorized);
        ASSERT_EQ(a.table->GetNumStencils(), b.table->GetNumStencils());
        EXPECT_LT(a.table->GetNumWeights(), b.table->GetNumWeights());
        // Every level against the direct refinement.
        std::vector<Point3d> expected;
        if (controlVerts) {
            expected = mesh.points;
        }
        for (int level = 1; level <= levels; ++level) {
            std::vector<Point3d> d = RefineDirect(refiner, mesh.points, level);
            expected.insert(expected.end(), d.begin(), d.end());
        }
        for (EvaluatorKind kind :
             {EvaluatorKind::OsdCpu, EvaluatorKind::OsdOmp, EvaluatorKind::FarUpdateValues}) {
            for (const auto* table : {a.table.get(), b.table.get()}) {
                std::vector<float> out = isubd::osd::EvaluateStencils(*table, kind, control);
                ASSERT_EQ(out.size(), 3 * expected.size());
                for (std::size_t i = 0; i < expected.size(); ++i) {
                    for (int c = 0; c < 3; ++c) {
                        ASSERT_NEAR(out[3 * i + c], expected[i][c], 1e-5)
                            << isubd::osd::GetEvaluatorName(kind) << " vertex " << i
                            << (table == a.table.get() ? " per level" : " factorized")
                            << (controlVerts ? " with control vertices" : "");
                    }
                }
            }
        }
    }
}

TEST(LagrangeGrid, DroppedWeightsKeepRowsSummingToOne) {
    LagrangeGrid scheme(LagrangeMask(2, 6), LagrangeMask(2, 6), EndMode::Paper);
    Refiner refiner(scheme,
                    isubd::topology::ToQuadTopology(isubd::io::CreateGrid(6, 6).topology, "t"));
    StencilTableFactory::Options o = LastLevel(3);
    auto all = BuildTables(refiner, o);
    o.weightTolerance = 1e-4;
    auto dropped = BuildTables(refiner, o);
    EXPECT_LT(dropped.tableDouble->GetNumWeights(), all.tableDouble->GetNumWeights() * 0.9);
    const auto& t = *dropped.tableDouble;
    for (int s = 0; s < t.GetNumStencils(); ++s) {
        double sum = 0;
        for (int k = 0; k < t.GetSizes()[s]; ++k) {
            const double w = t.GetWeights()[t.GetOffsets()[s] + k];
            sum += w;
        }
        ASSERT_NEAR(sum, 1.0, 1e-12) << s;
    }
}

TEST(LagrangeGrid, RefusesIrregularMeshesAndTooShortAxes) {
    // 6 points run on regular grids only (4 points on any mesh: LagrangeFourPoint).
    LagrangeGrid scheme(LagrangeMask(2, 6), LagrangeMask(2, 6), EndMode::Paper);
    // A cube: vertex 0 has valence 3 inside.
    try {
        Refiner refiner(scheme, isubd::topology::ToQuadTopology(isubd::test::Cube().topology, "t"));
        ADD_FAILURE() << "cube accepted";
    } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("vertex 0 is irregular (interior, valence 3): " + scheme.GetName() +
                            " needs a regular grid"),
                  std::string::npos)
            << what;
        EXPECT_NE(
            what.find("elsewhere the lagrange schemes run with 4 points, and the kobbelt scheme"),
            std::string::npos)
            << what;
    }
    // The 8-point scheme's polynomial ends need 6 points along an open axis; 4 are given.
    LagrangeGrid wide(LagrangeMask(2, 8), LagrangeMask(2, 8), EndMode::Polynomial);
    Refiner refiner(wide,
                    isubd::topology::ToQuadTopology(isubd::io::CreateGrid(3, 8).topology, "t"));
    try {
        BuildTables(refiner, LastLevel(1));
        ADD_FAILURE() << "a 4-point open axis accepted";
    } catch (const std::invalid_argument& e) {
        // From the rules at level 1, not from an unrefined refiner.
        EXPECT_EQ(refiner.GetMaxLevel(), 1);
        EXPECT_NE(std::string(e.what()).find("an open direction has only 4 points, but the "
                                             "scheme needs at least 6"),
                  std::string::npos)
            << e.what();
    }
}

TEST(LagrangeGrid, MemoryLimitRefusesUpFrontWithTheEstimate) {
    LagrangeGrid scheme(LagrangeMask(2, 4), LagrangeMask(2, 4), EndMode::Paper);
    Refiner refiner(scheme,
                    isubd::topology::ToQuadTopology(isubd::io::CreateGrid(64, 64).topology, "t"));
    StencilTableFactory::Options o = LastLevel(9);
    o.memoryLimit = std::uint64_t(4) << 30;
    try {
        BuildTables(refiner, o);
        ADD_FAILURE() << "not refused";
    } catch (const std::length_error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("would need about"), std::string::npos) << what;
        EXPECT_NE(what.find("4.0 GiB"), std::string::npos) << what;
    }
    EXPECT_EQ(refiner.GetMaxLevel(), 0); // refused before refining anything
    // As Far's factory, Create builds the levels the refiner holds: none here.
    EXPECT_THROW(StencilTableFactory::Create(refiner, LastLevel(3)), std::invalid_argument);
    // The estimate bounds what a real build holds: at level 3 the table is well inside it.
    o = LastLevel(3);
    auto tables = BuildTables(refiner, o);
    const std::uint64_t estimate = StencilTableFactory::EstimateMemory(refiner, o);
    EXPECT_GT(estimate, tables.table->GetNumBytes() + tables.tableDouble->GetNumBytes());
}
