// Curve refinement against independent derivations: the mask formula (2.1), polynomial
// reproduction in exact arithmetic, and the 6-point ternary end rules of math.md section 5.

#include "isubd/mask/lagrangeMask.h"
#include "isubd/stencils/lagrangeCurve.h"
#include "isubd/stencils/point.h"
#include "isubd/stencils/sparseStencil.h"

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using isubd::mask::LagrangeMask;
using isubd::mask::Rational;
using isubd::stencils::EndMode;
using isubd::stencils::LagrangeCurve;
using isubd::stencils::Point;
using isubd::stencils::SparseStencil;
using isubd::test::Power;
using isubd::test::Q;

namespace {

using ExactValue = Point<Rational, 1>;

// Samples of p(t) = (t - 1/3)^degree at t = 0, h, 2h, ... (a shifted monomial, so that
// lower powers are present as well).
std::vector<ExactValue> Samples(int count, int degree, const Rational& h = 1) {
    std::vector<ExactValue> v(count);
    for (int i = 0; i < count; ++i) {
        v[i][0] = Power(h * i - Q(1, 3), degree);
    }
    return v;
}

// Refines `levels` times in exact arithmetic.
std::vector<ExactValue> RefineExact(const LagrangeCurve<Rational>& curve, std::vector<ExactValue> v,
                                    bool closed, int levels) {
    for (int l = 0; l < levels; ++l) {
        std::vector<ExactValue> out(curve.GetNumRefinedPoints(static_cast<int>(v.size()), closed));
        curve.Refine(v.data(), static_cast<int>(v.size()), closed, out.data());
        v.swap(out);
    }
    return v;
}

// Exact stencils of one level over the control points.
std::vector<SparseStencil<Rational>> StencilsExact(const LagrangeCurve<Rational>& curve, int count,
                                                   bool closed) {
    std::vector<SparseStencil<Rational>> control(count);
    for (int i = 0; i < count; ++i) {
        control[i] = SparseStencil<Rational>::Control(i);
    }
    std::vector<SparseStencil<Rational>> out(curve.GetNumRefinedPoints(count, closed));
    curve.Refine(control.data(), count, closed, out.data());
    for (auto& s : out) {
        s.Finalize();
    }
    return out;
}

} // namespace

TEST(LagrangeCurve, ClosedPolygonFollowsTheMaskFormula) {
    // f^{k+1}_{ni+s} = sum_j a_{nj+s} f^k_{i-j} (the paper's (2.1)), indices mod M.
    for (int n = 2; n <= 4; ++n) {
        for (int N = 0; N <= 2; ++N) {
            LagrangeMask m(n, 2 * N + 4);
            LagrangeCurve<Rational> curve(m);
            const int M = 11;
            std::vector<ExactValue> f(M);
            for (int i = 0; i < M; ++i) {
                f[i][0] = Q(i * i * 7 % 13 - 6, 5); // arbitrary data
            }
            std::vector<ExactValue> refined = RefineExact(curve, f, true, 1);
            ASSERT_EQ(refined.size(), static_cast<std::size_t>(n * M));
            for (int i = 0; i < M; ++i) {
                for (int s = 0; s < n; ++s) {
                    Rational expected = 0;
                    for (int j = -N - 3; j <= N + 3; ++j) {
                        expected += m.GetCoefficient(n * j + s) * f[((i - j) % M + M) % M][0];
                    }
                    ASSERT_EQ(refined[n * i + s][0], expected) << n << " " << N << " " << i;
                }
            }
        }
    }
}

TEST(LagrangeCurve, InterpolatesTheCoarsePoints) {
    LagrangeCurve<Rational> curve(LagrangeMask(3, 6), EndMode::Polynomial);
    std::vector<ExactValue> f = Samples(9, 5);
    std::vector<ExactValue> once = RefineExact(curve, f, false, 1);
    for (int i = 0; i < 9; ++i) {
        EXPECT_EQ(once[3 * i][0], f[i][0]);
    }
}

TEST(LagrangeCurve, PaperEndsReproduceLinearFunctionsOnly) {
    for (int n = 2; n <= 4; ++n) {
        for (int N = 0; N <= 2; ++N) {
            LagrangeCurve<Rational> curve(LagrangeMask(n, 2 * N + 4), EndMode::Paper);
            const int M = N + 3;
            Rational h = 1, finest = Power(Q(1, n), 2);
            std::vector<ExactValue> line = RefineExact(curve, Samples(M, 1, h), false, 2);
            for (std::size_t i = 0; i < line.size(); ++i) {
                ASSERT_EQ(line[i][0], finest * static_cast<long>(i) - Q(1, 3)) << i;
            }
            // Quadratics are not reproduced next to the ends: O(h^2) accuracy only.
            std::vector<ExactValue> quad = RefineExact(curve, Samples(M, 2, h), false, 1);
            Rational t = Q(1, n) - Q(1, 3);
            EXPECT_NE(quad[1][0], t * t) << n << " " << N;
        }
    }
}

TEST(LagrangeCurve, PolynomialEndsReproduceDegree2NPlus1UpToTheEnds) {
    for (int n = 2; n <= 4; ++n) {
        for (int N = 0; N <= 2; ++N) {
            LagrangeCurve<Rational> curve(LagrangeMask(n, 2 * N + 4), EndMode::Polynomial);
            const int M = 2 * N + 3;
            for (int degree = 0; degree <= 2 * N + 1; ++degree) {
                std::vector<ExactValue> r = RefineExact(curve, Samples(M, degree), false, 2);
                Rational h = Power(Q(1, n), 2);
                for (std::size_t i = 0; i < r.size(); ++i) {
                    ASSERT_EQ(r[i][0], Power(h * static_cast<long>(i) - Q(1, 3), degree))
                        << "n=" << n << " N=" << N << " degree=" << degree << " i=" << i;
                }
            }
            // Degree 2N+2 fails at the first new point.
            std::vector<ExactValue> r = RefineExact(curve, Samples(M, 2 * N + 2), false, 1);
            EXPECT_NE(r[1][0], Power(Q(1, n) - Q(1, 3), 2 * N + 2));
        }
    }
}

TEST(LagrangeCurve, SixPointTernaryPaperEndRulesOfMathSection5) {
    LagrangeCurve<Rational> curve(LagrangeMask(3, 6), EndMode::Paper);
    std::vector<SparseStencil<Rational>> s = StencilsExact(curve, 8, false);
    auto expect = [&](int point, std::vector<long> weights) {
        for (std::size_t k = 0; k < weights.size(); ++k) {
            EXPECT_EQ(s[point].GetWeight(static_cast<int>(k)), Q(weights[k], 729))
                << "f_" << point << " weight of f_" << k;
        }
        EXPECT_EQ(s[point].GetEntries().size(),
                  static_cast<std::size_t>(std::count_if(weights.begin(), weights.end(),
                                                         [](long w) { return w != 0; })));
    };
    expect(1, {436, 350, -64, 7});
    expect(2, {182, 616, -77, 8});
    expect(4, {-54, 552, 280, -56, 7});
    expect(5, {-42, 273, 560, -70, 8});
    // The far end is the mirror image.
    const int last = 3 * 7;
    EXPECT_EQ(s[last - 1].GetWeight(7), Q(436, 729));
    EXPECT_EQ(s[last - 1].GetWeight(4), Q(7, 729));
}

TEST(LagrangeCurve, PaperAuxiliaryPointsOnceEqualsEveryLevel) {
    // math.md section 5: defining f_{-m} = 2 f_0 - f_m once on the coarsest polygon equals
    // redefining it at every level. "Once" is emulated by extending the polygon far enough
    // by odd reflection and refining it as a longer polygon.
    for (int n = 2; n <= 3; ++n) {
        for (int N = 0; N <= 2; ++N) {
            LagrangeCurve<Rational> curve(LagrangeMask(n, 2 * N + 4), EndMode::Paper);
            const int M = 8, pad = 6;
            std::vector<ExactValue> f(M);
            for (int i = 0; i < M; ++i) {
                f[i][0] = Q((i * 5 + 3) % 7, 3);
            }
            std::vector<ExactValue> extended(M + 2 * pad);
            for (int i = -pad; i < M + pad; ++i) {
                Rational value = i < 0    ? 2 * f[0][0] - f[-i][0]
                                 : i >= M ? 2 * f[M - 1][0] - f[2 * (M - 1) - i][0]
                                          : f[i][0];
                extended[i + pad][0] = value;
            }
            std::vector<ExactValue> perLevel = RefineExact(curve, f, false, 2);
            std::vector<ExactValue> once = RefineExact(curve, extended, false, 2);
            for (std::size_t i = 0; i < perLevel.size(); ++i) {
                ASSERT_EQ(perLevel[i][0], once[i + pad * n * n][0]) << n << " " << N << " " << i;
            }
        }
    }
}

TEST(LagrangeCurve, PointsAndStencilsAgree) {
    // The same rules run on positions and on stencils (the point facade).
    for (EndMode ends : {EndMode::Paper, EndMode::Polynomial}) {
        for (bool closed : {false, true}) {
            LagrangeCurve<double> curve(LagrangeMask(3, 6), ends);
            const int M = 7, levels = 3;
            std::vector<Point<double>> points(M);
            std::vector<SparseStencil<double>> stencils(M);
            for (int i = 0; i < M; ++i) {
                points[i] = {{std::cos(i * 0.9), std::sin(i * 1.3), 0.1 * i * i}};
                stencils[i] = SparseStencil<double>::Control(i);
            }
            const std::vector<Point<double>> control = points;
            for (int l = 0; l < levels; ++l) {
                int count = static_cast<int>(points.size());
                std::vector<Point<double>> p(curve.GetNumRefinedPoints(count, closed));
                std::vector<SparseStencil<double>> s(p.size());
                curve.Refine(points.data(), count, closed, p.data());
                curve.Refine(stencils.data(), count, closed, s.data());
                for (auto& st : s) {
                    st.Finalize();
                }
                points.swap(p);
                stencils.swap(s);
            }
            ASSERT_EQ(points.size(), stencils.size());
            for (std::size_t i = 0; i < points.size(); ++i) {
                Point<double> q;
                q.Clear();
                double sum = 0;
                for (const auto& e : stencils[i].GetEntries()) {
                    q.AddWithWeight(control[e.first], e.second);
                    sum += e.second;
                }
                EXPECT_NEAR(sum, 1.0, 1e-12);
                for (int c = 0; c < 3; ++c) {
                    ASSERT_NEAR(q[c], points[i][c], 1e-12) << i;
                }
            }
        }
    }
}

TEST(LagrangeCurve, RefusesTooFewPoints) {
    LagrangeCurve<double> paper(LagrangeMask(2, 8), EndMode::Paper); // N = 2
    LagrangeCurve<double> poly(LagrangeMask(2, 8), EndMode::Polynomial);
    EXPECT_EQ(paper.GetMinNumPoints(false), 4); // N+2
    EXPECT_EQ(poly.GetMinNumPoints(false), 6);  // 2N+2
    EXPECT_EQ(LagrangeCurve<double>(LagrangeMask(2, 4)).GetMinNumPoints(false), 2);
    EXPECT_THROW(paper.CheckNumPoints(3, false), std::invalid_argument);
    EXPECT_THROW(poly.CheckNumPoints(5, false), std::invalid_argument);
    EXPECT_NO_THROW(poly.CheckNumPoints(6, false));
    EXPECT_THROW(paper.CheckNumPoints(2, true), std::invalid_argument);
    // The names the tools parse (tools::GetEndModeNames(); cliTest checks that --ends refuses
    // any other name).
    EXPECT_STREQ(isubd::stencils::GetEndModeName(EndMode::Polynomial), "polynomial");
    EXPECT_STREQ(isubd::stencils::GetEndModeName(EndMode::Paper), "paper");
}
