// The n-ary 4-point Lagrange schemes on quad meshes of arbitrary topology (LagrangeFourPoint,
// docs/schemes.md "n-ary schemes on any topology") against independent facts: the tensor
// product on plain grids, Kobbelt's scheme for n = 2, interpolation, row sums, tables =
// direct refinement, invariance under face rotation and mirror, the agreement of the two
// face directions where the virtual point's weight was derived from it, and the spectra
// derived independently (the Fourier blocks of docs/schemes.md, in exact arithmetic).

#include "isubd/stencils/lagrangeFourPoint.h"
#include "isubd/analysis/subdivisionMatrix.h"
#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/polygonMesh.h"
#include "isubd/io/shapes.h"
#include "isubd/mask/lagrangeMask.h"
#include "isubd/stencils/kobbelt.h"
#include "isubd/stencils/lagrangeGrid.h"

#include "schemeChecks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <tuple>

using isubd::far::internal::RefinerAccess;

using isubd::far::Refiner;
using isubd::far::StencilTableFactory;
using isubd::io::PolygonMesh;
using isubd::mask::LagrangeMask;
using isubd::mask::Rational;
using isubd::stencils::EndMode;
using isubd::stencils::Kobbelt;
using isubd::stencils::LagrangeFourPoint;
using isubd::stencils::LagrangeGrid;
using isubd::stencils::Point3d;
using isubd::test::Apply;
using isubd::test::Asset;
using isubd::test::BuildTables;
using isubd::test::ExpectSameRows;
using isubd::test::LastLevel;
using isubd::test::Q;
using isubd::test::RefineDirect;
using isubd::test::Row;

namespace {

// Generic data, so that no rule can hide behind symmetric positions.
PolygonMesh Perturbed(PolygonMesh mesh) {
    for (Point3d& p : mesh.points) {
        p[2] += 0.3 * std::sin(3 * p[0] + 1) * std::cos(2 * p[1]);
    }
    return mesh;
}

// The assets with irregular vertices, tags, holes, non-quads and non-manifold parts.
const char* const kAssets[] = {"closed-valences.obj",
                               "open-star5.obj",
                               "open-fan3.obj",
                               "creased-grid.obj",
                               "semisharp-cubes.obj",
                               "hole.obj",
                               "fin.obj",
                               "prism-mixed.obj",
                               "cube.obj"};

} // namespace

TEST(LagrangeFourPoint, EqualsTheTensorProductOnPlainGrids) {
    // The general rules against LagrangeGrid's tensor product, stencil by stencil, on an
    // open and a closed grid, n = 2..5, mixed arities and non-default tensions.
    struct Case {
        LagrangeMask u, v;
        int levels;
    };
    const std::vector<Case> cases = {
        {LagrangeMask(2, 4), LagrangeMask(2, 4), 2},
        {LagrangeMask(3, 4), LagrangeMask(3, 4), 2},
        {LagrangeMask(4, 4), LagrangeMask(4, 4), 1},
        {LagrangeMask(5, 4), LagrangeMask(5, 4), 1},
        {LagrangeMask(2, 4), LagrangeMask(3, 4), 2},
        {LagrangeMask(3, 4, {Q(-1, 20), Q(-1, 30)}), LagrangeMask(3, 4, {Q(-1, 20), Q(-1, 30)}), 2},
    };
    for (const Case& c : cases) {
        const LagrangeFourPoint general(c.u, c.v);
        const LagrangeGrid tensor(c.u, c.v, EndMode::Paper);
        for (const PolygonMesh& mesh :
             {isubd::io::CreateGrid(5, 4), isubd::io::CreateTorus(7, 6)}) {
            auto g = Refiner::Create(general, mesh.topology);
            auto t = Refiner::Create(tensor, mesh.topology);
            auto gt = BuildTables(*g, LastLevel(c.levels));
            auto tt = BuildTables(*t, LastLevel(c.levels));
            ExpectSameRows(*gt.tableDouble, *tt.tableDouble, 1e-14, general.GetName());
        }
    }
}

TEST(LagrangeFourPoint, BinaryEqualsKobbeltOnEveryAsset) {
    // lagrange with n = 2 and tension w is Kobbelt's scheme with omega = -16 w, tags and
    // non-manifold parts included; on meshes that are not plain grids through the same
    // rules, so bit for bit; every bundled surface.
    for (double w : {-1.0 / 16, -1.0 / 32}) {
        const LagrangeMask mask(2, 4, {Rational(w)});
        const LagrangeGrid lagrange(mask, mask, EndMode::Paper);
        const Kobbelt kobbelt(-16 * w);
        int compared = 0;
        for (const auto& entry : std::filesystem::directory_iterator(ISUBD_ASSETS)) {
            const std::string name = entry.path().filename().string();
            if (entry.path().extension() != ".obj" || name == "star-closed.obj" ||
                name == "wave-open.obj") {
                continue; // not surfaces (polylines for the curve schemes)
            }
            const PolygonMesh mesh = Perturbed(isubd::io::ReadMesh(entry.path().string()));
            std::unique_ptr<Refiner> k;
            try {
                k = Refiner::Create(kobbelt, mesh.topology);
            } catch (const std::invalid_argument& e) {
                // What Kobbelt refuses, lagrange refuses alike.
                EXPECT_THROW(Refiner::Create(lagrange, mesh.topology), std::invalid_argument)
                    << name;
                continue;
            }
            auto l = Refiner::Create(lagrange, mesh.topology);
            ++compared;
            l->RefineUniform(2);
            k->RefineUniform(2);
            const auto pl = RefineDirect(*l, mesh.points, 2);
            const auto pk = RefineDirect(*k, mesh.points, 2);
            ASSERT_EQ(pl.size(), pk.size()) << name;
            for (std::size_t i = 0; i < pl.size(); ++i) {
                for (int c = 0; c < 3; ++c) {
                    if (isubd::stencils::IsPlainGrid(RefinerAccess::GetLevel(*l, 0))) {
                        // The tensor product there: the same surface, other rounding.
                        ASSERT_NEAR(pl[i][c], pk[i][c], 1e-12) << name << " vertex " << i;
                    } else {
                        ASSERT_EQ(pl[i][c], pk[i][c]) << name << " vertex " << i;
                    }
                }
            }
        }
        EXPECT_GE(compared, 16);
    }
}

TEST(LagrangeFourPoint, TablesMatchDirectRefinementInterpolateAndSumToOne) {
    for (int n : {3, 4}) {
        const LagrangeFourPoint scheme(LagrangeMask(n, 4), LagrangeMask(n, 4));
        for (const char* name : kAssets) {
            const PolygonMesh mesh = Perturbed(isubd::io::ReadMesh(Asset(name)));
            auto refiner = Refiner::Create(scheme, mesh.topology);
            const int levels = n == 3 ? 2 : 1;
            auto tables = BuildTables(*refiner, LastLevel(levels));
            const auto& t = *tables.tableDouble;
            const auto direct = RefineDirect(*refiner, mesh.points, levels);
            const auto applied = Apply(t, mesh.points);
            ASSERT_EQ(applied.size(), direct.size()) << name;
            for (std::size_t i = 0; i < direct.size(); ++i) {
                for (int c = 0; c < 3; ++c) {
                    ASSERT_NEAR(applied[i][c], direct[i][c], 1e-11) << name << " vertex " << i;
                }
            }
            for (int s = 0; s < t.GetNumStencils(); ++s) {
                double sum = 0;
                for (const auto& e : Row(t, s)) {
                    sum += e.second;
                }
                ASSERT_NEAR(sum, 1.0, 1e-12) << name << " stencil " << s;
            }
            // Interpolation: every vertex of level 0 keeps its place (the split of non-quad
            // input adds vertices, which are interpolated too: level 0 of the refiner).
            const auto level0 = RefineDirect(*refiner, mesh.points, 0);
            for (std::size_t v = 0; v < level0.size(); ++v) {
                for (int c = 0; c < 3; ++c) {
                    ASSERT_NEAR(direct[v][c], level0[v][c], 1e-13) << name << " vertex " << v;
                }
            }
        }
    }
}

TEST(LagrangeFourPoint, IndependentOfFaceVertexOrderAndMirror) {
    for (int n : {3, 4}) {
        const LagrangeFourPoint scheme(LagrangeMask(n, 4), LagrangeMask(n, 4));
        for (const char* name : {"closed-valences.obj", "open-star5.obj", "creased-grid.obj"}) {
            isubd::test::ExpectIndependentOfFaceOrderAndMirror(
                scheme, Perturbed(isubd::io::ReadMesh(Asset(name))), 2,
                std::string(name) + ", n " + std::to_string(n));
        }
    }
}

TEST(LagrangeFourPoint, VirtualWeightsAreTheDerivedOnes) {
    // c_s = -A_s / w_0(s) with w_0(s) = 1 - s/n - 2 A_s + A_{n-s}; for the default tensions
    // A_s = -s(n-s)(2n-s)/(6n^3) that is s/(3(n+s)), worked by hand (docs/schemes.md).
    for (int n = 2; n <= 5; ++n) {
        const LagrangeFourPoint scheme(LagrangeMask(n, 4), LagrangeMask(n, 4));
        for (int s = 1; s < n; ++s) {
            EXPECT_NEAR(scheme.GetVirtualWeight(0, s), double(s) / (3 * (n + s)), 1e-16)
                << n << " " << s;
        }
    }
    // n = 2 with tension -omega/16: Kobbelt's omega/(8 + omega).
    for (double omega : {0.5, 1.0, 2.0}) {
        EXPECT_NEAR(Kobbelt(omega).GetVirtualWeight(0, 1), omega / (8 + omega), 1e-16);
    }
    // Tensions given: n = 3, A_1 = -1/20, A_2 = -1/30: w_0(1) = 1 - 1/3 + 1/10 - 1/30 = 11/15,
    // c_1 = (1/20) / (11/15) = 3/44; w_0(2) = 1 - 2/3 + 1/15 - 1/20 = 7/20, c_2 = 2/21.
    const LagrangeFourPoint given(LagrangeMask(3, 4, {Q(-1, 20), Q(-1, 30)}),
                                  LagrangeMask(3, 4, {Q(-1, 20), Q(-1, 30)}));
    EXPECT_NEAR(given.GetVirtualWeight(0, 1), 3.0 / 44, 1e-16);
    EXPECT_NEAR(given.GetVirtualWeight(0, 2), 2.0 / 21, 1e-16);
}

TEST(LagrangeFourPoint, DiagonalFacePointsAgreeInBothDirectionsAroundIrregularVertices) {
    // The criterion that fixes c_s: recompute the two directions of the face points on the
    // diagonal from an irregular vertex (equal distances s = t along both edges of the
    // face) from the new edge points; with c_s they agree (and the scheme takes their mean).
    // Off the diagonal no virtual point makes them agree for n >= 3 with the default
    // tensions (they differ by A_s A_t (rho_t - rho_s) [...], docs/schemes.md), but they do
    // where rho_s = w_0(s)/A_s is the same for every s: n = 3, A = (-7/120, -1/40), rho = -13.
    PolygonMesh mesh = Perturbed(isubd::io::ReadMesh(Asset("closed-valences-1k.obj")));
    struct Case {
        LagrangeMask mask;
        bool offDiagonalAgree;
    };
    for (const Case& test : {Case{LagrangeMask(3, 4), false}, Case{LagrangeMask(4, 4), false},
                             Case{LagrangeMask(3, 4, {Q(-7, 120), Q(-1, 40)}), true}}) {
        const LagrangeMask& mask = test.mask;
        const int n = mask.GetArity();
        const LagrangeFourPoint scheme(mask, mask);
        auto refiner = Refiner::Create(scheme, mesh.topology);
        refiner->RefineUniform(1);
        const auto& t = RefinerAccess::GetLevel(*refiner, 0);
        const auto& r = RefinerAccess::GetRefinement(*refiner, 1);
        const auto level1 = RefineDirect(*refiner, mesh.points, 1);
        // The edge point at parameter u (from the face's corner k) of local edge k of face g.
        auto edgePoint = [&](int g, int k, int u) {
            switch (k & 3) {
            case 0:
                return r.GetGridVertex(g, u, 0);
            case 1:
                return r.GetGridVertex(g, n, u);
            case 2:
                return r.GetGridVertex(g, n - u, n);
            default:
                return r.GetGridVertex(g, 0, n - u);
            }
        };
        // The 4-point rule of shift `shift` on the line that crosses local edge kFrom at u
        // and the opposite edge, beyond both into the neighbours.
        auto direction = [&](int f, int kFrom, int u, int shift) {
            const int kTo = (kFrom + 2) & 3;
            auto beyond = [&](int k, int param) {
                const int g = t.GetFaceNeighbor(f, k);
                return level1[edgePoint(g, t.GetFaceNeighborEdge(f, k) + 2, param)];
            };
            const std::vector<Rational>& w = mask.GetRule(shift);
            Point3d p;
            p.Clear();
            p.AddWithWeight(beyond(kFrom, u), isubd::mask::RoundTo<double>(w[0]));
            p.AddWithWeight(level1[edgePoint(f, kFrom, u)], isubd::mask::RoundTo<double>(w[1]));
            p.AddWithWeight(level1[edgePoint(f, kTo, n - u)], isubd::mask::RoundTo<double>(w[2]));
            p.AddWithWeight(beyond(kTo, n - u), isubd::mask::RoundTo<double>(w[3]));
            return p;
        };
        std::map<int, int> checkedByValence;
        double largestOffDiagonalGap = 0;
        for (int v = 0; v < t.GetNumVertices(); ++v) {
            const int valence = t.GetNumVertexFaces(v);
            if (valence == 4 || t.IsVertexBoundary(v)) {
                continue;
            }
            for (int i = 0; i < valence; ++i) {
                const int f = t.GetVertexFace(v, i);
                const int corner = t.GetVertexFaceCorner(v, i);
                for (int s = 1; s < n; ++s) {
                    for (int u = 1; u < n; ++u) {
                        // The grid point at distances s and u from v along v's two edges.
                        const int a = (corner == 0 || corner == 3) ? s : n - s;
                        const int b = (corner == 0 || corner == 1) ? u : n - u;
                        // Direction 0: from edge 0 (b = 0) at a, shift b; direction 1: from
                        // edge 3 (a = 0) at n - b, shift a.
                        const Point3d d0 = direction(f, 0, a, b);
                        const Point3d d1 = direction(f, 3, n - b, a);
                        const Point3d& point = level1[r.GetGridVertex(f, a, b)];
                        for (int c = 0; c < 3; ++c) {
                            if (s == u || test.offDiagonalAgree) {
                                ASSERT_NEAR(d0[c], d1[c], 1e-12)
                                    << mask.GetName() << " valence " << valence << " face " << f
                                    << " at " << s << ", " << u;
                            } else {
                                largestOffDiagonalGap =
                                    std::max(largestOffDiagonalGap, std::abs(d0[c] - d1[c]));
                            }
                            ASSERT_NEAR(point[c], 0.5 * (d0[c] + d1[c]), 1e-12);
                        }
                    }
                }
            }
            ++checkedByValence[valence];
        }
        for (int valence : {3, 5, 6, 8}) {
            EXPECT_GT(checkedByValence[valence], 0) << "no vertex of valence " << valence;
        }
        if (!test.offDiagonalAgree) {
            EXPECT_GT(largestOffDiagonalGap, 1e-6) << mask.GetName(); // the mean is a choice
        }
    }
}

TEST(LagrangeFourPointSpectrum, ReifsConditionAtValences3To12AndTheDerivedEigenvalues) {
    // lambda and |lambda_3| from the 6 x 6 Fourier blocks of the local subdivision matrix,
    // derived in exact arithmetic outside the library (docs/schemes.md), default tensions.
    struct Row {
        int n, valence;
        double lambda, next;
    };
    // Every cell of docs/schemes.md's table, and Kobbelt's valence 3 (n = 2).
    const Row rows[] = {
        {2, 3, 0.426331, 0.25},      {3, 3, 0.264419, 0.135802},  {4, 3, 0.190402, 0.093750},
        {5, 3, 0.148434, 0.072000},  {3, 4, 0.333333, 0.135802},  {4, 4, 0.250000, 0.093750},
        {5, 4, 0.200000, 0.072000},  {3, 5, 0.370484, 0.208243},  {4, 5, 0.282989, 0.143983},
        {5, 5, 0.229047, 0.109564},  {3, 6, 0.392231, 0.264419},  {4, 6, 0.302528, 0.190402},
        {5, 6, 0.246381, 0.148434},  {3, 7, 0.405908, 0.304467},  {4, 7, 0.314895, 0.224755},
        {5, 7, 0.257397, 0.177992},  {3, 8, 0.415020, 0.333333},  {4, 8, 0.323167, 0.250000},
        {5, 8, 0.264782, 0.200000},  {3, 9, 0.421377, 0.354551},  {4, 9, 0.328951, 0.268777},
        {5, 9, 0.269955, 0.216498},  {3, 10, 0.425979, 0.370484}, {4, 10, 0.333147, 0.282989},
        {5, 10, 0.273710, 0.229047}, {3, 11, 0.429414, 0.382695}, {4, 11, 0.336282, 0.293941},
        {5, 11, 0.276519, 0.238753}, {3, 12, 0.432044, 0.392231}, {4, 12, 0.338685, 0.302528},
        {5, 12, 0.278673, 0.246381},
    };
    for (const Row& row : rows) {
        const LagrangeGrid scheme(row.n, row.n, 4, 4);
        const auto spectrum = isubd::analysis::ComputeLocalSpectrum(scheme, row.valence);
        EXPECT_NEAR(spectrum.eigenvalues[1].real(), row.lambda, 5e-7)
            << "n " << row.n << " valence " << row.valence;
        EXPECT_NEAR(std::abs(spectrum.eigenvalues[3]), row.next, 5e-7)
            << "n " << row.n << " valence " << row.valence;
    }
    // Reif's necessary condition everywhere with the default tensions; at valence 4 the
    // tensor product's lambda = 1/n and |lambda_3| = (n^2 + 2)/(3 n^3).
    for (int n = 2; n <= 5; ++n) {
        const LagrangeGrid scheme(n, n, 4, 4);
        for (int valence = 3; valence <= 12; ++valence) {
            const auto spectrum = isubd::analysis::ComputeLocalSpectrum(scheme, valence);
            std::string why;
            EXPECT_TRUE(spectrum.SatisfiesC1Condition(&why))
                << "n " << n << " valence " << valence << ": " << why;
            if (valence == 4) {
                EXPECT_NEAR(spectrum.eigenvalues[1].real(), 1.0 / n, 1e-12);
                EXPECT_NEAR(std::abs(spectrum.eigenvalues[3]), (n * n + 2.0) / (3.0 * n * n * n),
                            1e-12);
            }
        }
    }
    // Scaled tensions fail at valence 3 beyond 1.7806 (n = 3), 1.79205 (n = 4) and 1.79325
    // (n = 5) times the default: bracketed.
    auto scaled = [](int n, const Rational& factor) {
        std::vector<Rational> a = LagrangeMask::GetDefaultTensions(n, 0);
        for (Rational& x : a) {
            x *= factor;
        }
        const LagrangeMask mask(n, 4, a);
        return LagrangeGrid(mask, mask, EndMode::Paper);
    };
    for (int n = 3; n <= 5; ++n) {
        EXPECT_FALSE(
            isubd::analysis::ComputeLocalSpectrum(scaled(n, Q(9, 5)), 3).SatisfiesC1Condition())
            << n;
        EXPECT_TRUE(
            isubd::analysis::ComputeLocalSpectrum(scaled(n, Q(7, 4)), 3).SatisfiesC1Condition())
            << n;
    }
}

TEST(LagrangeFourPoint, MixedAritiesNeedQuadStripsThatCanBeTwoColoured) {
    const LagrangeFourPoint scheme(LagrangeMask(2, 4), LagrangeMask(3, 4));
    // A torus and an open grid: 6 faces per face.
    for (const PolygonMesh& mesh : {isubd::io::CreateTorus(6, 5), isubd::io::CreateGrid(4, 3)}) {
        auto refiner = Refiner::Create(scheme, mesh.topology);
        refiner->RefineUniform(1);
        EXPECT_EQ(RefinerAccess::GetLevel(*refiner, 1).GetNumFaces(), 6 * mesh.GetNumFaces());
    }
    // A cube's three strips meet pairwise: no 2-colouring.
    try {
        Refiner::Create(scheme, isubd::test::Cube().topology);
        ADD_FAILURE() << "cube accepted";
    } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("edge ("), std::string::npos) << what;
        EXPECT_NE(what.find("cannot be 2-coloured"), std::string::npos) << what;
    }
}

TEST(LagrangeFourPoint, SixPointsOffPlainGridsAreRefusedNamingTheVertex) {
    const LagrangeGrid scheme(3, 3, 6, 6);
    try {
        Refiner::Create(scheme, isubd::test::Cube().topology);
        ADD_FAILURE() << "cube accepted";
    } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("vertex 0 is irregular (interior, valence 3)"), std::string::npos)
            << what;
        EXPECT_NE(what.find("elsewhere the lagrange schemes run with 4 points"), std::string::npos)
            << what;
    }
    EXPECT_THROW(LagrangeFourPoint(LagrangeMask(3, 6), LagrangeMask(3, 6)), std::invalid_argument);
}

// The arity-only constructor (for callers without exact arithmetic) is the Lagrange
// tension's 4-point rules: c_s = -w_{-1}(s) / w_0(s) from the cubic's weights at s/n.
TEST(LagrangeFourPoint, ArityConstructorIsTheLagrangeTension) {
    const LagrangeFourPoint byArity(3, 2);
    EXPECT_EQ(byArity.GetName(), "lagrange-3x2ary-4x4pt");
    // The cubic through -1, 0, 1, 2 at x = 1/3: w_{-1} = -5/81, w_0 = 60/81; c_1 = 1/12.
    EXPECT_DOUBLE_EQ(byArity.GetVirtualWeight(0, 1), 1.0 / 12);
    // At x = 1/2: w_{-1} = -1/16, w_0 = 9/16; c_1 = 1/9.
    EXPECT_DOUBLE_EQ(byArity.GetVirtualWeight(1, 1), 1.0 / 9);
    EXPECT_THROW(LagrangeFourPoint(1, 3), std::invalid_argument);
}
