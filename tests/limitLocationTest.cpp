// Limit stencils at arbitrary (face, s, t) (docs/limit.md, "Any (face, u, v)"): the basis
// functions against the scheme's own values and polynomial reproduction, the location
// tables against uniform refinement at grid parameters, against themselves across shared
// edges and at finer tolerances, their derivatives against central differences, and the
// evaluators against each other.

#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/shapes.h"
#include "isubd/mask/basisFunction.h"
#include "isubd/mask/lagrangeMask.h"
#include "isubd/osd/evaluator.h"
#include "isubd/stencils/kobbelt.h"
#include "isubd/stencils/lagrangeFourPoint.h"
#include "isubd/stencils/lagrangeGrid.h"
#include "isubd/stencils/limitTangents.h"
#include "isubd/topology/quadRefinement.h"

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

using isubd::far::LimitStencilTableFactory;
using isubd::far::Refiner;
using isubd::far::internal::RefinerAccess;
using isubd::mask::BasisFunction;
using isubd::mask::LagrangeMask;
using isubd::stencils::Kobbelt;
using isubd::stencils::Point3d;
using isubd::test::Asset;

namespace {

using Locations = std::vector<LimitStencilTableFactory::LocationArrayReal<double>>;

// One location per array (each its own ptex face).
struct LocationList {
    std::vector<int> faces;
    std::vector<double> s, t;

    void Add(int face, double ss, double tt) {
        faces.push_back(face);
        s.push_back(ss);
        t.push_back(tt);
    }
    Locations Arrays() const {
        Locations arrays(faces.size());
        for (std::size_t i = 0; i < faces.size(); ++i) {
            arrays[i].ptexIdx = faces[i];
            arrays[i].numLocations = 1;
            arrays[i].s = &s[i];
            arrays[i].t = &t[i];
        }
        return arrays;
    }
};

struct Evaluated {
    std::vector<Point3d> p, du, dv;
};

Evaluated Apply(const isubd::far::LimitStencilTableDouble& table, const std::vector<Point3d>& x) {
    Evaluated e;
    const int n = table.GetNumStencils();
    e.p.resize(std::size_t(n));
    e.du.resize(std::size_t(n));
    e.dv.resize(std::size_t(n));
    table.UpdateValues(x.data(), e.p.data());
    table.UpdateDerivs(x.data(), e.du.data(), e.dv.data());
    return e;
}

Evaluated Evaluate(const Refiner& refiner, const LocationList& list,
                   const std::vector<Point3d>& control, double tolerance = 1e-6,
                   LimitStencilTableFactory::LocationResult* out = nullptr) {
    LimitStencilTableFactory::LocationOptions options;
    options.tolerance = tolerance;
    options.generateDoubleTable = true;
    auto result = LimitStencilTableFactory::Create(refiner, list.Arrays(), options);
    Evaluated e = Apply(*result.tableDouble, control);
    if (out) {
        *out = std::move(result);
    }
    return e;
}

double Distance(const Point3d& a, const Point3d& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
}

Point3d Cross(const Point3d& a, const Point3d& b) {
    return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}

// A tangent mask applied to a level's points.
Point3d Apply(const isubd::stencils::TangentTerms& terms, const std::vector<Point3d>& points) {
    Point3d out{};
    for (const auto& term : terms) {
        for (int d = 0; d < 3; ++d) {
            out[d] += term.second * points[std::size_t(term.first)][d];
        }
    }
    return out;
}

Point3d Unit(const Point3d& a) {
    const double l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    return {{a[0] / l, a[1] / l, a[2] / l}};
}

// The level-L vertex at grid point (i, j) / n^L of level-0 face f, walked down the
// refinements' numbering (quadRefinement.h): cell (a, b) of a face is child a + n b in
// boustrophedon order, its corners counter-clockwise from (a, b).
int GridVertex(const Refiner& refiner, int f, int i, int j, int levels) {
    const int n = refiner.GetScheme().GetArity(0);
    if (levels == 0) {
        const int* fv = RefinerAccess::GetLevel(refiner, 0).GetFaceVertices(f);
        return i == 0 ? (j == 0 ? fv[0] : fv[3]) : (j == 0 ? fv[1] : fv[2]);
    }
    int face = f;
    for (int level = 1;; ++level) {
        const isubd::topology::QuadRefinement& r = RefinerAccess::GetRefinement(refiner, level);
        int unit = 1;
        for (int k = level; k < levels; ++k) {
            unit *= n;
        }
        if (level == levels) {
            return r.GetGridVertex(face, i, j);
        }
        const int a = std::min(i / unit, n - 1), b = std::min(j / unit, n - 1);
        i -= a * unit;
        j -= b * unit;
        face = face * n * n + b * n + (b % 2 == 0 ? a : n - 1 - a);
    }
}

// Where level-0 face f lies in ptex space: its ptex face and the map from its (sigma, tau)
// to that face's (s, t), worked from the split's corners (sub-quad c of a split quad has
// corners v_c, the midpoint of edge c, the centre, the midpoint of edge c - 1).
struct PtexOf {
    int ptex;
    double origin[2], ds[2], dt[2];
};

std::vector<PtexOf> PtexOfLevel0(const isubd::io::PolygonMesh& mesh) {
    std::vector<PtexOf> out;
    if (mesh.topology.IsAllQuads()) {
        for (int f = 0; f < mesh.GetNumFaces(); ++f) {
            out.push_back({f, {0, 0}, {1, 0}, {0, 1}});
        }
        return out;
    }
    static constexpr double kP[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    int ptex = 0;
    for (int size : mesh.topology.faceSizes) {
        for (int c = 0; c < size; ++c) {
            if (size != 4) {
                out.push_back({ptex + c, {0, 0}, {1, 0}, {0, 1}});
                continue;
            }
            const double* v = kP[c];
            const double* next = kP[(c + 1) % 4];
            const double* prev = kP[(c + 3) % 4];
            out.push_back({ptex,
                           {v[0], v[1]},
                           {(next[0] - v[0]) / 2, (next[1] - v[1]) / 2},
                           {(prev[0] - v[0]) / 2, (prev[1] - v[1]) / 2}});
        }
        ptex += size == 4 ? 1 : size;
    }
    return out;
}

// A location at every grid point (i, j) / n^levels of every level-0 face of `refiner` but
// holes, and the vertex of `uniform`'s level `levels` there.
void GridLocations(const Refiner& refiner, const Refiner& uniform, const std::vector<PtexOf>& ptex,
                   int levels, LocationList& list, std::vector<int>& expected) {
    const isubd::topology::QuadTopology& level0 = RefinerAccess::GetLevel(refiner, 0);
    int steps = 1;
    for (int k = 0; k < levels; ++k) {
        steps *= refiner.GetScheme().GetArity(0);
    }
    for (int f = 0; f < level0.GetNumFaces(); ++f) {
        if (level0.IsFaceHole(f)) {
            continue;
        }
        const PtexOf& p = ptex[std::size_t(f)];
        for (int j = 0; j <= steps; ++j) {
            for (int i = 0; i <= steps; ++i) {
                const double sigma = double(i) / steps, tau = double(j) / steps;
                list.Add(p.ptex, p.origin[0] + sigma * p.ds[0] + tau * p.dt[0],
                         p.origin[1] + sigma * p.ds[1] + tau * p.dt[1]);
                expected.push_back(GridVertex(uniform, f, i, j, levels));
            }
        }
    }
}

std::vector<std::shared_ptr<const isubd::stencils::Scheme>> Schemes() {
    using isubd::stencils::LagrangeFourPoint;
    // LagrangeGrid: the grid rules on plain grids (with their ends), the 4-point rules of any
    // topology elsewhere.
    return {std::make_shared<Kobbelt>(1.0),
            std::make_shared<LagrangeFourPoint>(LagrangeMask(3, 4), LagrangeMask(3, 4)),
            std::make_shared<isubd::stencils::LagrangeGrid>(2, 2, 4, 4)};
}

} // namespace

TEST(BasisFunction, TakesTheSchemesOwnValuesAtItsGrid) {
    const BasisFunction phi(LagrangeMask(2, 4), 10);
    double v = 0, d = 0;
    const double expected[][2] = {{0, 1},           {1, 0},          {2, 0},
                                  {-1, 0},          {0.5, 9.0 / 16}, {1.5, -1.0 / 16},
                                  {-0.5, 9.0 / 16}, {2.5, 0},        {3, 0}};
    for (const auto& e : expected) {
        phi.Evaluate(e[0], &v, &d);
        EXPECT_EQ(v, e[1]) << e[0];
    }
    // Level 2 by hand: phi(1/4) = 9/16 (phi(0) + phi(1/2)) - 1/16 (phi(-1/2) + phi(1)).
    phi.Evaluate(0.25, &v, &d);
    EXPECT_DOUBLE_EQ(v, 9.0 / 16 * (1 + 9.0 / 16) - 1.0 / 16 * (9.0 / 16));
    // The derivative at the integers is the exact mask (1, -8, 0, 8, -1)/12, reversed.
    phi.Evaluate(1, &v, &d);
    EXPECT_NEAR(d, -8.0 / 12, 1e-15);
    phi.Evaluate(-2, &v, &d);
    EXPECT_NEAR(d, -1.0 / 12, 1e-15);
}

TEST(BasisFunction, ReproducesCubicsAnywhere) {
    // Sum_i i^p phi(x - i) = x^p for p <= 3 (the 4-point rules reproduce cubics) and the
    // Hermite interpolant between nodes reproduces them too: so at any x, to rounding.
    std::mt19937 random(7);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (int arity : {2, 3, 4}) {
        const BasisFunction phi(LagrangeMask(arity, 4), isubd::mask::GetBasisDepth(arity, 4096));
        for (int trial = 0; trial < 50; ++trial) {
            const double x = uniform(random);
            for (int p = 0; p <= 3; ++p) {
                double value = 0, derivative = 0;
                for (int i = -4; i <= 5; ++i) {
                    double v = 0, d = 0;
                    phi.Evaluate(x - i, &v, &d);
                    value += std::pow(double(i), p) * v;
                    derivative += std::pow(double(i), p) * d;
                }
                EXPECT_NEAR(value, std::pow(x, p), 1e-12) << arity << " " << p << " " << x;
                EXPECT_NEAR(derivative, p == 0 ? 0.0 : p * std::pow(x, p - 1), 1e-10)
                    << arity << " " << p << " " << x;
            }
            // The shifted evaluation is the same, its weights found once.
            double values[10], derivatives[10];
            phi.EvaluateShifts(x, -4, 10, values, derivatives);
            for (int i = -4; i <= 5; ++i) {
                double v = 0, d = 0;
                phi.Evaluate(x - i, &v, &d);
                EXPECT_NEAR(values[i + 4], v, 1e-14) << arity << " " << x << " " << i;
                EXPECT_NEAR(derivatives[i + 4], d, 1e-11) << arity << " " << x << " " << i;
            }
        }
    }
}

TEST(LimitLocations, GridParametersGiveTheRefinedVerticesAndTheirNormals) {
    for (const auto& scheme : Schemes()) {
        const int n = scheme->GetArity(0);
        const int levels = n == 2 ? 2 : 1;
        for (const char* asset :
             {"closed-valences.obj", "creased-grid.obj", "open-star5.obj", "hole.obj",
              "semisharp-creases.obj", "prism-mixed.obj", "fin.obj", "bowtie.obj"}) {
            const isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset(asset));
            auto refiner = Refiner::Create(*scheme, mesh.topology);
            const std::vector<PtexOf> ptex = PtexOfLevel0(mesh);
            const isubd::topology::QuadTopology& level0 = RefinerAccess::GetLevel(*refiner, 0);
            ASSERT_EQ(ptex.size(), std::size_t(level0.GetNumFaces())) << asset;

            auto uniform = Refiner::Create(*scheme, mesh.topology);
            // Two levels more for the tangents: a vertex keeps its index in finer levels,
            // and its mask there is exact once its neighbourhood is regular far enough.
            uniform->RefineUniform(levels + 2, true);
            LocationList list;
            std::vector<int> expected;
            GridLocations(*refiner, *uniform, ptex, levels, list, expected);
            const std::vector<Point3d> points =
                isubd::test::RefineDirect(*uniform, mesh.points, levels);
            const std::vector<Point3d> finePoints =
                isubd::test::RefineDirect(*uniform, mesh.points, levels + 2);
            const Evaluated e = Evaluate(*refiner, list, mesh.points);
            const isubd::topology::QuadTopology& fine =
                RefinerAccess::GetLevel(*uniform, levels + 2);
            int normalsChecked = 0;
            for (std::size_t k = 0; k < expected.size(); ++k) {
                const int v = expected[k];
                ASSERT_LT(Distance(e.p[k], points[std::size_t(v)]), 1e-11)
                    << scheme->GetName() << " " << asset << " location " << k << " vertex " << v;
                // Where the vertex's own tangents two levels finer are exact and it is on
                // no curve, the location's normal is the vertex's.
                const isubd::stencils::LimitTangents t = scheme->GetLimitTangents(fine, v);
                bool curve = fine.IsVertexBoundary(v) || fine.GetVertexSharpness(v) > 0;
                for (int r = 0; r < fine.GetNumVertexEdges(v); ++r) {
                    curve = curve || fine.GetEdgeSharpness(fine.GetVertexEdge(v, r)) > 0;
                }
                if (!t.exact || curve) {
                    continue;
                }
                const Point3d du = Apply(t.du, finePoints), dv = Apply(t.dv, finePoints);
                const Point3d a = Unit(Cross(du, dv)), b = Unit(Cross(e.du[k], e.dv[k]));
                EXPECT_GT(a[0] * b[0] + a[1] * b[1] + a[2] * b[2], 1 - 1e-10)
                    << scheme->GetName() << " " << asset << " location " << k << " vertex " << v;
                ++normalsChecked;
            }
            EXPECT_GT(normalsChecked, 0) << asset;
        }
    }
}

// Along a regular boundary or a straight infinitely sharp crease the rules are the regular
// ones on the grid extended by point reflection through the line (docs/limit.md), so none
// of those locations is interpolated: they take the regular basis functions (at level 0, or
// some of the small 8 x 6 open grid's after descending), or stop at a vertex with exact
// masks: on the open grid every location, at
// its corners too; beside the crease of a 9 x 11 grid (away from where it meets the
// boundary) the locations on the crease and next to it. Each must be the refined vertex:
// direct refinement checks the reflection.
TEST(LimitLocations, BoundariesAndStraightCreasesTakeTheRegularBasis) {
    isubd::io::PolygonMesh creased = isubd::io::CreateGrid(9, 11);
    for (int y = 0; y < 11; ++y) {
        creased.topology.tags.creases.push_back({4 + 10 * y, 4 + 10 * (y + 1), 10.0, 0});
    }
    for (auto& p : creased.points) {
        p[2] += 0.4 * std::abs(p[0] - 4) + 0.05 * p[1] * p[1]; // a kink along the crease
    }
    isubd::io::PolygonMesh open = isubd::io::ReadMesh(Asset("grid-open.obj"));
    auto schemes = Schemes();
    schemes.push_back(std::make_shared<isubd::stencils::LagrangeGrid>(3, 3, 4, 4));
    for (const auto& scheme : schemes) {
        const int n = scheme->GetArity(0);
        const int levels = n == 2 ? 3 : 2;
        for (isubd::io::PolygonMesh* mesh : {&open, &creased}) {
            auto refiner = Refiner::Create(*scheme, mesh->topology);
            auto uniform = Refiner::Create(*scheme, mesh->topology);
            uniform->RefineUniform(levels, true);
            LocationList all, list;
            std::vector<int> allExpected, expected;
            GridLocations(*refiner, *uniform, PtexOfLevel0(*mesh), levels, all, allExpected);
            for (std::size_t k = 0; k < all.faces.size(); ++k) {
                // Faces 9 y + 3 and 9 y + 4 are beside the crease.
                const int f = all.faces[k], x = f % 9, y = f / 9;
                if (mesh == &open || ((x == 3 || x == 4) && y >= 4 && y <= 6)) {
                    list.Add(f, all.s[k], all.t[k]);
                    expected.push_back(allExpected[k]);
                }
            }
            const std::vector<Point3d> points =
                isubd::test::RefineDirect(*uniform, mesh->points, levels);
            LimitStencilTableFactory::LocationResult result;
            const Evaluated e = Evaluate(*refiner, list, mesh->points, 1e-6, &result);
            EXPECT_EQ(result.numInterpolated, 0) << scheme->GetName();
            EXPECT_EQ(result.numRegular + result.numAtVertices, int(expected.size()));
            for (std::size_t k = 0; k < expected.size(); ++k) {
                ASSERT_LT(Distance(e.p[k], points[std::size_t(expected[k])]), 1e-11)
                    << scheme->GetName() << " location " << k << " face " << list.faces[k] << " ("
                    << list.s[k] << ", " << list.t[k] << ")";
            }
        }
    }
}

// A location exactly at a vertex of a sub-face that is not regular stops there when the
// vertex's tangent masks are exact, instead of descending to the deepest level D, whose
// interpolant would give the vertex's own tangents at level D. So its derivatives must be
// those: with the ptex directions along two of the vertex's edges, a turn of 2 pi / k apart
// in the characteristic map, |du x dv| of the location is sin(2 pi / k) n^(2 D) times the
// level-D masks' |du x dv| on the directly refined points. At an irregular vertex the
// masks shrink by lambda a level, so this checks the factor (n lambda)^(D - level) too.
TEST(LimitLocations, VerticesTakeTheDeepestLevelsTangents) {
    const isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset("closed-valences.obj"));
    ASSERT_TRUE(mesh.topology.IsAllQuads());
    for (const auto& scheme : Schemes()) {
        const int n = scheme->GetArity(0);
        auto refiner = Refiner::Create(*scheme, mesh.topology);
        LocationList list;
        std::vector<int> expected;
        GridLocations(*refiner, *refiner, PtexOfLevel0(mesh), 0, list, expected);
        // A tolerance whose deepest level is small enough to refine uniformly.
        const double tolerance = std::pow(double(n), -4.5);
        LimitStencilTableFactory::LocationResult result;
        const Evaluated e = Evaluate(*refiner, list, mesh.points, tolerance, &result);
        const int deepest = result.deepestLevel;
        ASSERT_GE(deepest, 2) << scheme->GetName();
        ASSERT_LE(deepest, 4) << scheme->GetName();
        auto uniform = Refiner::Create(*scheme, mesh.topology);
        uniform->RefineUniform(deepest, true);
        const std::vector<Point3d> fine = isubd::test::RefineDirect(*uniform, mesh.points, deepest);
        const isubd::topology::QuadTopology& level = RefinerAccess::GetLevel(*uniform, deepest);
        const double scale = std::pow(double(n), 2 * deepest);
        int irregular = 0;
        for (std::size_t k = 0; k < expected.size(); ++k) {
            const int v = expected[k]; // a vertex keeps its index in finer levels
            const isubd::stencils::LimitTangents t = scheme->GetLimitTangents(level, v);
            if (!t.exact || level.IsVertexBoundary(v)) {
                continue;
            }
            const Point3d du = Apply(t.du, fine), dv = Apply(t.dv, fine);
            const int valence = level.GetNumVertexEdges(v);
            const Point3d a = Cross(du, dv), b = Cross(e.du[k], e.dv[k]);
            const double want =
                std::sin(2 * 3.14159265358979323846 / valence) * scale * Distance(a, Point3d{});
            EXPECT_NEAR(Distance(b, Point3d{}), want, 1e-9 * want)
                << scheme->GetName() << " location " << k << " vertex " << v << " valence "
                << valence;
            irregular += valence != 4 ? 1 : 0;
        }
        EXPECT_GT(irregular, 0) << scheme->GetName();
        if (n == 2) {
            EXPECT_GT(result.numAtVertices, 0) << scheme->GetName();
        }
    }
}

TEST(LimitLocations, FaceVaryingChannelsAtGridParametersAreTheRefinedValues) {
    const isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset("uv-seam.obj"));
    std::vector<Point3d> uvs;
    for (const auto& uv : mesh.uvs) {
        uvs.push_back({{uv[0], uv[1], 0.0}});
    }
    const int levels = 2;
    for (auto mode : {isubd::topology::FVarLinear::None, isubd::topology::FVarLinear::All}) {
        auto refiner = Refiner::CreateFaceVarying(Kobbelt(1.0), mesh.topology, 0, mode);
        auto uniform = Refiner::CreateFaceVarying(Kobbelt(1.0), mesh.topology, 0, mode);
        uniform->RefineUniform(levels, true);
        LocationList list;
        std::vector<int> expected;
        GridLocations(*refiner, *uniform, PtexOfLevel0(mesh), levels, list, expected);
        const std::vector<Point3d> refined = isubd::test::RefineDirect(*uniform, uvs, levels);
        const Evaluated e = Evaluate(*refiner, list, uvs);
        ASSERT_FALSE(expected.empty());
        for (std::size_t k = 0; k < expected.size(); ++k) {
            EXPECT_LT(Distance(e.p[k], refined[std::size_t(expected[k])]), 1e-11) << k;
        }
    }
}

TEST(LimitLocations, RefusesBadLocationsNamingThem) {
    const isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset("hole.obj"));
    auto refiner = Refiner::Create(Kobbelt(1.0), mesh.topology);
    const int numPtex = LimitStencilTableFactory::GetNumPtexFaces(*refiner);
    int hole = -1;
    for (int f = 0; f < numPtex; ++f) {
        hole = RefinerAccess::GetLevel(*refiner, 0).IsFaceHole(f) ? f : hole;
    }
    ASSERT_GE(hole, 0);
    const double nan = std::nan("");
    struct Case {
        int face;
        double s, t;
        const char* message;
    } cases[] = {{numPtex, 0.5, 0.5, "location array 1, location 0: ptex face"},
                 {-1, 0.5, 0.5, "out of range"},
                 {0, 1.5, 0.5, "location array 1, location 0: (s, t)"},
                 {0, 0.5, nan, "not in [0, 1]^2"},
                 {hole, 0.5, 0.5, "is a hole"}};
    for (const Case& c : cases) {
        LocationList list;
        list.Add(hole == 0 ? 1 : 0, 0.25, 0.25);
        list.Add(c.face, c.s, c.t);
        try {
            LimitStencilTableFactory::Create(*refiner, list.Arrays(), {});
            ADD_FAILURE() << c.message;
        } catch (const std::invalid_argument& error) {
            EXPECT_NE(std::string(error.what()).find(c.message), std::string::npos) << error.what();
        }
    }
}

namespace {

// Random locations on every ptex face that is not a hole.
LocationList RandomLocations(const Refiner& refiner, int count, unsigned seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const std::vector<char> holes = LimitStencilTableFactory::GetPtexFaceHoles(refiner);
    LocationList list;
    while (static_cast<int>(list.faces.size()) < count) {
        const int face = static_cast<int>(random() % unsigned(holes.size()));
        const double s = uniform(random), t = uniform(random);
        if (!holes[std::size_t(face)]) {
            list.Add(face, s, t);
        }
    }
    return list;
}

const char* const kRandomAssets[] = {"closed-valences.obj",   "open-star5.obj",  "creased-grid.obj",
                                     "semisharp-creases.obj", "prism-mixed.obj", "hole.obj"};

} // namespace

TEST(LimitLocations, AgreeAcrossSharedEdges) {
    std::mt19937 random(11);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (const char* asset :
         {"closed-valences.obj", "open-star5.obj", "creased-grid.obj", "semisharp-creases.obj"}) {
        const isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset(asset));
        auto refiner = Refiner::Create(Kobbelt(1.0), mesh.topology);
        const isubd::topology::QuadTopology& level0 = RefinerAccess::GetLevel(*refiner, 0);
        LocationList a, b;
        auto along = [](int edge, double u, LocationList& list, int face) {
            const double s[4] = {u, 1, 1 - u, 0}, t[4] = {0, u, 1, 1 - u};
            list.Add(face, s[edge], t[edge]);
        };
        for (int f = 0; f < level0.GetNumFaces(); ++f) {
            for (int k = 0; k < 4; ++k) {
                if (!level0.HasFaceNeighbor(f, k)) {
                    continue;
                }
                const double u = uniform(random);
                along(k, u, a, f);
                along(level0.GetFaceNeighborEdge(f, k), 1 - u, b, level0.GetFaceNeighbor(f, k));
            }
        }
        const Evaluated ea = Evaluate(*refiner, a, mesh.points);
        const Evaluated eb = Evaluate(*refiner, b, mesh.points);
        for (std::size_t k = 0; k < ea.p.size(); ++k) {
            EXPECT_LT(Distance(ea.p[k], eb.p[k]), 1e-6) << asset << " " << k;
        }
    }
}

TEST(LimitLocations, ConvergeAsTheToleranceFalls) {
    for (const char* asset : kRandomAssets) {
        const isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset(asset));
        auto refiner = Refiner::Create(Kobbelt(1.0), mesh.topology);
        const LocationList list = RandomLocations(*refiner, 200, 5);
        const Evaluated reference = Evaluate(*refiner, list, mesh.points, 1e-6);
        double previous = 1e300;
        for (double tolerance : {1e-2, 1e-3, 1e-4}) {
            const Evaluated e = Evaluate(*refiner, list, mesh.points, tolerance);
            double worst = 0;
            for (std::size_t k = 0; k < e.p.size(); ++k) {
                worst = std::max(worst, Distance(e.p[k], reference.p[k]));
            }
            EXPECT_LE(worst, tolerance) << asset;
            EXPECT_LE(worst, previous) << asset;
            previous = worst;
        }
    }
}

TEST(LimitLocations, DerivativesAreThoseOfThePositions) {
    const double h = 1e-5;
    for (const auto& scheme : Schemes()) {
        for (const char* asset : kRandomAssets) {
            const isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset(asset));
            auto refiner = Refiner::Create(*scheme, mesh.topology);
            const LocationList list = RandomLocations(*refiner, 100, 3);
            LocationList shifted;
            for (std::size_t k = 0; k < list.faces.size(); ++k) {
                const double s = std::min(std::max(list.s[k], h), 1 - h);
                const double t = std::min(std::max(list.t[k], h), 1 - h);
                shifted.Add(list.faces[k], s - h, t);
                shifted.Add(list.faces[k], s + h, t);
                shifted.Add(list.faces[k], s, t - h);
                shifted.Add(list.faces[k], s, t + h);
                shifted.Add(list.faces[k], s, t);
            }
            const Evaluated e = Evaluate(*refiner, shifted, mesh.points, 1e-8);
            for (std::size_t k = 0; k < list.faces.size(); ++k) {
                const std::size_t at = 5 * k;
                for (int d = 0; d < 3; ++d) {
                    const double du = (e.p[at + 1][d] - e.p[at][d]) / (2 * h);
                    const double dv = (e.p[at + 3][d] - e.p[at + 2][d]) / (2 * h);
                    const double scale = 1 + std::abs(e.du[at + 4][d]) + std::abs(e.dv[at + 4][d]);
                    EXPECT_NEAR(e.du[at + 4][d], du, 1e-3 * scale)
                        << scheme->GetName() << " " << asset << " " << k;
                    EXPECT_NEAR(e.dv[at + 4][d], dv, 1e-3 * scale)
                        << scheme->GetName() << " " << asset << " " << k;
                }
            }
        }
    }
}

TEST(LimitLocations, EvaluatorsAgreeOnTheTable) {
    const isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset("closed-valences.obj"));
    auto refiner = Refiner::Create(Kobbelt(1.0), mesh.topology);
    const LocationList list = RandomLocations(*refiner, 300, 9);
    LimitStencilTableFactory::LocationResult result;
    const Evaluated reference = Evaluate(*refiner, list, mesh.points, 1e-6, &result);
    EXPECT_GT(result.numRegular, 0);
    EXPECT_EQ(result.numRegular + result.numAtVertices + result.numInterpolated, 300);
    const std::vector<float> control = isubd::test::Flatten(mesh.points);
    for (auto kind : {isubd::osd::EvaluatorKind::OsdCpu, isubd::osd::EvaluatorKind::OsdOmp,
                      isubd::osd::EvaluatorKind::Isubd}) {
        const isubd::osd::LimitEvaluation e =
            isubd::osd::EvaluateLimitStencils(*result.table, kind, control);
        for (std::size_t i = 0; i < reference.p.size(); ++i) {
            for (int k = 0; k < 3; ++k) {
                const double scale =
                    1 + std::abs(reference.du[i][k]) + std::abs(reference.dv[i][k]);
                EXPECT_NEAR(e.positions[3 * i + k], reference.p[i][k], 1e-5);
                EXPECT_NEAR(e.du[3 * i + k], reference.du[i][k], 1e-4 * scale);
                EXPECT_NEAR(e.dv[3 * i + k], reference.dv[i][k], 1e-4 * scale);
            }
        }
    }
}
