// The exact masks against independent derivations: the reference masks of docs/math.md
// section 3, the paper's worked examples as corrected, polynomial reproduction, symmetry,
// and the closed form.

#include "isubd/mask/lagrangeMask.h"

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <stdexcept>

using isubd::mask::ClosedFormCoefficient;
using isubd::mask::LagrangeMask;
using isubd::mask::Rational;
using isubd::test::Q;

namespace {

// Integer numerators over a common denominator, as the paper prints rules.
std::vector<Rational> Over(const std::vector<long>& numerators, long den) {
    std::vector<Rational> out;
    out.reserve(numerators.size());
    for (long n : numerators) {
        out.push_back(Q(n, den));
    }
    return out;
}

// Outer product u (x) v: the tensor-product weight of f_{i+mu, j+nu} is u[mu] v[nu];
// row index = nu (the j direction), column = mu.
std::vector<std::vector<Rational>> Outer(const std::vector<Rational>& u,
                                         const std::vector<Rational>& v) {
    std::vector<std::vector<Rational>> m(v.size(), std::vector<Rational>(u.size()));
    for (std::size_t r = 0; r < v.size(); ++r) {
        for (std::size_t c = 0; c < u.size(); ++c) {
            m[r][c] = u[c] * v[r];
        }
    }
    return m;
}

std::vector<std::vector<Rational>> Matrix(const std::vector<std::vector<long>>& rows, long den) {
    std::vector<std::vector<Rational>> m;
    m.reserve(rows.size());
    for (auto& row : rows) {
        m.push_back(Over(row, den));
    }
    return m;
}

} // namespace

TEST(LagrangeMask, ReferenceMasksOfMathSection3) {
    EXPECT_EQ(LagrangeMask(2, 4).GetRule(1), Over({-1, 9, 9, -1}, 16));
    EXPECT_EQ(LagrangeMask(2, 6).GetRule(1), Over({3, -25, 150, 150, -25, 3}, 256));
    LagrangeMask ternary(3, 4);
    EXPECT_EQ(ternary.GetRule(1), Over({-5, 60, 30, -4}, 81));
    EXPECT_EQ(ternary.GetRule(2), Over({-4, 30, 60, -5}, 81));
    EXPECT_EQ(LagrangeMask(4, 4).GetRule(1), Over({-7, 105, 35, -5}, 128));
    // Vertex rules are interpolatory by default.
    for (int n = 2; n <= 4; ++n) {
        LagrangeMask m(n, 6);
        EXPECT_EQ(m.GetRule(0), Over({0, 0, 1, 0, 0, 0}, 1));
    }
}

TEST(LagrangeMask, BinaryFourPointWithTension) {
    // (3.13): weights (-omega, 8+omega, 8+omega, -omega)/16 for the free parameter
    // a_3 = -omega/16, and the form (1/2 + w)(f_i + f_i+1) - w(f_i-1 + f_i+2).
    for (long omega : {0L, 1L, 2L, -3L}) {
        LagrangeMask m(2, 4, {Q(-omega, 16)});
        EXPECT_EQ(m.GetRule(1), Over({-omega, 8 + omega, 8 + omega, -omega}, 16)) << omega;
        EXPECT_EQ(m.GetCoefficient(3), Q(-omega, 16));
        EXPECT_FALSE(m.HasDefaultTension());
    }
    EXPECT_EQ(LagrangeMask(2, 4, {Q(-1, 16)}).GetRule(1), LagrangeMask(2, 4).GetRule(1));
}

TEST(LagrangeMask, PaperExample3_10TensorBinaryFourPoint) {
    std::vector<Rational> u = LagrangeMask(2, 4).GetRule(1);
    auto face = Outer(u, u);
    EXPECT_EQ(face,
              Matrix({{1, -9, -9, 1}, {-9, 81, 81, -9}, {-9, 81, 81, -9}, {1, -9, -9, 1}}, 256));
}

TEST(LagrangeMask, PaperExamples3_14And3_15KobbeltTension) {
    // (3.14) edge points and (3.15) face point with the 1/256 over the whole bracket.
    const long omega = 2;
    LagrangeMask m(2, 4, {Q(-omega, 16)});
    const std::vector<Rational>& u = m.GetRule(1);
    const long a = omega * omega, b = -omega * (8 + omega), c = (8 + omega) * (8 + omega);
    EXPECT_EQ(Outer(u, u), Matrix({{a, b, b, a}, {b, c, c, b}, {b, c, c, b}, {a, b, b, a}}, 256));
    // The edge rules are the 1-D rule along either axis (tensor with the vertex rule).
    const std::vector<Rational>& vertex = m.GetRule(0);
    auto edge = Outer(u, vertex);
    EXPECT_EQ(edge[1], Over({-omega, 8 + omega, 8 + omega, -omega}, 16));
}

TEST(LagrangeMask, PaperExample3_19TensorTernaryFourPointCorrected) {
    LagrangeMask m(3, 4);
    const std::vector<Rational>& u1 = m.GetRule(1);
    const std::vector<Rational>& u2 = m.GetRule(2);
    const std::vector<Rational>& u0 = m.GetRule(0);
    // f_{3i+1,3j+1} as corrected (math.md section 6): rows j-1..j+2, columns i-1..i+2.
    EXPECT_EQ(Outer(u1, u1), Matrix({{25, -300, -150, 20},
                                     {-300, 3600, 1800, -240},
                                     {-150, 1800, 900, -120},
                                     {20, -240, -120, 16}},
                                    6561));
    // f_{3i+2,3j+1}, f_{3i+1,3j+2} and f_{3i+2,3j+2} as printed (they are right).
    EXPECT_EQ(Outer(u2, u1), Matrix({{20, -150, -300, 25},
                                     {-240, 1800, 3600, -300},
                                     {-120, 900, 1800, -150},
                                     {16, -120, -240, 20}},
                                    6561));
    EXPECT_EQ(Outer(u1, u2), Matrix({{20, -240, -120, 16},
                                     {-150, 1800, 900, -120},
                                     {-300, 3600, 1800, -240},
                                     {25, -300, -150, 20}},
                                    6561));
    EXPECT_EQ(Outer(u2, u2), Matrix({{16, -120, -240, 20},
                                     {-120, 900, 1800, -150},
                                     {-240, 1800, 3600, -300},
                                     {20, -150, -300, 25}},
                                    6561));
    // Edge points f_{3i+1,3j} and f_{3i,3j+1}: the 1-D rule in each direction.
    EXPECT_EQ(Outer(u1, u0)[1], Over({-5, 60, 30, -4}, 81));
    auto across = Outer(u0, u1);
    for (int r = 0; r < 4; ++r) {
        EXPECT_EQ(across[r][1], Over({-5, 60, 30, -4}, 81)[r]);
    }
}

TEST(LagrangeMask, DefaultTensionReproducesDegreeExactly2NPlus3) {
    for (int n = 2; n <= 6; ++n) {
        for (int N = 0; N <= 3; ++N) {
            LagrangeMask m(n, 2 * N + 4);
            EXPECT_EQ(m.GetReproductionDegree(), 2 * N + 3) << "n=" << n << " N=" << N;
            // Independent check of the failure at 2N+4: the rule for s = 1 on x^(2N+4).
            const Rational x(1, n);
            Rational value = 0, expected = 1;
            for (int mu = m.GetFirstNode(); mu <= m.GetLastNode(); ++mu) {
                Rational p = 1;
                for (int d = 0; d < 2 * N + 4; ++d) {
                    p *= mu;
                }
                value += m.GetWeight(1, mu) * p;
            }
            for (int d = 0; d < 2 * N + 4; ++d) {
                expected *= x;
            }
            EXPECT_NE(value, expected);
        }
    }
}

TEST(LagrangeMask, OtherTensionsAndVertexParameterKeepDegree2NPlus1) {
    for (int n = 2; n <= 5; ++n) {
        for (int N = 0; N <= 2; ++N) {
            std::vector<Rational> tensions;
            for (int s = 1; s < n; ++s) {
                tensions.push_back(Q(-s, 7 * n)); // arbitrary, not the Lagrange value
            }
            LagrangeMask tensioned(n, 2 * N + 4, tensions);
            EXPECT_EQ(tensioned.GetReproductionDegree(), 2 * N + 1) << n << " " << N;
            LagrangeMask approximating(n, 2 * N + 4, {}, Q(1, 100));
            EXPECT_EQ(approximating.GetReproductionDegree(), 2 * N + 1) << n << " " << N;
            EXPECT_FALSE(approximating.IsInterpolatory());
            EXPECT_TRUE(tensioned.SatisfiesSumRule());
            EXPECT_TRUE(approximating.SatisfiesSumRule());
        }
    }
}

TEST(LagrangeMask, SymmetricWithSupportAndSymbol) {
    for (int n = 2; n <= 6; ++n) {
        for (int N = 0; N <= 3; ++N) {
            LagrangeMask m(n, 2 * N + 4);
            EXPECT_TRUE(m.IsSymmetric());
            EXPECT_TRUE(m.SatisfiesSumRule());
            int reach = n * (N + 2) - 1;
            EXPECT_EQ(m.GetSupport(), std::make_pair(-reach, reach)) << n << " " << N;
            EXPECT_EQ(m.GetSymbol().Evaluate(1), n); // a(1) = n
            // Sum rules: a(z) vanishes at the non-trivial n-th roots of unity; for n = 2
            // this is a(-1) = 0.
            if (n == 2) {
                EXPECT_EQ(m.GetSymbol().Evaluate(-1), 0);
            }
        }
    }
    // Arbitrary tensions keep the mask symmetric: a_k = a_-k (w_N+2(s) = A_{n-s}).
    LagrangeMask m(3, 6, {Q(1, 50), Q(-3, 70)});
    EXPECT_TRUE(m.IsSymmetric());
    EXPECT_EQ(m.GetWeight(1, -2), Q(1, 50));
    EXPECT_EQ(m.GetWeight(1, 3), Q(-3, 70));
    EXPECT_EQ(m.GetWeight(2, -2), Q(-3, 70));
    EXPECT_EQ(m.GetWeight(2, 3), Q(1, 50));
}

TEST(LagrangeMask, ClosedFormAgreesWithConstruction) {
    for (int n = 2; n <= 6; ++n) {
        for (int N = 0; N <= 4; ++N) {
            LagrangeMask def(n, 2 * N + 4);
            std::vector<Rational> tensions;
            for (int s = 1; s < n; ++s) {
                tensions.push_back(Q(s * s - 5, 64 * n));
            }
            const Rational v = Q(1, 1000);
            LagrangeMask user(n, 2 * N + 4, tensions, v);
            int reach = n * (N + 2) + 1;
            for (int k = -reach; k <= reach; ++k) {
                ASSERT_EQ(ClosedFormCoefficient(n, N, k), def.GetCoefficient(k))
                    << "n=" << n << " N=" << N << " k=" << k;
                ASSERT_EQ(ClosedFormCoefficient(n, N, k, tensions, v), user.GetCoefficient(k))
                    << "n=" << n << " N=" << N << " k=" << k;
            }
            // The default free parameter is the (2N+4)-point Lagrange weight of node -N-1.
            EXPECT_EQ(LagrangeMask::GetDefaultTensions(n, N), def.GetTensions());
        }
    }
}

TEST(LagrangeMask, LargeMasksStayExact) {
    // n = 16, N = 8: denominators far beyond 64 bits.
    LagrangeMask m(16, 20);
    EXPECT_TRUE(m.SatisfiesSumRule());
    EXPECT_TRUE(m.IsSymmetric());
    EXPECT_EQ(m.GetReproductionDegree(), 19);
    EXPECT_GE(msb(denominator(m.GetWeight(1, -9))), 64u); // more than 64 bits
    for (int k : {1, 7, 16, 33, 100, 150, 159}) {
        EXPECT_EQ(ClosedFormCoefficient(16, 8, k), m.GetCoefficient(k)) << k;
    }
    // The double rule is the exact one correctly rounded, and still sums to 1 closely.
    std::vector<double> d = m.GetRuleAs<double>(5);
    double sum = 0;
    for (double w : d) {
        sum += w;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    std::vector<float> f = m.GetRuleAs<float>(5);
    EXPECT_EQ(f.size(), 20u);
}

TEST(LagrangeMask, RefusesBadParameters) {
    EXPECT_THROW(LagrangeMask(1, 4), std::invalid_argument);
    EXPECT_THROW(LagrangeMask(2, 5), std::invalid_argument);
    EXPECT_THROW(LagrangeMask(2, 2), std::invalid_argument);
    EXPECT_THROW(LagrangeMask(3, 4, {Q(1, 10)}), std::invalid_argument); // needs 2 tensions
    EXPECT_THROW(LagrangeMask(LagrangeMask::kMaxArity + 1, 4), std::invalid_argument);
}

TEST(LagrangeMask, ResolveTensionsValidatesSymmetry) {
    using isubd::mask::ResolveTensions;
    EXPECT_EQ(ResolveTensions(3, {{Q(1, 10)}, {Q(1, 20)}}),
              (std::vector<Rational>{Q(1, 10), Q(1, 20)}));
    // A_1:B_1 with B_1 = A_2 is consistent.
    EXPECT_EQ(ResolveTensions(3, {{Q(1, 10), Q(1, 20)}, {Q(1, 20)}}),
              (std::vector<Rational>{Q(1, 10), Q(1, 20)}));
    EXPECT_THROW(ResolveTensions(3, {{Q(1, 10), Q(1, 30)}, {Q(1, 20)}}), std::invalid_argument);
    EXPECT_THROW(ResolveTensions(3, {{Q(1, 10)}}), std::invalid_argument);
    EXPECT_THROW(ResolveTensions(2, {{}}), std::invalid_argument);
}
