// Kobbelt's scheme against the tests of docs/kobbelt.md section 6 and against independent
// facts: the tensor-product 4-point scheme on regular grids, interpolation, affine
// invariance, reproduction, the behaviour at creases, symmetry, and the spectrum.

#include "isubd/stencils/kobbelt.h"
#include "isubd/analysis/subdivisionMatrix.h"
#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/polygonMesh.h"
#include "isubd/io/shapes.h"
#include "isubd/mask/lagrangeMask.h"
#include "isubd/osd/evaluator.h"
#include "isubd/stencils/bilinear.h"
#include "isubd/stencils/lagrangeGrid.h"

#include "schemeChecks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>

using isubd::far::internal::RefinerAccess;

using isubd::far::Refiner;
using isubd::far::StencilTableFactory;
using isubd::io::PolygonMesh;
using isubd::stencils::Kobbelt;
using isubd::stencils::Point3d;
using isubd::test::Apply;
using isubd::test::Asset;
using isubd::test::BuildTables;
using isubd::test::ExpectSameRows;
using isubd::test::Flatten;
using isubd::test::LastLevel;
using isubd::test::RefineDirect;
using isubd::test::Row;

namespace {

StencilTableFactory::Result Tables(Refiner& refiner, int levels) {
    return BuildTables(refiner, LastLevel(levels));
}

const char* kMeshes[] = {"cube.obj",        "torus.obj",     "closed-valences.obj",
                         "open-star5.obj",  "open-fan3.obj", "creased-grid.obj",
                         "prism-mixed.obj", "grid-open.obj"};

} // namespace

TEST(Kobbelt, TablesMatchDirectRefinementInterpolateAndSumToOne) {
    const Kobbelt scheme(1.0);
    for (const char* name : kMeshes) {
        PolygonMesh mesh = isubd::io::ReadMesh(Asset(name));
        std::unique_ptr<Refiner> refiner = Refiner::Create(scheme, mesh.topology);
        const int levels = 3;
        auto tables = Tables(*refiner, levels);
        const std::vector<Point3d> direct = RefineDirect(*refiner, mesh.points, levels);
        const std::vector<Point3d> viaTable = Apply(*tables.tableDouble, mesh.points);
        ASSERT_EQ(direct.size(), viaTable.size()) << name;
        for (std::size_t i = 0; i < direct.size(); ++i) {
            for (int c = 0; c < 3; ++c) {
                ASSERT_NEAR(direct[i][c], viaTable[i][c], 1e-12) << name << " vertex " << i;
            }
        }
        const auto& t = *tables.tableDouble;
        for (int s = 0; s < t.GetNumStencils(); ++s) {
            double sum = 0;
            for (const auto& e : Row(t, s)) {
                sum += e.second;
            }
            ASSERT_NEAR(sum, 1.0, 1e-12) << name << " stencil " << s;
        }
        // Vertex points are the old vertices at every level: the first control-count
        // stencils are the identity.
        for (std::size_t v = 0; v < mesh.points.size(); ++v) {
            std::map<int, double> row = Row(t, static_cast<int>(v));
            ASSERT_EQ(row.size(), 1u) << name << " vertex " << v;
            EXPECT_EQ(row.begin()->first, static_cast<int>(v));
            EXPECT_NEAR(row.begin()->second, 1.0, 1e-15);
        }
        // Osd's evaluators agree with Far's UpdateValues (float).
        const std::vector<float> control = Flatten(mesh.points);
        auto cpu =
            isubd::osd::EvaluateStencils(*tables.table, isubd::osd::EvaluatorKind::OsdCpu, control);
        auto omp =
            isubd::osd::EvaluateStencils(*tables.table, isubd::osd::EvaluatorKind::OsdOmp, control);
        auto far = isubd::osd::EvaluateStencils(
            *tables.table, isubd::osd::EvaluatorKind::FarUpdateValues, control);
        for (std::size_t i = 0; i < cpu.size(); ++i) {
            ASSERT_NEAR(cpu[i], omp[i], 1e-6) << name;
            ASSERT_NEAR(cpu[i], far[i], 1e-6) << name;
            ASSERT_NEAR(cpu[i], viaTable[i / 3][i % 3], 1e-5) << name;
        }
    }
}

TEST(Kobbelt, EqualsTheTensorProductFourPointSchemeOnRegularGrids) {
    for (double omega : {1.0, 0.5, 2.0}) {
        const Kobbelt kobbelt(omega);
        isubd::mask::LagrangeMask mask(2, 4, {isubd::mask::Rational(-omega / 16)});
        const isubd::stencils::LagrangeGrid lagrange(mask, mask, isubd::stencils::EndMode::Paper);
        for (const PolygonMesh& mesh :
             {isubd::io::CreateTorus(7, 5), isubd::io::CreateGrid(5, 4)}) {
            auto k = Refiner::Create(kobbelt, mesh.topology);
            auto l = Refiner::Create(lagrange, mesh.topology);
            auto kt = Tables(*k, 3), lt = Tables(*l, 3);
            ExpectSameRows(*kt.tableDouble, *lt.tableDouble, 1e-13);
        }
    }
}

TEST(Kobbelt, ReproducesBicubicsInRegularRegions) {
    PolygonMesh mesh = isubd::io::CreateGrid(10, 10);
    auto f = [](double x, double y) {
        return 0.3 * x * x * x - x * x * y + 0.2 * y * y * y * x - 0.7 * x * y + y - 2;
    };
    for (Point3d& p : mesh.points) {
        p[2] = f(p[0], p[1]);
    }
    auto refiner = Refiner::Create(Kobbelt(1.0), mesh.topology);
    auto out = Apply(*Tables(*refiner, 2).tableDouble, mesh.points);
    int checked = 0;
    for (const Point3d& p : out) {
        if (std::min({p[0], p[1], 10 - p[0], 10 - p[1]}) > 3) {
            EXPECT_NEAR(p[2], f(p[0], p[1]), 1e-10);
            ++checked;
        }
    }
    EXPECT_GT(checked, 100);
}

TEST(Kobbelt, CreaseAcrossAGridEqualsTheTwoHalves) {
    // A 6 x 4 grid creased along x = 3 refines as the two 3 x 4 halves do separately.
    PolygonMesh mesh = isubd::io::CreateGrid(6, 4);
    for (int j = 0; j < 4; ++j) {
        mesh.topology.tags.creases.push_back({j * 7 + 3, (j + 1) * 7 + 3, 10.0, 0});
    }
    const Kobbelt scheme(1.0);
    auto whole =
        Apply(*Tables(*Refiner::Create(scheme, mesh.topology), 2).tableDouble, mesh.points);
    // The left and right halves as grids of their own, with the same positions.
    for (int half = 0; half < 2; ++half) {
        PolygonMesh part = isubd::io::CreateGrid(3, 4);
        for (int j = 0; j <= 4; ++j) {
            for (int i = 0; i <= 3; ++i) {
                part.points[j * 4 + i] = mesh.points[j * 7 + i + 3 * half];
            }
        }
        auto refined =
            Apply(*Tables(*Refiner::Create(scheme, part.topology), 2).tableDouble, part.points);
        // Match by the (x, y) of the refined points, which the scheme reproduces exactly.
        for (const Point3d& p : refined) {
            auto it = std::find_if(whole.begin(), whole.end(), [&](const Point3d& q) {
                return std::abs(q[0] - p[0]) < 1e-9 && std::abs(q[1] - p[1]) < 1e-9;
            });
            ASSERT_NE(it, whole.end());
            EXPECT_NEAR((*it)[2], p[2], 1e-12) << p[0] << ", " << p[1];
        }
    }
}

TEST(Kobbelt, CreaseLoopAroundATorusEqualsTheCutTorus) {
    // A torus creased along the ring j = 0 refines as the open cylinder cut there does.
    const int nu = 8, nv = 6;
    PolygonMesh torus = isubd::io::CreateTorus(nu, nv);
    for (int i = 0; i < nu; ++i) {
        torus.topology.tags.creases.push_back({i, (i + 1) % nu, 10.0, 0});
    }
    PolygonMesh cylinder; // rows j = 0 .. nv, row nv a copy of row 0
    for (int j = 0; j <= nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            cylinder.points.push_back(torus.points[(j % nv) * nu + i]);
        }
    }
    cylinder.topology.numVertices = static_cast<int>(cylinder.points.size());
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const int i1 = (i + 1) % nu;
            cylinder.topology.faceSizes.push_back(4);
            cylinder.topology.faceVertices.insert(
                cylinder.topology.faceVertices.end(),
                {j * nu + i, j * nu + i1, (j + 1) * nu + i1, (j + 1) * nu + i});
        }
    }
    const Kobbelt scheme(1.0);
    auto a = Apply(*Tables(*Refiner::Create(scheme, torus.topology), 2).tableDouble, torus.points);
    auto b =
        Apply(*Tables(*Refiner::Create(scheme, cylinder.topology), 2).tableDouble, cylinder.points);
    auto near = [](const Point3d& p, const Point3d& q) {
        return std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) < 1e-12;
    };
    for (const auto* pair : {&a, &b}) {
        const auto& other = pair == &a ? b : a;
        for (const Point3d& p : *pair) {
            ASSERT_TRUE(std::any_of(other.begin(), other.end(),
                                    [&](const Point3d& q) { return near(p, q); }))
                << p[0] << ", " << p[1] << ", " << p[2];
        }
    }
    EXPECT_EQ(b.size(), a.size() + static_cast<std::size_t>(4 * nu)); // the seam, twice
}

TEST(Kobbelt, PointsOnACreaseDependOnlyOnTheCrease) {
    PolygonMesh mesh = isubd::io::ReadMesh(Asset("creased-grid.obj"));
    auto refiner = Refiner::Create(Kobbelt(1.0), mesh.topology);
    auto tables = Tables(*refiner, 3);
    const auto& t = *tables.tableDouble;
    auto out = Apply(t, mesh.points);
    int onCrease = 0;
    for (int s = 0; s < t.GetNumStencils(); ++s) {
        if (std::abs(out[s][0] - 3.0) > 1e-12) {
            continue;
        }
        ++onCrease;
        for (const auto& e : Row(t, s)) {
            EXPECT_NEAR(mesh.points[e.first][0], 3.0, 1e-12) << "stencil " << s;
        }
    }
    EXPECT_EQ(onCrease, 4 * 8 + 1);
}

TEST(Kobbelt, IndependentOfFaceVertexOrderAndMirror) {
    for (const char* name : {"closed-valences.obj", "open-star5.obj", "open-fan3.obj"}) {
        isubd::test::ExpectIndependentOfFaceOrderAndMirror(
            Kobbelt(1.0), isubd::io::ReadMesh(Asset(name)), 2, name);
    }
}

TEST(Kobbelt, FirstRingFacePointsAgreeInBothDirections) {
    // Recompute the two directions of every face around an irregular vertex from the new
    // edge points and check they agree (docs/kobbelt.md section 4), valences 3, 5, 6, 8.
    // The property holds around an isolated irregular vertex: in closed-valences-1k.obj
    // irregular vertices are at least four edges apart.
    const double omega = 1.0, a0 = (8 + omega) / 16, a1 = -omega / 16;
    PolygonMesh mesh = isubd::io::ReadMesh(Asset("closed-valences-1k.obj"));
    for (Point3d& p : mesh.points) {
        p[2] += 0.3 * std::sin(3 * p[0]) * std::cos(2 * p[1]); // generic data
    }
    auto refiner = Refiner::Create(Kobbelt(omega), mesh.topology);
    refiner->RefineUniform(1);
    const auto& t = RefinerAccess::GetLevel(*refiner, 0);
    auto level1 = RefineDirect(*refiner, mesh.points, 1);
    const int firstEdge = RefinerAccess::GetRefinement(*refiner, 1).GetFirstChildVertexFromEdges();
    std::map<int, int> checkedByValence;
    for (int v = 0; v < t.GetNumVertices(); ++v) {
        const int n = t.GetNumVertexFaces(v);
        if (n == 4 || t.IsVertexBoundary(v)) {
            continue;
        }
        for (int i = 0; i < n; ++i) {
            const int f = t.GetVertexFace(v, i);
            const int* fe = t.GetFaceEdges(f);
            auto across = [&](int k) {
                const int g = t.GetFaceNeighbor(f, k);
                return level1[firstEdge + t.GetFaceEdges(g)[(t.GetFaceNeighborEdge(f, k) + 2) & 3]];
            };
            Point3d dir[2];
            for (int d = 0; d < 2; ++d) {
                dir[d].Clear();
                dir[d].AddWithWeight(level1[firstEdge + fe[d]], a0);
                dir[d].AddWithWeight(level1[firstEdge + fe[d + 2]], a0);
                dir[d].AddWithWeight(across(d), a1);
                dir[d].AddWithWeight(across(d + 2), a1);
            }
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(dir[0][c], dir[1][c], 1e-12) << "valence " << n << " face " << f;
                EXPECT_NEAR(level1[RefinerAccess::GetRefinement(*refiner, 1)
                                       .GetFirstChildVertexFromFaces() +
                                   f][c],
                            0.5 * (dir[0][c] + dir[1][c]), 1e-12);
            }
        }
        ++checkedByValence[n];
    }
    for (int n : {3, 5, 6, 8}) {
        EXPECT_GT(checkedByValence[n], 0) << "no vertex of valence " << n;
    }
}

TEST(Kobbelt, NonQuadInputIsSplitOnceAndStillInterpolated) {
    PolygonMesh mesh = isubd::io::ReadMesh(Asset("prism-mixed.obj"));
    auto refiner = Refiner::Create(Kobbelt(1.0), mesh.topology);
    EXPECT_EQ(refiner->GetNumControlVertices(), 20);
    EXPECT_EQ(RefinerAccess::GetLevel(*refiner, 0).GetNumFaces(), 66); // the split is not a level
    auto tables = Tables(*refiner, 2);
    EXPECT_EQ(tables.table->GetNumStencils(),
              RefinerAccess::GetLevel(*refiner, 2).GetNumVertices());
    auto out = Apply(*tables.tableDouble, mesh.points);
    for (int v = 0; v < 20; ++v) {
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(out[v][c], mesh.points[v][c], 1e-15);
        }
    }
    // Cascading tables hold the split as a level 0 of their own.
    StencilTableFactory::Options o;
    o.maxLevel = 2;
    o.factorizeIntermediateLevels = false;
    auto cascade = StencilTableFactory::Create(*refiner, o);
    EXPECT_EQ(cascade.table->GetLayout().firstLevel, 0);
    const std::vector<float> control = Flatten(mesh.points);
    auto levels =
        isubd::osd::EvaluateStencils(*cascade.table, isubd::osd::EvaluatorKind::OsdCpu, control);
    const std::size_t last = levels.size() / 3 - out.size();
    for (std::size_t i = 0; i < out.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            ASSERT_NEAR(levels[3 * (last + i) + c], out[i][c], 1e-5);
        }
    }
}

TEST(Kobbelt, TagsAndTheirErrors) {
    const Kobbelt scheme(1.0);
    PolygonMesh grid = isubd::io::CreateGrid(3, 3);
    grid.topology.tags.creases.push_back({0, 5, 1.0, 7}); // 0 and 5 share no edge
    try {
        Refiner::Create(scheme, grid.topology);
        ADD_FAILURE() << "accepted a crease that is not an edge";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("line 7: t crease names 0 and 5"), std::string::npos)
            << e.what();
    }
    // The same tag with no line (as from a Far::TopologyDescriptor): no line is named.
    grid.topology.tags.creases[0].line = 0;
    try {
        Refiner::Create(scheme, grid.topology);
        ADD_FAILURE() << "accepted a crease that is not an edge";
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), "crease names 0 and 5, which share no edge");
    }
    // A corner on an interior vertex with no sharp edge: a warning, no effect.
    grid.topology.tags = {};
    grid.topology.tags.corners.push_back({5, 1.0, 3});
    std::vector<std::string> warnings;
    Refiner::Create(scheme, grid.topology, &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("has no effect"), std::string::npos);
    // Omega outside the proven range, and above 1.66 with a valence-3 vertex.
    warnings.clear();
    Refiner::Create(Kobbelt(2.0), isubd::io::ReadMesh(Asset("cube.obj")).topology, &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("valence 3"), std::string::npos) << warnings[0];
    warnings.clear();
    Refiner::Create(Kobbelt(3.0), isubd::io::CreateGrid(2, 2).topology, &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("outside (0, 2(sqrt5 - 1))"), std::string::npos);
}

TEST(KobbeltSpectrum, SubdominantEigenvaluesAtValences3To12) {
    // Prints the table of docs/schemes.md.
    std::printf("| valence | lambda_1 = lambda_2 | abs(lambda_3) | C^1 condition |\n");
    std::printf("|---|---|---|---|\n");
    for (int n = 3; n <= 12; ++n) {
        auto spectrum = isubd::analysis::ComputeLocalSpectrum(Kobbelt(1.0), n);
        std::string why;
        const bool ok = spectrum.SatisfiesC1Condition(&why);
        const double lambda1 = spectrum.eigenvalues[1].real();
        const double lambda3 = std::abs(spectrum.eigenvalues[3]);
        std::printf("| %d | %.6f | %.6f | %s |\n", n, lambda1, lambda3, ok ? "holds" : why.c_str());
        EXPECT_TRUE(ok) << "valence " << n << ": " << why;
        if (n == 4) {
            // The regular case: the tensor-product 4-point scheme, lambda = 1/2.
            EXPECT_NEAR(spectrum.eigenvalues[1].real(), 0.5, 1e-12);
        }
    }
    // docs/kobbelt.md: at valence 3 the condition fails for omega > 1.665.
    EXPECT_FALSE(isubd::analysis::ComputeLocalSpectrum(Kobbelt(1.8), 3).SatisfiesC1Condition());
    EXPECT_TRUE(isubd::analysis::ComputeLocalSpectrum(Kobbelt(1.6), 3).SatisfiesC1Condition());
}

// The smallest scheme (stencils/bilinear.h, the example of docs/architecture.md) through the
// one driver: level 1 of the unit cube is its corners, its edges' midpoints and its faces'
// centroids, computed here from the cube alone; level 2 equals Kobbelt's rules at omega = 0
// exactly (dyadic coordinates: no rounding on either side), directly and through a table.
TEST(Bilinear, MidpointsCentroidsAndKobbeltAtOmegaZero) {
    const PolygonMesh cube = isubd::test::Cube();
    const isubd::stencils::Bilinear bilinear;
    auto refiner = Refiner::Create(bilinear, cube.topology);
    refiner->RefineUniform(2);
    std::vector<std::array<double, 3>> expected, got;
    for (const Point3d& p : cube.points) {
        expected.push_back(p.coords);
    }
    const auto& fv = cube.topology.faceVertices;
    std::set<std::pair<int, int>> edges;
    for (int f = 0; f < 6; ++f) {
        std::array<double, 3> centroid{};
        for (int k = 0; k < 4; ++k) {
            const std::size_t at = 4 * std::size_t(f);
            const int a = fv[at + std::size_t(k)], b = fv[at + std::size_t((k + 1) % 4)];
            for (int i = 0; i < 3; ++i) {
                centroid[std::size_t(i)] += cube.points[std::size_t(a)][i] / 4;
            }
            if (edges.insert({std::min(a, b), std::max(a, b)}).second) {
                std::array<double, 3> mid{};
                for (int i = 0; i < 3; ++i) {
                    mid[std::size_t(i)] =
                        (cube.points[std::size_t(a)][i] + cube.points[std::size_t(b)][i]) / 2;
                }
                expected.push_back(mid);
            }
        }
        expected.push_back(centroid);
    }
    for (const Point3d& p : RefineDirect(*refiner, cube.points, 1)) {
        got.push_back(p.coords);
    }
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, expected); // 8 + 12 + 6 points

    auto kobbelt = Refiner::Create(Kobbelt(0.0), cube.topology);
    kobbelt->RefineUniform(2);
    const std::vector<Point3d> direct = RefineDirect(*refiner, cube.points, 2);
    const std::vector<Point3d> reference = RefineDirect(*kobbelt, cube.points, 2);
    const std::vector<Point3d> tabled =
        Apply(*BuildTables(*refiner, LastLevel(2)).tableDouble, cube.points);
    ASSERT_EQ(direct.size(), reference.size());
    ASSERT_EQ(tabled.size(), reference.size());
    for (std::size_t i = 0; i < direct.size(); ++i) {
        EXPECT_EQ(direct[i].coords, reference[i].coords) << i;
        EXPECT_EQ(tabled[i].coords, reference[i].coords) << i;
    }
}
