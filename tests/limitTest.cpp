// Limit tangents and normals (docs/limit.md): the exact derivative masks against closed
// forms and polynomial reproduction, the fan eigenvectors against the spectrum Eigen
// computes and against their own eigen-equation on refined meshes, limit stencil tables
// against direct evaluation and OpenSubdiv's evaluators, and the normals against
// finite-difference normals of much finer levels.

#include "isubd/analysis/subdivisionMatrix.h"
#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/shapes.h"
#include "isubd/mask/derivativeMask.h"
#include "isubd/mask/lagrangeMask.h"
#include "isubd/osd/evaluator.h"
#include "isubd/stencils/kobbelt.h"
#include "isubd/stencils/lagrangeFourPoint.h"
#include "isubd/stencils/limitTangents.h"
#include "isubd/stencils/starPatch.h"

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using isubd::far::internal::RefinerAccess;

using isubd::far::LimitStencilTableFactory;
using isubd::far::Refiner;
using isubd::mask::GetDerivativeMask;
using isubd::mask::LagrangeMask;
using isubd::mask::Rational;
using isubd::stencils::Kobbelt;
using isubd::stencils::Point3d;
using isubd::test::Asset;
using isubd::test::Q;
using isubd::test::RefineDirect;

namespace {

// The schemes whose rules reach irregular vertices: Kobbelt's, and the ternary and
// quaternary 4-point rules (LagrangeFourPoint).
std::vector<std::shared_ptr<const isubd::stencils::Scheme>> AnyTopologySchemes() {
    using isubd::stencils::LagrangeFourPoint;
    return {std::make_shared<Kobbelt>(1.0),
            std::make_shared<LagrangeFourPoint>(LagrangeMask(3, 4), LagrangeMask(3, 4)),
            std::make_shared<LagrangeFourPoint>(LagrangeMask(4, 4), LagrangeMask(4, 4))};
}

double Dot(const Point3d& a, const Point3d& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

Point3d Cross(const Point3d& a, const Point3d& b) {
    return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}

double Norm(const Point3d& a) {
    return std::sqrt(Dot(a, a));
}

double AngleDegrees(const Point3d& a, const Point3d& b) {
    const double c = Dot(a, b) / (Norm(a) * Norm(b));
    return std::acos(std::max(-1.0, std::min(1.0, c))) * 180 / 3.14159265358979323846;
}

// Area-weighted normal of a vertex's faces: the finite-difference normal.
Point3d FaceNormal(const isubd::topology::QuadTopology& level, const std::vector<Point3d>& p,
                   int v) {
    Point3d n{};
    for (int i = 0; i < level.GetNumVertexFaces(v); ++i) {
        const int* f = level.GetFaceVertices(level.GetVertexFace(v, i));
        Point3d d1, d2;
        for (int k = 0; k < 3; ++k) {
            d1[k] = p[f[2]][k] - p[f[0]][k];
            d2[k] = p[f[3]][k] - p[f[1]][k];
        }
        const Point3d c = Cross(d1, d2);
        for (int k = 0; k < 3; ++k) {
            n[k] += c[k];
        }
    }
    return n;
}

// Refined points, their limit tangents and normals, directly (no table).
struct Direct {
    std::vector<Point3d> points, du, dv, normals;
};

Direct EvaluateDirect(Refiner& refiner, const std::vector<Point3d>& control, int levels) {
    refiner.RefineUniform(levels, true);
    Direct d;
    d.points = RefineDirect(refiner, control, levels);
    isubd::far::EvaluateLimitTangents(refiner, d.points, {}, d.du, d.dv);
    d.normals = isubd::far::GetNormals(d.du, d.dv);
    return d;
}

} // namespace

TEST(DerivativeMask, FourPointSchemeIsTheClassicalMask) {
    const auto d = GetDerivativeMask(LagrangeMask(2, 4).GetSymbol(), 2);
    ASSERT_EQ(d.halfWidth, 2);
    const std::vector<Rational> expected = {Q(1, 12), Q(-2, 3), Q(0), Q(2, 3), Q(-1, 12)};
    EXPECT_EQ(d.weights, expected);
}

TEST(DerivativeMask, FourPointWithTensionMatchesTheClosedForm) {
    // From d_k = 2 sum_j a_j d_{2k-j}: d_2 = -2w d_1 and d_1 (1 - 4w) = -1/2, so the weights
    // on f_1 and f_2 are 1/(2(1 - 4w)) and -w/(1 - 4w).
    for (const Rational& w : {Q(1, 32), Q(1, 10), Q(3, 40)}) {
        const auto d = GetDerivativeMask(LagrangeMask(2, 4, {-w}).GetSymbol(), 2);
        ASSERT_EQ(d.halfWidth, 2) << w;
        EXPECT_EQ(d.weights[3], 1 / (2 * (1 - 4 * w))) << w;
        EXPECT_EQ(d.weights[4], -w / (1 - 4 * w)) << w;
        EXPECT_EQ(d.weights[1], -d.weights[3]);
        EXPECT_EQ(d.weights[2], 0);
    }
}

TEST(DerivativeMask, DifferentiatesEveryReproducedPolynomialExactly) {
    for (int n = 2; n <= 5; ++n) {
        for (int points : {4, 6}) {
            const LagrangeMask mask(n, points);
            const auto d = GetDerivativeMask(mask.GetSymbol(), n);
            const int degree = mask.GetReproductionDegree();
            ASSERT_GE(degree, 3);
            for (int j = 0; j <= degree; ++j) {
                Rational sum = 0;
                for (int m = -d.halfWidth; m <= d.halfWidth; ++m) {
                    sum += d.weights[m + d.halfWidth] * isubd::test::Power(Q(m), j);
                }
                EXPECT_EQ(sum, j == 1 ? 1 : 0) << n << "-ary " << points << "-point, x^" << j;
            }
        }
    }
}

// w = 0 is linear interpolation: no derivative at the vertices, so the central difference.
TEST(DerivativeMask, LinearInterpolationFallsBackToTheCentralDifference) {
    const auto symbol = LagrangeMask(2, 4, {Q(0)}).GetSymbol();
    EXPECT_THROW(GetDerivativeMask(symbol, 2), std::invalid_argument);
    const auto d = isubd::mask::GetDerivativeMaskOrDifference(symbol, 2);
    EXPECT_EQ(d.halfWidth, 1);
    EXPECT_EQ(d.weights, (std::vector<Rational>{Q(-1, 2), Q(0), Q(1, 2)}));
}

TEST(FanMasks, ValenceFourIsTheFourPointDerivativeAlongBothLines) {
    const auto fan = isubd::stencils::ComputeFanMasks(Kobbelt(1.0), 4, true);
    EXPECT_TRUE(fan.converged);
    EXPECT_NEAR(fan.lambda, 0.5, 1e-12);
    std::map<std::tuple<int, int, int>, double> du, dv;
    for (const auto& w : fan.du) {
        du[{w.s, w.a, w.b}] = w.weight;
    }
    for (const auto& w : fan.dv) {
        dv[{w.s, w.a, w.b}] = w.weight;
    }
    ASSERT_EQ(du.size(), 4u);
    EXPECT_NEAR(du[std::make_tuple(0, 1, 0)], 2.0 / 3, 1e-12);
    EXPECT_NEAR(du[std::make_tuple(0, 2, 0)], -1.0 / 12, 1e-12);
    EXPECT_NEAR(du[std::make_tuple(2, 1, 0)], -2.0 / 3, 1e-12);
    EXPECT_NEAR(du[std::make_tuple(2, 2, 0)], 1.0 / 12, 1e-12);
    ASSERT_EQ(dv.size(), 4u);
    EXPECT_NEAR(dv[std::make_tuple(1, 1, 0)], 2.0 / 3, 1e-12);
    EXPECT_NEAR(dv[std::make_tuple(3, 2, 0)], 1.0 / 12, 1e-12);
}

// Across a regular boundary the grid line through the vertex is the 1-D 4-point scheme
// with the end point f_-1 = 2 f_0 - f_1 (kobbelt.md section 3): new f_1 = 7/16 f_0 +
// 10/16 f_1 - 1/16 f_2, new f_2 = f_1, and l = (-7/6, 4/3, -1/6) gives l S = l / 2 with
// l . (0, 1, 2) = 1 (worked by hand). Every open fan has the eigenvalue 1/2 across.
TEST(FanMasks, AcrossARegularBoundaryIsTheEndDerivativeOfTheCurveScheme) {
    for (int wedges = 2; wedges <= 6; ++wedges) {
        const auto fan = isubd::stencils::ComputeFanMasks(Kobbelt(1.0), wedges, false);
        EXPECT_TRUE(fan.converged) << wedges;
        EXPECT_NEAR(fan.lambda, 0.5, 1e-12) << wedges;
        EXPECT_TRUE(fan.du.empty()) << wedges;
        if (wedges != 2) {
            continue;
        }
        std::map<std::tuple<int, int, int>, double> dv;
        for (const auto& w : fan.dv) {
            dv[std::make_tuple(w.s, w.a, w.b)] = w.weight;
        }
        ASSERT_EQ(dv.size(), 3u);
        EXPECT_NEAR(dv[std::make_tuple(0, 0, 0)], -7.0 / 6, 1e-12);
        EXPECT_NEAR(dv[std::make_tuple(1, 1, 0)], 4.0 / 3, 1e-12);
        EXPECT_NEAR(dv[std::make_tuple(1, 2, 0)], -1.0 / 6, 1e-12);
    }
}

TEST(FanMasks, EigenvaluesAreTheSubdominantOnesEigenFinds) {
    for (const auto& scheme : AnyTopologySchemes()) {
        for (int valence = 3; valence <= 12; ++valence) {
            const auto fan = isubd::stencils::ComputeFanMasks(*scheme, valence, true);
            const auto spectrum = isubd::analysis::ComputeLocalSpectrum(*scheme, valence);
            EXPECT_TRUE(fan.converged) << scheme->GetName() << " " << valence;
            EXPECT_NEAR(fan.lambda, spectrum.eigenvalues[1].real(), 1e-9)
                << scheme->GetName() << " " << valence;
            EXPECT_LE(fan.rings, 2) << scheme->GetName() << " " << valence;
        }
    }
}

TEST(FanMasks, ValenceFourOfTheNaryRulesIsTheCurveDerivativeAlongBothLines) {
    // At a regular vertex the fan's eigenvector is the curve scheme's exact derivative
    // (mask/derivativeMask, derived independently from the curve's own subdivision matrix).
    for (int n : {3, 4}) {
        const LagrangeMask mask(n, 4);
        const isubd::stencils::LagrangeFourPoint scheme(mask, mask);
        const auto fan = isubd::stencils::ComputeFanMasks(scheme, 4, true);
        EXPECT_TRUE(fan.converged);
        EXPECT_NEAR(fan.lambda, 1.0 / n, 1e-12);
        const std::vector<double> d = GetDerivativeMask(mask.GetSymbol(), n).ToDouble();
        const int h = static_cast<int>(d.size() - 1) / 2;
        std::map<std::tuple<int, int, int>, double> du;
        for (const auto& w : fan.du) {
            du[{w.s, w.a, w.b}] = w.weight;
        }
        for (int j = 1; j <= h; ++j) {
            EXPECT_NEAR(du[std::make_tuple(0, j, 0)], d[std::size_t(h + j)], 1e-12)
                << n << " " << j;
            EXPECT_NEAR(du[std::make_tuple(2, j, 0)], d[std::size_t(h - j)], 1e-12)
                << n << " " << j;
        }
    }
}

// l S = lambda l, checked on a star refined by the scheme with random positions: the mask
// applied at level 1 (in that level's units) is lambda times the mask at level 0.
TEST(FanMasks, SatisfyTheEigenEquationOnRefinedStars) {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3);
    for (const auto& any : AnyTopologySchemes())
        for (int valence : {3, 5, 6, 8}) {
            const isubd::stencils::Scheme& scheme = *any;
            // A star of `valence` wedges, 6 x 6 faces each: the centre is vertex 0.
            isubd::stencils::StarPatch star(valence, 6);
            const isubd::topology::MeshTopology mesh = star.Build();
            std::vector<Point3d> control(std::size_t(mesh.numVertices));
            for (auto& p : control) {
                p = {{jitter(random), jitter(random), jitter(random)}};
            }
            auto refiner = Refiner::Create(scheme, mesh);
            refiner->RefineUniform(1, true);
            const std::vector<Point3d> level1 = RefineDirect(*refiner, control, 1);
            const auto fan = isubd::stencils::ComputeFanMasks(scheme, valence, true);
            isubd::stencils::LimitTangents at0, at1;
            ASSERT_TRUE(isubd::stencils::AddFanMasks(RefinerAccess::GetLevel(*refiner, 0), 0, 0,
                                                     fan, 1.0, at0));
            ASSERT_TRUE(isubd::stencils::AddFanMasks(RefinerAccess::GetLevel(*refiner, 1), 0, 0,
                                                     fan, 1.0, at1));
            for (int d = 0; d < 2; ++d) {
                const isubd::stencils::TangentTerms& t0 = d == 0 ? at0.du : at0.dv;
                const isubd::stencils::TangentTerms& t1 = d == 0 ? at1.du : at1.dv;
                Point3d a{}, b{};
                for (const auto& term : t0) {
                    for (int k = 0; k < 3; ++k) {
                        a[k] += term.second * control[term.first][k];
                    }
                }
                for (const auto& term : t1) {
                    for (int k = 0; k < 3; ++k) {
                        b[k] += term.second * level1[term.first][k];
                    }
                }
                for (int k = 0; k < 3; ++k) {
                    EXPECT_NEAR(b[k], fan.lambda * a[k], 1e-12) << valence << " " << d;
                }
            }
        }
}

// On a regular region the limit surface of bicubic data is that bicubic (the 4-point scheme
// reproduces cubics), so its derivatives are known exactly: x_u = (1, 0, f_x) per control
// edge.
TEST(LimitTangents, AreTheDerivativesOfReproducedBicubics) {
    auto f = [](double x, double y) { return 0.01 * (x * x * x - 2 * x * y * y + 3 * y * y); };
    auto fx = [](double x, double y) { return 0.01 * (3 * x * x - 2 * y * y); };
    auto fy = [](double x, double y) { return 0.01 * (-4 * x * y + 6 * y); };
    isubd::io::PolygonMesh grid = isubd::io::CreateGrid(12, 12);
    for (auto& p : grid.points) {
        p[2] = f(p[0], p[1]);
    }
    for (int levels = 1; levels <= 2; ++levels) {
        auto refiner = Refiner::Create(Kobbelt(1.0), grid.topology);
        const Direct direct = EvaluateDirect(*refiner, grid.points, levels);
        const std::vector<Point3d>& points = direct.points;
        const std::vector<Point3d>& du = direct.du;
        const std::vector<Point3d>& dv = direct.dv;
        const auto& level = RefinerAccess::GetLevel(*refiner, levels);
        int checked = 0;
        for (int v = 0; v < level.GetNumVertices(); ++v) {
            const Point3d& p = points[v];
            if (p[0] < 4 || p[0] > 8 || p[1] < 4 || p[1] > 8) {
                continue; // away from the open sides' end rules
            }
            // du runs along the vertex's first edge: +-x or +-y.
            const Point3d& u = du[v];
            const Point3d& w = dv[v];
            const Point3d ex{{1, 0, fx(p[0], p[1])}}, ey{{0, 1, fy(p[0], p[1])}};
            const Point3d* along[2] = {std::abs(u[0]) > 0.5 ? &ex : &ey,
                                       std::abs(w[0]) > 0.5 ? &ex : &ey};
            const Point3d* t[2] = {&u, &w};
            for (int d = 0; d < 2; ++d) {
                const double sign = Dot(*t[d], *along[d]) > 0 ? 1 : -1;
                for (int k = 0; k < 3; ++k) {
                    EXPECT_NEAR((*t[d])[k], sign * (*along[d])[k], 1e-12) << v << " " << d;
                }
            }
            EXPECT_GT(Cross(u, w)[2], 0) << v; // faces face +z
            ++checked;
        }
        EXPECT_GE(checked, 81);
    }
}

TEST(LimitTangents, LagrangeGridMasksAreExactOnReproducedPolynomials) {
    // The ternary 4-point scheme reproduces cubics too; on a torus-free open grid check its
    // interior.
    auto f = [](double x, double y) { return 0.01 * (x * x * x + x * y - y * y * y); };
    auto fx = [](double x, double y) { return 0.01 * (3 * x * x + y); };
    isubd::io::PolygonMesh grid = isubd::io::CreateGrid(10, 10);
    for (auto& p : grid.points) {
        p[2] = f(p[0], p[1]);
    }
    auto refiner = Refiner::Create(*isubd::test::CreateScheme("lagrange", 3), grid.topology);
    const Direct direct = EvaluateDirect(*refiner, grid.points, 1);
    const std::vector<Point3d>& points = direct.points;
    const std::vector<Point3d>& du = direct.du;
    int checked = 0;
    for (std::size_t v = 0; v < points.size(); ++v) {
        const Point3d& p = points[v];
        if (p[0] < 3 || p[0] > 7 || p[1] < 3 || p[1] > 7 || std::abs(du[v][1]) > 1e-9) {
            continue;
        }
        const double sign = du[v][0] > 0 ? 1 : -1;
        EXPECT_NEAR(du[v][0], sign, 1e-12);
        EXPECT_NEAR(du[v][2], sign * fx(p[0], p[1]), 1e-12) << v;
        ++checked;
    }
    EXPECT_GT(checked, 50);
}

TEST(LimitTangents, NormalsOfPlanarDataAreThePlanesEverywhere) {
    // Open grid, boundary, corners and a crease: any consistent tangent pair of planar data
    // lies in the plane, and du x dv must face +z.
    for (const auto& scheme : AnyTopologySchemes())
        for (const char* asset : {"grid-open.obj", "creased-grid.obj", "open-star5.obj"}) {
            isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset(asset));
            for (auto& p : mesh.points) {
                p[2] = 0.25 * p[0] - 0.5 * p[1];
            }
            auto refiner = Refiner::Create(*scheme, mesh.topology);
            const std::vector<Point3d> normals = EvaluateDirect(*refiner, mesh.points, 2).normals;
            const Point3d plane{
                {-0.25 / std::sqrt(1.3125), 0.5 / std::sqrt(1.3125), 1 / std::sqrt(1.3125)}};
            for (std::size_t v = 0; v < normals.size(); ++v) {
                if (RefinerAccess::GetLevel(*refiner, 2).GetNumVertexFaces(int(v)) == 0) {
                    continue;
                }
                EXPECT_NEAR(Dot(normals[v], plane), 1.0, 1e-9) << asset << " vertex " << v;
            }
        }
}

TEST(LimitTangents, NormalsOfAClosedConvexMeshPointOutward) {
    isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset("cube.obj"));
    Point3d centre{};
    for (const auto& p : mesh.points) {
        for (int k = 0; k < 3; ++k) {
            centre[k] += p[k] / mesh.points.size();
        }
    }
    auto refiner = Refiner::Create(Kobbelt(1.0), mesh.topology);
    const Direct direct = EvaluateDirect(*refiner, mesh.points, 2);
    const std::vector<Point3d>& normals = direct.normals;
    const std::vector<Point3d>& points = direct.points;
    for (std::size_t v = 0; v < normals.size(); ++v) {
        Point3d out;
        for (int k = 0; k < 3; ++k) {
            out[k] = points[v][k] - centre[k];
        }
        EXPECT_GT(Dot(normals[v], out), 0.5 * Norm(out)) << v;
    }
}

// The finite-difference normal of a vertex four levels finer tends to the tangent plane;
// the limit normal at level L must agree with it better as L grows.
TEST(LimitTangents, ConvergeToFiniteDifferenceNormalsOfFinerLevels) {
    isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset("closed-valences.obj"));
    double previous = 1e9;
    for (int levels = 1; levels <= 3; ++levels) {
        auto coarse = Refiner::Create(Kobbelt(1.0), mesh.topology);
        const std::vector<Point3d> normals = EvaluateDirect(*coarse, mesh.points, levels).normals;
        auto fine = Refiner::Create(Kobbelt(1.0), mesh.topology);
        fine->RefineUniform(levels + 4, true);
        const std::vector<Point3d> finePoints = RefineDirect(*fine, mesh.points, levels + 4);
        double worst = 0, worstExact = 0, worstOther = 0;
        for (std::size_t v = 0; v < normals.size(); ++v) {
            // Vertex v of level L is vertex v of every finer level.
            const double a =
                AngleDegrees(normals[v], FaceNormal(RefinerAccess::GetLevel(*fine, levels + 4),
                                                    finePoints, int(v)));
            const auto t =
                Kobbelt(1.0).GetLimitTangents(RefinerAccess::GetLevel(*coarse, levels), int(v));
            worst = std::max(worst, a);
            (t.exact ? worstExact : worstOther) = std::max(t.exact ? worstExact : worstOther, a);
        }
        std::printf("level %d: largest angle to the finite-difference normal of level %d: "
                    "%.4f degrees (exact masks %.4f, others %.4f)\n",
                    levels, levels + 4, worst, worstExact, worstOther);
        // Where the masks are exact the difference is the reference's own error (the
        // finite-difference normal at an irregular vertex converges like (mu/lambda)^L);
        // elsewhere (next to irregular vertices) both converge at that rate.
        EXPECT_LT(worstExact, 0.15) << levels;
        EXPECT_LT(worst, previous) << levels;
        previous = worst;
    }
    EXPECT_LT(previous, 2.5);
}

TEST(LimitStencilTable, EqualsDirectEvaluationAndOsdEvaluatesIt) {
    for (const char* asset :
         {"closed-valences.obj", "creased-grid.obj", "open-star5.obj", "fin.obj", "hole.obj"}) {
        isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset(asset));
        const int levels = 2;
        auto tableRefiner = Refiner::Create(Kobbelt(1.0), mesh.topology);
        LimitStencilTableFactory::Options options;
        options.maxLevel = levels;
        options.generateDoubleTable = true;
        const auto result = LimitStencilTableFactory::Create(*tableRefiner, options);
        const auto& table = *result.tableDouble;
        ASSERT_EQ(table.GetNumStencils(), int(result.vertices.size()));

        auto direct = Refiner::Create(Kobbelt(1.0), mesh.topology);
        direct->RefineUniform(levels, true);
        const std::vector<Point3d> points = RefineDirect(*direct, mesh.points, levels);
        std::vector<Point3d> du, dv;
        isubd::far::EvaluateLimitTangents(*direct, points, result.vertices, du, dv);

        std::vector<Point3d> p(table.GetNumStencils()), u(table.GetNumStencils()),
            w(table.GetNumStencils());
        table.UpdateValues(mesh.points.data(), p.data());
        table.UpdateDerivs(mesh.points.data(), u.data(), w.data());
        for (int i = 0; i < table.GetNumStencils(); ++i) {
            for (int k = 0; k < 3; ++k) {
                EXPECT_NEAR(p[i][k], points[result.vertices[i]][k], 1e-11) << asset << " " << i;
                EXPECT_NEAR(u[i][k], du[i][k], 1e-10) << asset << " " << i;
                EXPECT_NEAR(w[i][k], dv[i][k], 1e-10) << asset << " " << i;
            }
        }
        // The float table through Osd's CPU and OpenMP evaluators and isubd's.
        const std::vector<float> control = isubd::test::Flatten(mesh.points);
        for (auto kind : {isubd::osd::EvaluatorKind::OsdCpu, isubd::osd::EvaluatorKind::OsdOmp,
                          isubd::osd::EvaluatorKind::Isubd}) {
            const isubd::osd::LimitEvaluation e =
                isubd::osd::EvaluateLimitStencils(*result.table, kind, control);
            for (int i = 0; i < table.GetNumStencils(); ++i) {
                for (int k = 0; k < 3; ++k) {
                    const double scale = 1 + std::abs(du[i][k]) + std::abs(dv[i][k]);
                    EXPECT_NEAR(e.positions[3 * i + k], p[i][k], 1e-5) << asset;
                    EXPECT_NEAR(e.du[3 * i + k], du[i][k], 1e-4 * scale) << asset;
                    EXPECT_NEAR(e.dv[3 * i + k], dv[i][k], 1e-4 * scale) << asset;
                }
            }
        }
        EXPECT_GT(3 * result.numExact, table.GetNumStencils()) << asset;
    }
}

// A mask counts as exact only where it gives the limit tangent itself, and the limit
// tangent plane at a vertex is the same whatever level it is read from: where a mask of
// level L is flagged exact, the normal equals the same vertex's normal two levels finer
// (whose masks read other vertices, made by other rules). Before the check of the
// neighbourhood's tags, masks near creased-grid.obj's crease were flagged exact and their
// normals moved by 0.9 degrees.
void ExpectExactMasksKeepTheirNormals(const isubd::stencils::Scheme& scheme, const char* name) {
    isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset(name));
    const int levels = scheme.GetArity(0) == 2 ? 2 : 1;
    auto coarse = Refiner::Create(scheme, mesh.topology);
    const std::vector<Point3d> normals = EvaluateDirect(*coarse, mesh.points, levels).normals;
    auto fine = Refiner::Create(scheme, mesh.topology);
    const std::vector<Point3d> fineNormals = EvaluateDirect(*fine, mesh.points, levels + 2).normals;
    int exact = 0;
    for (std::size_t v = 0; v < normals.size(); ++v) {
        if (scheme.GetLimitTangents(RefinerAccess::GetLevel(*coarse, levels), int(v)).exact) {
            ++exact;
            // 1e-4 degrees: acos near 1 resolves about 1e-6 degrees.
            EXPECT_LT(AngleDegrees(normals[v], fineNormals[v]), 1e-4)
                << name << ", " << scheme.GetName() << ", vertex " << v;
        }
    }
    EXPECT_GT(exact, 10) << name << ", " << scheme.GetName();
}

TEST(LimitTangents, ExactMasksGiveTheNormalsOfFinerLevels) {
    for (const char* name :
         {"creased-grid.obj", "semisharp-creases.obj", "semisharp-cubes.obj", "closed-valences.obj",
          "hole.obj", "grid-open.obj", "open-star5.obj", "fin.obj", "torus.obj", "cube.obj"}) {
        for (const auto& scheme : AnyTopologySchemes()) {
            ExpectExactMasksKeepTheirNormals(*scheme, name);
        }
    }
    // The grid schemes' masks (GetGridTangents) on the plain grids.
    for (const char* name : {"grid-open.obj", "torus.obj"}) {
        for (int arity : {2, 3}) {
            ExpectExactMasksKeepTheirNormals(*isubd::test::CreateScheme("lagrange", arity), name);
        }
    }
}
