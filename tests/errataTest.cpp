// One test per line of the errata table (docs/errata.md, after docs/math.md section 6).
//
// Each test implements the formula as the seed paper (Khan, Batool, Mukhtar 2014) prints
// it and shows that it disagrees with an independent, first-principles value; then it
// implements the corrected formula and shows exact agreement. All arithmetic is exact
// (GMP rationals). The references are built here from the Lagrange basis (a direct
// product formula), polynomial reproduction, central differences and the literal
// numbers of docs/math.md; the library (LagrangeMask, ClosedFormCoefficient,
// LagrangeCurve) is only cross-checked against them.

#include "isubd/mask/lagrangeMask.h"
#include "isubd/mask/laurentPolynomial.h"
#include "isubd/mask/rational.h"
#include "isubd/stencils/lagrangeCurve.h"
#include "isubd/stencils/sparseStencil.h"

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <map>
#include <utility>
#include <vector>

namespace {

using isubd::mask::ClosedFormCoefficient;
using isubd::mask::LagrangeMask;
using isubd::mask::LagrangeWeights;
using isubd::mask::LaurentPolynomial;
using isubd::mask::ParseRational;
using isubd::mask::Rational;
using isubd::test::Power;
using isubd::test::Q;

using Vec = std::vector<Rational>;
/// 2-D rule: M[mu - first1][nu - first2] is the weight of f_{i+mu, j+nu}.
using Mat = std::vector<Vec>;
/// Sparse mask or stencil: key -> value, absent keys are 0.
using Sparse = std::map<int, Rational>;
using Poly1 = std::function<Rational(const Rational&)>;
using Poly2 = std::function<Rational(const Rational&, const Rational&)>;

// ---------------------------------------------------------------------------------------
// Exact helpers

Rational Fact(int k) {
    Rational r = 1;
    for (int i = 2; i <= k; ++i) {
        r *= i;
    }
    return r;
}

/// (-1)^e for any integer e (negative exponents included, as the paper writes them).
int MinusOne(int e) {
    return e % 2 == 0 ? 1 : -1;
}

Rational At(const Sparse& a, int k) {
    auto it = a.find(k);
    return it == a.end() ? Rational(0) : it->second;
}

/// Drops exact zeros so that two sparse maps compare by their non-zero entries.
Sparse Clean(const Sparse& a) {
    Sparse out;
    for (const auto& e : a) {
        if (e.second != 0) {
            out.emplace(e.first, e.second);
        }
    }
    return out;
}

Rational Sum(const Vec& w) {
    Rational s = 0;
    for (const Rational& x : w) {
        s += x;
    }
    return s;
}

Rational Sum(const Mat& m) {
    Rational s = 0;
    for (const Vec& row : m) {
        s += Sum(row);
    }
    return s;
}

Rational Sum(const Sparse& a) {
    Rational s = 0;
    for (const auto& e : a) {
        s += e.second;
    }
    return s;
}

/// sum_k w[k] p(first + k): a 1-D rule applied to samples of p at its nodes.
Rational Apply(const Vec& w, int first, const Poly1& p) {
    Rational value = 0;
    for (int k = 0; k < static_cast<int>(w.size()); ++k) {
        value += w[k] * p(Rational(first + k));
    }
    return value;
}

/// sum_k S[k] p(k): a stencil on f_0, f_1, ... applied to samples of p.
Rational Apply(const Sparse& stencil, const Poly1& p) {
    Rational value = 0;
    for (const auto& e : stencil) {
        value += e.second * p(Rational(e.first));
    }
    return value;
}

/// sum_{mu,nu} M[mu][nu] p(mu, nu).
Rational Apply(const Mat& m, int first1, int first2, const Poly2& p) {
    Rational value = 0;
    for (int a = 0; a < static_cast<int>(m.size()); ++a) {
        for (int b = 0; b < static_cast<int>(m[a].size()); ++b) {
            value += m[a][b] * p(Rational(first1 + a), Rational(first2 + b));
        }
    }
    return value;
}

/// True when the rule maps samples of t^d at its nodes to x^d for every d <= degree.
bool Reproduces(const Vec& w, int first, const Rational& x, int degree) {
    for (int d = 0; d <= degree; ++d) {
        if (Apply(w, first, [d](const Rational& t) { return Power(t, d); }) != Power(x, d)) {
            return false;
        }
    }
    return true;
}

Mat Outer(const Vec& u, const Vec& w) {
    Mat m(u.size(), Vec(w.size()));
    for (std::size_t a = 0; a < u.size(); ++a) {
        for (std::size_t b = 0; b < w.size(); ++b) {
            m[a][b] = u[a] * w[b];
        }
    }
    return m;
}

/// One printed term c f_{i+di, j+dj} of a 2-D rule.
struct Term {
    Rational c;
    int di;
    int dj;
};

/// A 4x4 rule on offsets -1..2 from printed terms, each coefficient times scale.
/// Terms on the same point add up.
Mat FromTerms(const std::vector<Term>& terms, const Rational& scale) {
    Mat m(4, Vec(4));
    for (const Term& t : terms) {
        m[t.di + 1][t.dj + 1] += t.c * scale;
    }
    return m;
}

// ---------------------------------------------------------------------------------------
// First-principles references

/// The paper's (2.3): prod_{i = first, i != mu}^{last} (x - i) / (mu - i).
Rational ProductBasis(int first, int last, int mu, const Rational& x) {
    Rational r = 1;
    for (int i = first; i <= last; ++i) {
        if (i != mu) {
            r *= (x - i) / Rational(mu - i);
        }
    }
    return r;
}

/// Coefficients of the central difference of order 2N+2 on nodes -N-1 .. N+1, built by
/// repeated differencing: (1, -1) convolved with itself 2N+2 times.
Vec CentralDifference(int N) {
    Vec c{Rational(1)};
    for (int r = 0; r < 2 * N + 2; ++r) {
        Vec next(c.size() + 1);
        for (std::size_t k = 0; k < c.size(); ++k) {
            next[k] += c[k];
            next[k + 1] -= c[k];
        }
        c = next;
    }
    return c;
}

/// Reference rule of shift s on nodes -N-1 .. N+2: for s >= 1 the full (2N+4)-point
/// Lagrange rule at s/n; for s = 0, f_i + v delta^{2N+2} f_i.
Vec ReferenceRule(int n, int N, int s, const Rational& v = 0) {
    if (s > 0) {
        return LagrangeWeights(-N - 1, N + 2, Q(s, n));
    }
    Vec rule(2 * N + 4);
    Vec c = CentralDifference(N);
    for (int k = 0; k < 2 * N + 3; ++k) {
        rule[k] = v * c[k];
    }
    rule[N + 1] += 1; // node 0
    return rule;
}

/// docs/math.md section 2 with free outer weights A_1 .. A_{n-1}: the inner weights
/// correct the (2N+2)-point Lagrange rule so that degree 2N+1 is still reproduced.
Vec ConstructedRule(int n, int N, const Vec& A, int s) {
    Vec rule(2 * N + 4);
    const Rational& left = A[s - 1];
    const Rational& right = A[n - s - 1];
    rule.front() = left;
    rule.back() = right;
    Vec inner = LagrangeWeights(-N, N + 1, Q(s, n));
    Vec atLeft = LagrangeWeights(-N, N + 1, Rational(-N - 1));
    Vec atRight = LagrangeWeights(-N, N + 1, Rational(N + 2));
    for (int k = 0; k < 2 * N + 2; ++k) {
        rule[k + 1] = inner[k] - left * atLeft[k] - right * atRight[k];
    }
    return rule;
}

/// The mask of a set of rules: a_{s - n mu} = w_mu(s) (the paper's (2.1)).
Sparse MaskFromRules(int n, int N, const std::function<Vec(int)>& rule) {
    Sparse a;
    for (int s = 0; s < n; ++s) {
        Vec w = rule(s);
        for (int mu = -N - 1; mu <= N + 2; ++mu) {
            if (w[mu + N + 1] != 0) {
                a[s - n * mu] = w[mu + N + 1];
            }
        }
    }
    return a;
}

Sparse ReferenceMask(int n, int N, const Rational& v = 0) {
    return MaskFromRules(n, N, [&](int s) { return ReferenceRule(n, N, s, v); });
}

// ---------------------------------------------------------------------------------------
// The pieces of the paper's (2.5) / (3.4) / (3.5), printed and corrected

/// Denominator of xi1, shared by the printed and the corrected form:
/// n^{2N+1} (-1)^{-j+N-1} (s + n j) (N-j)! (N+1+j)!.
Rational Xi1Denominator(int N, int j, int n, int s) {
    return Power(Rational(n), 2 * N + 1) * MinusOne(-j + N - 1) * (s + n * j) * Fact(N - j) *
           Fact(N + 1 + j);
}

/// Corrected xi1: prod_{b=-N-1}^{N} (n b + s) over the denominator.
Rational Xi1(int N, int j, int n, int s) {
    Rational num = 1;
    for (int b = -N - 1; b <= N; ++b) {
        num *= n * b + s;
    }
    return num / Xi1Denominator(N, j, n, s);
}

/// Printed xi1: prod_{b=-N-1}^{N} (n i + s); the factor does not depend on b. The paper
/// leaves i unbound here, so it is a parameter.
Rational PrintedXi1(int N, int j, int n, int s, int i) {
    Rational num = 1;
    for (int b = -N - 1; b <= N; ++b) {
        num *= n * i + s;
    }
    return num / Xi1Denominator(N, j, n, s);
}

/// Corrected xi2: (-1)^{j+N} (2N+2)! / [(N-j)! (N+j+1)! (N-j+1)].
Rational Xi2(int N, int j) {
    return MinusOne(j + N) * Fact(2 * N + 2) / (Fact(N - j) * Fact(N + j + 1) * (N - j + 1));
}

/// Printed xi2 of (2.5) and (3.4): the last factor is (N-j+1)!.
Rational PrintedXi2(int N, int j) {
    return MinusOne(j + N) * Fact(2 * N + 2) / (Fact(N - j) * Fact(N + j + 1) * Fact(N - j + 1));
}

/// Corrected xi3: (-1)^{j+N+1} (2N+2)! / [(N-j)! (N+j+1)! (N+j+2)].
Rational Xi3(int N, int j) {
    return MinusOne(j + N + 1) * Fact(2 * N + 2) / (Fact(N - j) * Fact(N + j + 1) * (N + j + 2));
}

/// Printed xi3 of (2.5): the last factor is (N-j+2)!.
Rational PrintedXi3(int N, int j) {
    return MinusOne(j + N + 1) * Fact(2 * N + 2) /
           (Fact(N - j) * Fact(N + j + 1) * Fact(N - j + 2));
}

/// The paper's own free parameter (after (2.6), and (3.6)), printed correctly:
/// (d-n)(d-2n)...(d-(2N+3)n) / [(-1)^{2N+3} n^{2N+3} (2N+3)!], d = n(N+1) + s.
/// For s = 0 and s = n it vanishes, as a_{n(N+1)} (v = 0) and a_{n(N+2)} must.
Rational FreeParameter(int n, int N, int s) {
    const int d = n * (N + 1) + s;
    Rational num = 1;
    for (int k = 1; k <= 2 * N + 3; ++k) {
        num *= d - k * n;
    }
    return num / (MinusOne(2 * N + 3) * Power(Rational(n), 2 * N + 3) * Fact(2 * N + 3));
}

/// Printed (3.7): as FreeParameter for arity m, but with (2m)^{2 sigma + 3}.
Rational PrintedFreeParameter37(int m, int sigma, int s2) {
    const int e = m * (sigma + 1) + s2;
    Rational num = 1;
    for (int k = 1; k <= 2 * sigma + 3; ++k) {
        num *= e - k * m;
    }
    return num /
           (MinusOne(2 * sigma + 3) * Power(Rational(2 * m), 2 * sigma + 3) * Fact(2 * sigma + 3));
}

using Xi1Fn = std::function<Rational(int N, int j, int n, int s)>;
using XiFn = std::function<Rational(int N, int j)>;

/// Second line of (2.5): a_{nj+s} = xi1 - a_{n(N+1)+s} xi2 - a_{n(N+1)+t} xi3, t = n - s.
Rational SecondLine(int n, int N, int j, int s, const Xi1Fn& xi1, const XiFn& xi2,
                    const XiFn& xi3) {
    return xi1(N, j, n, s) - FreeParameter(n, N, s) * xi2(N, j) -
           FreeParameter(n, N, n - s) * xi3(N, j);
}

Rational CorrectedSecondLine(int n, int N, int j, int s) {
    return SecondLine(n, N, j, s, Xi1, Xi2, Xi3);
}

// ---------------------------------------------------------------------------------------
// Open polygons (2.12)

/// sum_l a_{nl-alpha} f_{i+l} for l = -N-1 .. N+2, as a stencil on the real points
/// f_0, f_1, ...: a point f_{i+l} with i+l < 0 is the auxiliary point aux[-(i+l)-1]
/// (weights on f_0, f_1, ...); l runs from -N-1 to -i-1 in the first sum and from
/// secondLower to N+2 in the second. The corrected (2.12) has secondLower = -i and
/// aux[m-1] = 2 f_0 - f_m.
Sparse EndRule(const Sparse& a, int n, int N, int i, int alpha, const std::vector<Vec>& aux,
               int secondLower) {
    Sparse stencil;
    for (int l = -N - 1; l <= -i - 1; ++l) {
        const Vec& extrapolation = aux[-(i + l) - 1];
        for (int k = 0; k < static_cast<int>(extrapolation.size()); ++k) {
            stencil[k] += At(a, n * l - alpha) * extrapolation[k];
        }
    }
    for (int l = secondLower; l <= N + 2; ++l) {
        stencil[i + l] += At(a, n * l - alpha);
    }
    return Clean(stencil);
}

/// The auxiliary points f_{-m} = 2 f_0 - f_m, m = 1 .. N+1, as weights on f_0 .. f_{N+1}.
std::vector<Vec> ReflectionAux(int N) {
    std::vector<Vec> aux;
    for (int m = 1; m <= N + 1; ++m) {
        Vec w(N + 2);
        w[0] += 2;
        w[m] -= 1;
        aux.push_back(w);
    }
    return aux;
}

/// The corrected (2.12) written out as the paper writes it:
/// sum_{l=-N-1}^{-i-1} (2 a f_0 - a f_{-(i+l)}) + sum_{l=-i}^{N+2} a f_{i+l}.
Sparse CorrectedEq2_12(const Sparse& a, int n, int N, int i, int alpha) {
    Sparse stencil;
    for (int l = -N - 1; l <= -i - 1; ++l) {
        stencil[0] += 2 * At(a, n * l - alpha);
        stencil[-(i + l)] -= At(a, n * l - alpha);
    }
    for (int l = -i; l <= N + 2; ++l) {
        stencil[i + l] += At(a, n * l - alpha);
    }
    return Clean(stencil);
}

/// The printed (2.12) applied to data g given at every integer index (negative indices
/// are auxiliary points): sum_{l=-N-1}^{-i-1} (2 a g(0) - a g(-(i+1))) +
/// sum_{l=-i}^{b+2} a g(i+1). The upper limit names b, ref. [7]'s name for N.
Rational PrintedEq2_12(const Sparse& a, int n, int N, int b, int i, int alpha,
                       const std::function<Rational(int)>& g) {
    Rational value = 0;
    for (int l = -N - 1; l <= -i - 1; ++l) {
        value += 2 * At(a, n * l - alpha) * g(0) - At(a, n * l - alpha) * g(-(i + 1));
    }
    for (int l = -i; l <= b + 2; ++l) {
        value += At(a, n * l - alpha) * g(i + 1);
    }
    return value;
}

/// The library's exact open-polygon stencils (paper end mode) on M control points.
std::vector<Sparse> LibraryOpenStencils(int n, int N, int M) {
    using Stencil = isubd::stencils::SparseStencil<Rational>;
    LagrangeMask mask(n, 2 * N + 4);
    isubd::stencils::LagrangeCurve<Rational> curve(mask, isubd::stencils::EndMode::Paper);
    std::vector<Stencil> src;
    src.reserve(M);
    for (int k = 0; k < M; ++k) {
        src.push_back(Stencil::Control(k));
    }
    std::vector<Stencil> dst(curve.GetNumRefinedPoints(M, false));
    curve.Refine(src.data(), M, false, dst.data());
    std::vector<Sparse> out;
    for (Stencil& d : dst) {
        d.Finalize();
        Sparse s;
        for (const auto& e : d.GetEntries()) {
            s[e.first] = e.second;
        }
        out.push_back(Clean(s));
    }
    return out;
}

/// A stencil on f_0, f_1, ... from integer numerators over a common denominator.
Sparse Numerators(const std::vector<int>& num, int den) {
    Sparse s;
    for (int k = 0; k < static_cast<int>(num.size()); ++k) {
        s[k] = Q(num[k], den);
    }
    return Clean(s);
}

} // namespace

// =======================================================================================
// (2.5) xi1: the printed product is over (n i + s), a factor that does not involve the
// product index b; it must be (n b + s). Reference: the Lagrange basis L_{-j}(s/n) on the
// 2N+2 nodes -N .. N+1.
TEST(Errata, Eq2_5_Xi1) {
    for (int n = 2; n <= 5; ++n) {
        for (int N = 0; N <= 3; ++N) {
            LagrangeMask lib(n, 2 * N + 4);
            Sparse ref = ReferenceMask(n, N);
            for (int s = 1; s < n; ++s) {
                const Vec basis = LagrangeWeights(-N, N + 1, Q(s, n));
                for (int j = -N - 1; j <= N; ++j) {
                    const Rational& expected = basis[N - j]; // L_{-j}(s/n)
                    // Printed: wrong whatever integer the unbound i is taken to be.
                    for (int i = -N - 2; i <= N + 2; ++i) {
                        EXPECT_NE(PrintedXi1(N, j, n, s, i), expected)
                            << "n=" << n << " N=" << N << " s=" << s << " j=" << j << " i=" << i;
                    }
                    EXPECT_NE(SecondLine(
                                  n, N, j, s,
                                  [j](int N_, int j_, int n_, int s_) {
                                      return PrintedXi1(N_, j_, n_, s_, j);
                                  },
                                  Xi2, Xi3),
                              At(ref, n * j + s));
                    // Corrected.
                    EXPECT_EQ(Xi1(N, j, n, s), expected);
                    const Rational a = CorrectedSecondLine(n, N, j, s);
                    EXPECT_EQ(a, At(ref, n * j + s)) << "n=" << n << " N=" << N;
                    EXPECT_EQ(a, ClosedFormCoefficient(n, N, n * j + s));
                    EXPECT_EQ(a, lib.GetCoefficient(n * j + s));
                }
            }
        }
    }
}

// (2.5) and (3.4) xi2: the printed last factor (N-j+1)! must be (N-j+1) without the
// factorial. Reference: L_{-j}(-N-1) on the nodes -N .. N+1. The two coincide when
// N - j <= 1, hence for every j of the 4-point scheme (N = 0) but not for N >= 1.
TEST(Errata, Eq2_5_Xi2) {
    for (int N = 0; N <= 4; ++N) {
        const Vec basis = LagrangeWeights(-N, N + 1, Rational(-N - 1));
        bool anyDiffers = false;
        for (int j = -N - 1; j <= N; ++j) {
            const Rational& expected = basis[N - j];
            const bool printedAgrees = PrintedXi2(N, j) == expected;
            EXPECT_EQ(printedAgrees, N - j <= 1) << "N=" << N << " j=" << j;
            anyDiffers = anyDiffers || !printedAgrees;
            EXPECT_EQ(Xi2(N, j), expected);
            EXPECT_EQ(Xi2(N, j), MinusOne(N + j) * isubd::mask::Binomial(2 * N + 2, N + j + 1));
        }
        EXPECT_EQ(anyDiffers, N >= 1) << "N=" << N;
    }
    // The printed xi2 spoils the mask of the 6-point binary scheme.
    Sparse ref = ReferenceMask(2, 1);
    EXPECT_NE(SecondLine(2, 1, -1, 1, Xi1, PrintedXi2, Xi3), At(ref, -1));
    EXPECT_EQ(SecondLine(2, 1, -1, 1, Xi1, Xi2, Xi3), At(ref, -1));
    EXPECT_EQ(At(ref, -1), Q(150, 256)); // docs/math.md section 3
}

// (2.5) xi3: the printed last factor (N-j+2)! must be (N+j+2) (no factorial). Reference:
// L_{-j}(N+2) on the nodes -N .. N+1. Already the 4-point scheme (N = 0, j = -1) breaks.
TEST(Errata, Eq2_5_Xi3) {
    for (int N = 0; N <= 4; ++N) {
        const Vec basis = LagrangeWeights(-N, N + 1, Rational(N + 2));
        bool anyDiffers = false;
        for (int j = -N - 1; j <= N; ++j) {
            const Rational& expected = basis[N - j];
            anyDiffers = anyDiffers || PrintedXi3(N, j) != expected;
            EXPECT_EQ(Xi3(N, j), expected);
            EXPECT_EQ(Xi3(N, j), MinusOne(N + j + 1) * isubd::mask::Binomial(2 * N + 2, N - j));
        }
        EXPECT_TRUE(anyDiffers) << "N=" << N;
    }
    EXPECT_EQ(PrintedXi3(0, -1), Q(1, 3));
    EXPECT_NE(PrintedXi3(0, -1), LagrangeWeights(0, 1, Rational(2))[1]); // L_1(2) = 2
    // Dyn-Levin-Gregory: a_{-1} = 9/16 (docs/math.md section 3).
    EXPECT_NE(SecondLine(2, 0, -1, 1, Xi1, Xi2, PrintedXi3), Q(9, 16));
    EXPECT_EQ(SecondLine(2, 0, -1, 1, Xi1, Xi2, Xi3), Q(9, 16));
}

// (2.6): printed a_{n(N+1)+s} = a_{-n(N+2)-s}; the symmetry of the mask is
// a_{n(N+1)+s} = a_{-n(N+1)-s}. The printed right side lies outside the support, so it
// would force every free parameter to 0.
TEST(Errata, Eq2_6_FreeParameterSymmetry) {
    for (int n = 2; n <= 5; ++n) {
        for (int N = 0; N <= 3; ++N) {
            Sparse ref = ReferenceMask(n, N);
            LagrangeMask lib(n, 2 * N + 4);
            for (int s = 1; s < n; ++s) {
                const Rational freeParameter = At(ref, n * (N + 1) + s);
                EXPECT_EQ(freeParameter, FreeParameter(n, N, s));
                EXPECT_NE(freeParameter, 0);
                // Printed.
                EXPECT_EQ(At(ref, -n * (N + 2) - s), 0);
                EXPECT_NE(freeParameter, At(ref, -n * (N + 2) - s));
                // Corrected.
                EXPECT_EQ(freeParameter, At(ref, -n * (N + 1) - s));
                EXPECT_EQ(lib.GetCoefficient(n * (N + 1) + s),
                          lib.GetCoefficient(-n * (N + 1) - s));
            }
        }
    }
    // Also with free tensions: the mirrored free parameter is the other outer weight.
    const Vec tensions{Q(-1, 20), Q(3, 100)};
    Sparse a = MaskFromRules(3, 1, [&](int s) {
        return s == 0 ? ReferenceRule(3, 1, 0) : ConstructedRule(3, 1, tensions, s);
    });
    LagrangeMask lib(3, 6, tensions);
    for (int s = 1; s < 3; ++s) {
        EXPECT_NE(At(a, 3 * 2 + s), At(a, -3 * 3 - s));
        EXPECT_EQ(At(a, 3 * 2 + s), At(a, -3 * 2 - s));
        EXPECT_EQ(At(a, 3 * 2 + s), tensions[s - 1]);
        EXPECT_EQ(lib.GetCoefficient(-3 * 2 - s), tensions[s - 1]);
    }
}

// Text after (2.7)-(2.11): "setting a_{n(N+2)} = 0 and a_{n(N+2)} = v" must read
// a_{n(N+1)} = v (and a_{n(N+2)} = 0). Reference: the vertex rule
// f_{ni} = f_i + v delta^{2N+2} f_i, whose weight on node -N-1 is v.
TEST(Errata, Text2_7_VertexParameter) {
    const Rational v = Q(3, 64);
    for (int n = 2; n <= 4; ++n) {
        for (int N = 0; N <= 3; ++N) {
            Sparse ref = ReferenceMask(n, N, v);
            // First line of (2.5), for j = -N-1 .. N: a_{nj} = delta_{j,0} - v xi2(N, j).
            Sparse printed, corrected;
            for (int j = -N - 1; j <= N; ++j) {
                printed[n * j] = corrected[n * j] = Rational(j == 0 ? 1 : 0) - v * Xi2(N, j);
            }
            printed[n * (N + 2)] = v;   // as printed (a_{n(N+1)} left unset)
            corrected[n * (N + 1)] = v; // corrected; a_{n(N+2)} = 0
            // The vertex rule f_{ni} = sum_j a_{nj} f_{i-j} at i = 0 applied to p(x) = x^d.
            auto vertexValue = [n](const Sparse& a, int d) {
                Rational value = 0;
                for (const auto& e : a) {
                    value += e.second * Power(Rational(-e.first / n), d);
                }
                return value;
            };
            Sparse refVertex; // the coefficients a_{nj} of the reference vertex rule
            for (const auto& e : ref) {
                if (e.first % n == 0) {
                    refVertex.insert(e);
                }
            }
            // Printed: not symmetric and does not even reproduce linear functions.
            EXPECT_NE(At(printed, n * (N + 1)), At(printed, -n * (N + 1)));
            EXPECT_NE(vertexValue(printed, 1), 0) << "n=" << n << " N=" << N;
            EXPECT_EQ(vertexValue(printed, 1), -v);
            EXPECT_NE(Clean(printed), refVertex);
            // Corrected: the reference, reproduction of degree 2N+1, symmetric.
            EXPECT_EQ(At(ref, n * (N + 1)), v);
            EXPECT_EQ(At(ref, n * (N + 2)), 0);
            EXPECT_EQ(Clean(corrected), refVertex);
            for (int d = 0; d <= 2 * N + 1; ++d) {
                EXPECT_EQ(vertexValue(corrected, d), d == 0 ? 1 : 0);
            }
            EXPECT_EQ(At(corrected, n * (N + 1)), At(corrected, -n * (N + 1)));
            LagrangeMask lib(n, 2 * N + 4, {}, v);
            EXPECT_EQ(lib.GetCoefficient(n * (N + 1)), v);
            EXPECT_EQ(lib.GetCoefficient(n * (N + 2)), 0);
            EXPECT_EQ(ClosedFormCoefficient(n, N, n * (N + 1), {}, v), v);
            EXPECT_EQ(ClosedFormCoefficient(n, N, n * (N + 2), {}, v), 0);
        }
    }
}

// (2.5) second line: printed for s = 0 .. n-1, valid for s = 1 .. n-1 only. At s = 0,
// j = 0 the printed xi1 is 0/0 (its factor s + n j vanishes); the vertex coefficients
// come from the first line.
TEST(Errata, Eq2_5_ShiftRange) {
    for (int n = 2; n <= 5; ++n) {
        for (int N = 0; N <= 3; ++N) {
            Sparse ref = ReferenceMask(n, N);
            // Printed range: at the extra shift s = 0 the second line is 0/0 at j = 0
            // (the product over b contains n*0 + s = 0, and so does s + n j) ...
            Rational numerator = 1;
            for (int b = -N - 1; b <= N; ++b) {
                numerator *= n * b + 0;
            }
            EXPECT_EQ(numerator, 0);
            EXPECT_FALSE(Xi1Denominator(N, 0, n, 0) != 0) << "0/0: a_0 is undefined";
            // ... (for j != 0 it happens to repeat the first line, since v = 0 here and
            // the paper's free-parameter formula vanishes at s = 0 and s = n).
            for (int j = -N - 1; j <= N; ++j) {
                if (j != 0) {
                    EXPECT_EQ(SecondLine(n, N, j, 0, Xi1, Xi2, Xi3), At(ref, n * j));
                }
            }
            // Corrected range: defined and right for every s = 1 .. n-1.
            for (int s = 1; s < n; ++s) {
                for (int j = -N - 1; j <= N; ++j) {
                    ASSERT_NE(Xi1Denominator(N, j, n, s), 0);
                    EXPECT_EQ(CorrectedSecondLine(n, N, j, s), At(ref, n * j + s));
                }
            }
            // s = 0 from the first line: a_{nj} = delta_{j,0} (v = 0).
            for (int j = -N - 1; j <= N; ++j) {
                EXPECT_EQ(Rational(j == 0 ? 1 : 0), At(ref, n * j));
            }
        }
    }
}

// (3.4) first line: a_{ni} = delta_{i,0} - v xi2(gamma, j) names the other direction's
// index j; it must be xi2(gamma, i). Reference: the vertex rule with the central
// difference of order 2 gamma + 2. (Cases keep sigma <= gamma: for j outside gamma's
// range the printed xi2(gamma, j) is not even defined.)
TEST(Errata, Eq3_4_Xi2Index) {
    const Rational v = Q(1, 7);
    struct Case {
        int n, gamma, sigma;
    };
    for (const Case& c :
         {Case{2, 0, 0}, Case{3, 1, 0}, Case{2, 2, 1}, Case{4, 2, 1}, Case{3, 1, 1}}) {
        const Vec vertex = ReferenceRule(c.n, c.gamma, 0, v);
        Vec expected; // a_{ni}, i = -gamma-1 .. gamma: the weight of node -i
        for (int i = -c.gamma - 1; i <= c.gamma; ++i) {
            expected.push_back(vertex[-i + c.gamma + 1]);
        }
        // Printed: for every j of the y direction the column is wrong.
        for (int j = -c.sigma - 1; j <= c.sigma; ++j) {
            Vec printed;
            for (int i = -c.gamma - 1; i <= c.gamma; ++i) {
                printed.push_back(Rational(i == 0 ? 1 : 0) - v * Xi2(c.gamma, j));
            }
            EXPECT_NE(printed, expected) << "gamma=" << c.gamma << " j=" << j;
        }
        // Corrected.
        LagrangeMask lib(c.n, 2 * c.gamma + 4, {}, v);
        Vec corrected;
        for (int i = -c.gamma - 1; i <= c.gamma; ++i) {
            corrected.push_back(Rational(i == 0 ? 1 : 0) - v * Xi2(c.gamma, i));
            EXPECT_EQ(corrected.back(), lib.GetCoefficient(c.n * i));
            EXPECT_EQ(corrected.back(), ClosedFormCoefficient(c.n, c.gamma, c.n * i, {}, v));
        }
        EXPECT_EQ(corrected, expected);
    }
}

// (3.4) mask range: printed {a_i}, i = -2 gamma - 3 .. 2 gamma + 3, which is the binary
// case only; the support is |k| <= n (gamma + 2) - 1.
TEST(Errata, Eq3_4_MaskRange) {
    for (int n = 2; n <= 6; ++n) {
        for (int gamma = 0; gamma <= 3; ++gamma) {
            Sparse ref = ReferenceMask(n, gamma);
            int reach = 0;
            for (const auto& e : ref) {
                reach = std::max(reach, std::abs(e.first));
            }
            const int printedReach = 2 * gamma + 3;
            const int correctedReach = n * (gamma + 2) - 1;
            // Printed.
            if (n == 2) {
                EXPECT_EQ(reach, printedReach);
            } else {
                EXPECT_GT(reach, printedReach) << "nonzero coefficients outside the range";
            }
            // Corrected.
            EXPECT_EQ(reach, correctedReach);
            EXPECT_NE(At(ref, correctedReach), 0);
            EXPECT_NE(At(ref, -correctedReach), 0);
            EXPECT_EQ(At(ref, correctedReach + 1), 0);
            LagrangeMask lib(n, 2 * gamma + 4);
            EXPECT_EQ(lib.GetSupport(), std::make_pair(-correctedReach, correctedReach));
        }
    }
}

// (3.5): the m-ary mask is printed with eta1(sigma, j, n, s2), the free parameters
// a_{n(sigma+1)+s2}, a_{n(sigma+1)+t2} and eta2(eta, j); it must use m throughout and
// eta2(sigma, j). (eta names no index, so eta2 is evaluated at sigma below; the
// failure comes from n.) Reference: the (2 sigma + 4)-point m-ary Lagrange rule.
TEST(Errata, Eq3_5_MaryIndices) {
    struct Case {
        int n, m, sigma;
    };
    for (const Case& c :
         {Case{3, 2, 0}, Case{3, 2, 1}, Case{4, 3, 0}, Case{4, 3, 1}, Case{5, 2, 2}}) {
        const int sigma = c.sigma;
        Sparse ref = ReferenceMask(c.m, sigma); // the m-ary mask
        for (int s2 = 1; s2 < c.m; ++s2) {
            const int t2 = c.m - s2;
            Vec expected, printed, printedEta1, expectedEta1, corrected;
            for (int j = -sigma - 1; j <= sigma; ++j) {
                expected.push_back(At(ref, c.m * j + s2));
                expectedEta1.push_back(LagrangeWeights(-sigma, sigma + 1, Q(s2, c.m))[sigma - j]);
                printedEta1.push_back(Xi1(sigma, j, c.n, s2));
                printed.push_back(Xi1(sigma, j, c.n, s2) -
                                  At(ref, c.n * (sigma + 1) + s2) * Xi2(sigma, j) -
                                  At(ref, c.n * (sigma + 1) + t2) * Xi3(sigma, j));
                corrected.push_back(Xi1(sigma, j, c.m, s2) -
                                    At(ref, c.m * (sigma + 1) + s2) * Xi2(sigma, j) -
                                    At(ref, c.m * (sigma + 1) + t2) * Xi3(sigma, j));
            }
            // Printed.
            EXPECT_NE(printedEta1, expectedEta1) << "n=" << c.n << " m=" << c.m;
            EXPECT_NE(printed, expected) << "n=" << c.n << " m=" << c.m << " s2=" << s2;
            // Corrected.
            EXPECT_EQ(corrected, expected);
            for (int j = -sigma - 1; j <= sigma; ++j) {
                EXPECT_EQ(Xi1(sigma, j, c.m, s2), expectedEta1[j + sigma + 1]);
                EXPECT_EQ(corrected[j + sigma + 1],
                          ClosedFormCoefficient(c.m, sigma, c.m * j + s2));
            }
        }
    }
}

// (3.7): the m-ary free parameter is printed over (2m)^{2 sigma + 3}; it is
// m^{2 sigma + 3}, as in (3.6). Reference: the weight of node -sigma-1 in the
// (2 sigma + 4)-point Lagrange basis at s2/m. As printed it is 2^{2 sigma + 3} times
// too small.
TEST(Errata, Eq3_7_FreeParameterDenominator) {
    for (int m = 2; m <= 5; ++m) {
        for (int sigma = 0; sigma <= 3; ++sigma) {
            LagrangeMask lib(m, 2 * sigma + 4);
            for (int s2 = 1; s2 < m; ++s2) {
                const Rational expected = LagrangeWeights(-sigma - 1, sigma + 2, Q(s2, m))[0];
                const Rational printed = PrintedFreeParameter37(m, sigma, s2);
                EXPECT_NE(printed, expected);
                EXPECT_EQ(printed * Power(Rational(2), 2 * sigma + 3), expected);
                EXPECT_EQ(FreeParameter(m, sigma, s2), expected);
                EXPECT_EQ(lib.GetCoefficient(m * (sigma + 1) + s2), expected);
                EXPECT_EQ(ClosedFormCoefficient(m, sigma, m * (sigma + 1) + s2), expected);
            }
        }
    }
    EXPECT_EQ(PrintedFreeParameter37(3, 0, 1), Q(-5, 81 * 8));
    EXPECT_EQ(FreeParameter(3, 0, 1), Q(-5, 81));
}

// (3.3): the 2-D Lagrange basis is printed with its second factor in x; it is
// L_{mu,nu}(x, y) = prod_{i != mu} (x-i)/(mu-i) * prod_{j != nu} (y-j)/(nu-j). Checks:
// the cardinal property on the grid and reproduction of polynomials in x and y.
TEST(Errata, Eq3_3_TensorLagrangeBasis) {
    struct Case {
        int gamma, sigma;
    };
    for (const Case& c : {Case{0, 0}, Case{1, 0}, Case{0, 1}, Case{1, 1}}) {
        auto printed = [&](int mu, int nu, const Rational& x, const Rational&) -> Rational {
            return ProductBasis(-c.gamma, c.gamma + 1, mu, x) *
                   ProductBasis(-c.sigma, c.sigma + 1, nu, x);
        };
        auto corrected = [&](int mu, int nu, const Rational& x, const Rational& y) -> Rational {
            return ProductBasis(-c.gamma, c.gamma + 1, mu, x) *
                   ProductBasis(-c.sigma, c.sigma + 1, nu, y);
        };
        // Interpolant of p at (x, y) from its samples on the grid.
        auto interpolate = [&](const auto& basis, const Poly2& p, const Rational& x,
                               const Rational& y) {
            Rational value = 0;
            for (int mu = -c.gamma; mu <= c.gamma + 1; ++mu) {
                for (int nu = -c.sigma; nu <= c.sigma + 1; ++nu) {
                    value += basis(mu, nu, x, y) * p(Rational(mu), Rational(nu));
                }
            }
            return value;
        };
        // Cardinal property L_{mu,nu}(mu', nu') = delta delta.
        for (int mu = -c.gamma; mu <= c.gamma + 1; ++mu) {
            for (int nu = -c.sigma; nu <= c.sigma + 1; ++nu) {
                if (mu != nu) {
                    EXPECT_NE(printed(mu, nu, Rational(mu), Rational(nu)), 1);
                }
                for (int mu2 = -c.gamma; mu2 <= c.gamma + 1; ++mu2) {
                    for (int nu2 = -c.sigma; nu2 <= c.sigma + 1; ++nu2) {
                        EXPECT_EQ(corrected(mu, nu, Rational(mu2), Rational(nu2)),
                                  (mu == mu2 && nu == nu2) ? 1 : 0);
                    }
                }
            }
        }
        // Reproduction at a generic point.
        const Rational x = Q(1, 3), y = Q(2, 5);
        auto py = [](const Rational&, const Rational& yy) { return yy; };
        EXPECT_NE(interpolate(printed, py, x, y), y);
        for (int a = 0; a <= 2 * c.gamma + 1; ++a) {
            for (int b = 0; b <= 2 * c.sigma + 1; ++b) {
                auto p = [a, b](const Rational& xx, const Rational& yy) -> Rational {
                    return Power(xx, a) * Power(yy, b);
                };
                EXPECT_EQ(interpolate(corrected, p, x, y), Power(x, a) * Power(y, b));
            }
        }
        // At the new points it is the product of the 1-D inner rules (zero tension).
        const int n = 3, m = 2;
        LagrangeMask lx(n, 2 * c.gamma + 4, Vec(n - 1));
        LagrangeMask ly(m, 2 * c.sigma + 4, Vec(m - 1));
        for (int s1 = 1; s1 < n; ++s1) {
            for (int s2 = 1; s2 < m; ++s2) {
                for (int mu = -c.gamma; mu <= c.gamma + 1; ++mu) {
                    for (int nu = -c.sigma; nu <= c.sigma + 1; ++nu) {
                        EXPECT_EQ(corrected(mu, nu, Q(s1, n), Q(s2, m)),
                                  lx.GetWeight(s1, mu) * ly.GetWeight(s2, nu));
                    }
                }
            }
        }
    }
}

// (3.8), (3.12), (3.17), (3.18): the tensor mask is printed a_{(n l1 - sigma, m l2 - beta)}
// with the y half-width sigma; it is a_{(n l1 - alpha, m l2 - beta)}. Reference: the
// outer product of the 1-D Lagrange rules w_mu(alpha) w'_nu(beta), and bivariate
// polynomial reproduction.
TEST(Errata, Eq3_8_TensorMaskIndex) {
    struct Case {
        int n, m, gamma, sigma;
    };
    // (3.12)/(3.17): binary 4-point; (3.18): ternary 4-point; then general (3.8).
    for (const Case& c : {Case{2, 2, 0, 0}, Case{3, 3, 0, 0}, Case{3, 2, 0, 1}, Case{2, 3, 1, 0},
                          Case{4, 2, 1, 1}}) {
        Sparse a = ReferenceMask(c.n, c.gamma);
        Sparse b = ReferenceMask(c.m, c.sigma);
        LagrangeMask libX(c.n, 2 * c.gamma + 4);
        LagrangeMask libY(c.m, 2 * c.sigma + 4);
        auto rule = [&](int xShift, int beta) {
            Mat r(2 * c.gamma + 4, Vec(2 * c.sigma + 4));
            for (int l1 = -c.gamma - 1; l1 <= c.gamma + 2; ++l1) {
                for (int l2 = -c.sigma - 1; l2 <= c.sigma + 2; ++l2) {
                    r[l1 + c.gamma + 1][l2 + c.sigma + 1] =
                        At(a, c.n * l1 - xShift) * At(b, c.m * l2 - beta);
                }
            }
            return r;
        };
        for (int alpha = 0; alpha < c.n; ++alpha) {
            for (int beta = 0; beta < c.m; ++beta) {
                const Mat expected =
                    Outer(ReferenceRule(c.n, c.gamma, alpha), ReferenceRule(c.m, c.sigma, beta));
                // Printed (it coincides with the right rule only when alpha = sigma).
                if (alpha != c.sigma) {
                    EXPECT_NE(rule(c.sigma, beta), expected)
                        << "n=" << c.n << " m=" << c.m << " alpha=" << alpha;
                }
                // Corrected.
                const Mat corrected = rule(alpha, beta);
                EXPECT_EQ(corrected, expected);
                EXPECT_EQ(corrected, Outer(libX.GetRule(alpha), libY.GetRule(beta)));
                const Rational x = Q(alpha, c.n), y = Q(beta, c.m);
                for (int da = 0; da <= 2 * c.gamma + 3; ++da) {
                    for (int db = 0; db <= 2 * c.sigma + 3; ++db) {
                        auto p = [da, db](const Rational& xx, const Rational& yy) -> Rational {
                            return Power(xx, da) * Power(yy, db);
                        };
                        EXPECT_EQ(Apply(corrected, -c.gamma - 1, -c.sigma - 1, p),
                                  Power(x, da) * Power(y, db));
                    }
                }
            }
        }
    }
    // The binary face point of (3.10): (1, -9, -9, 1) x (1, -9, -9, 1) / 256.
    Sparse a = ReferenceMask(2, 0);
    Mat face(4, Vec(4)), printedFace(4, Vec(4));
    const int u[4] = {-1, 9, 9, -1};
    for (int l1 = -1; l1 <= 2; ++l1) {
        for (int l2 = -1; l2 <= 2; ++l2) {
            face[l1 + 1][l2 + 1] = At(a, 2 * l1 - 1) * At(a, 2 * l2 - 1);
            printedFace[l1 + 1][l2 + 1] = At(a, 2 * l1 - 0) * At(a, 2 * l2 - 1); // sigma = 0
            EXPECT_EQ(face[l1 + 1][l2 + 1], Q(u[l1 + 1] * u[l2 + 1], 256));
        }
    }
    EXPECT_NE(printedFace, face);
}

// (3.18) symmetry: printed a_{-2-alpha} = a_{2+alpha} (the binary index); for the
// ternary 4-point scheme (3.9) gives a_{-3-alpha} = a_{3+alpha}. Check: complete the
// mask from the coefficients (3.4) and (3.6) produce (a_{-3} .. a_2, a_3 = v = 0, and
// the free parameters a_4, a_5) by the symmetry condition, then build the rules.
TEST(Errata, Eq3_18_Symmetry) {
    const int n = 3, gamma = 0;
    Sparse known;
    for (int i = -gamma - 1; i <= gamma; ++i) {
        known[n * i] = Rational(i == 0 ? 1 : 0); // v = 0
        for (int s = 1; s < n; ++s) {
            known[n * i + s] = CorrectedSecondLine(n, gamma, i, s);
        }
    }
    known[3] = 0; // a_{n(gamma+1)} = v = 0
    known[6] = 0; // a_{n(gamma+2)} = 0
    for (int s = 1; s < n; ++s) {
        known[n * (gamma + 1) + s] = FreeParameter(n, gamma, s);
    }
    auto complete = [&](int offset) {
        Sparse a = known;
        for (int alpha = 0; alpha < n; ++alpha) {
            auto it = known.find(offset + alpha);
            if (it != known.end()) {
                a[-offset - alpha] = it->second;
            }
        }
        return a;
    };
    // The rule of shift alpha: weights a_{3l-alpha} on f_{i+l}, l = -1 .. 2 (3.18).
    auto ruleIndices = [](int alpha) {
        std::vector<int> k;
        for (int l = -1; l <= 2; ++l) {
            k.push_back(3 * l - alpha);
        }
        return k;
    };
    // Printed: a_{-5} is never determined, so the rule of shift 2 is incomplete (and
    // with the gap read as 0 its weights do not sum to 1).
    Sparse printed = complete(2);
    EXPECT_FALSE(printed.count(-5) > 0);
    Rational printedSum = 0;
    for (int k : ruleIndices(2)) {
        printedSum += At(printed, k);
    }
    EXPECT_NE(printedSum, 1);
    EXPECT_EQ(printedSum, Q(85, 81));
    // Corrected: every index is determined and the rules are the reference rules.
    Sparse corrected = complete(3);
    for (int alpha = 0; alpha < n; ++alpha) {
        Vec rule;
        for (int k : ruleIndices(alpha)) {
            ASSERT_TRUE(corrected.count(k) > 0) << "a_" << k;
            rule.push_back(corrected.at(k));
        }
        EXPECT_EQ(rule, ReferenceRule(3, 0, alpha)) << "alpha=" << alpha;
    }
    EXPECT_EQ(Clean(corrected), ReferenceMask(3, 0));
}

// Ternary example before (3.19): printed a_5 = -5/81 and a_4 = -4/81; they are swapped:
// a_4 = -5/81, a_5 = -4/81 (the weights of f_{i-1} in the rules of shift 1 and 2).
// Reference: the 4-point Lagrange basis, and the paper's own (3.6) and rule for
// f_{3i+1,3j}.
TEST(Errata, Eq3_18_TernaryFreeParameters) {
    const Rational a4 = LagrangeWeights(-1, 2, Q(1, 3))[0];
    const Rational a5 = LagrangeWeights(-1, 2, Q(2, 3))[0];
    const Rational printedA4 = Q(-4, 81), printedA5 = Q(-5, 81);
    // Printed.
    EXPECT_NE(printedA4, a4);
    EXPECT_NE(printedA5, a5);
    const Vec printedRule = ConstructedRule(3, 0, {printedA4, printedA5}, 1);
    EXPECT_NE(printedRule, (Vec{Q(-5, 81), Q(60, 81), Q(30, 81), Q(-4, 81)}));
    EXPECT_TRUE(Reproduces(printedRule, -1, Q(1, 3), 2));
    EXPECT_FALSE(Reproduces(printedRule, -1, Q(1, 3), 3)); // cubic precision lost
    EXPECT_EQ(LagrangeMask(3, 4, {printedA4, printedA5}).GetReproductionDegree(), 2);
    // Corrected.
    const Rational correctedA4 = ParseRational("-5/81"), correctedA5 = ParseRational("-4/81");
    EXPECT_EQ(correctedA4, a4);
    EXPECT_EQ(correctedA5, a5);
    EXPECT_EQ(FreeParameter(3, 0, 1), correctedA4);
    EXPECT_EQ(FreeParameter(3, 0, 2), correctedA5);
    for (int s = 1; s <= 2; ++s) {
        const Vec rule = ConstructedRule(3, 0, {correctedA4, correctedA5}, s);
        EXPECT_TRUE(Reproduces(rule, -1, Q(s, 3), 3));
        EXPECT_EQ(rule, ReferenceRule(3, 0, s));
    }
    EXPECT_EQ(ConstructedRule(3, 0, {correctedA4, correctedA5}, 1),
              (Vec{Q(-5, 81), Q(60, 81), Q(30, 81), Q(-4, 81)}));
    LagrangeMask lib(3, 4);
    EXPECT_EQ(lib.GetCoefficient(4), correctedA4);
    EXPECT_EQ(lib.GetCoefficient(5), correctedA5);
    EXPECT_EQ(lib.GetReproductionDegree(), 3);
}

// (3.10) Laurent polynomial: printed (1/16)(-z^-3 + 9 z^-1 + 1 + 9 z - z^3); the constant
// term is 16 (a_0 = 1). Checks: a(1) = n = 2, a(-1) = 0, and the factor (1 + z)^4.
TEST(Errata, Eq3_10_LaurentPolynomial) {
    const Rational z0 = 0;
    const LaurentPolynomial printed(-3,
                                    {Q(-1, 16), z0, Q(9, 16), Q(1, 16), Q(9, 16), z0, Q(-1, 16)});
    const LaurentPolynomial corrected(
        -3, {Q(-1, 16), z0, Q(9, 16), Rational(1), Q(9, 16), z0, Q(-1, 16)});
    Sparse ref = ReferenceMask(2, 0);
    Vec refCoefficients;
    for (int k = -3; k <= 3; ++k) {
        refCoefficients.push_back(At(ref, k));
    }
    const LaurentPolynomial reference(-3, refCoefficients);
    const LaurentPolynomial onePlusZ(0, {Rational(1), Rational(1)});
    const LaurentPolynomial fourth = onePlusZ * onePlusZ * onePlusZ * onePlusZ;
    LaurentPolynomial quotient;
    // Printed.
    EXPECT_NE(printed.Evaluate(1), 2);
    EXPECT_EQ(printed.Evaluate(1), Q(17, 16));
    EXPECT_NE(printed.Evaluate(-1), 0);
    EXPECT_FALSE(printed.DivideExactly(onePlusZ, quotient));
    EXPECT_TRUE(printed != reference);
    // Corrected.
    EXPECT_EQ(corrected.Evaluate(1), 2);
    EXPECT_EQ(corrected.Evaluate(-1), 0);
    EXPECT_TRUE(corrected.DivideExactly(fourth, quotient));
    EXPECT_TRUE(corrected == reference) << corrected.ToString() << " vs " << reference.ToString();
    EXPECT_TRUE(corrected == LagrangeMask(2, 4).GetSymbol());
    EXPECT_EQ(ReferenceRule(2, 0, 1), (Vec{Q(-1, 16), Q(9, 16), Q(9, 16), Q(-1, 16)})); // math.md 3
}

// (3.15): Kobbelt's face point is printed as f_{2i+1,2j} with 1/256 on the first term
// only; it is f_{2i+1,2j+1} with 1/256 multiplying the whole bracket. Reference: the
// outer product of the 1-D tension rule (-w, 8+w, 8+w, -w)/16 with itself, the sum rule,
// and bilinear reproduction (the point sits at (i+1/2, j+1/2)).
TEST(Errata, Eq3_15_KobbeltFacePoint) {
    for (const Rational& omega : {Rational(1), Q(3, 2), Q(1, 4)}) {
        const Rational w2 = omega * omega;
        const Rational wx = omega * (8 + omega);
        const Rational x2 = (8 + omega) * (8 + omega);
        // The printed bracket, term by term (coefficient, x offset, y offset).
        const std::vector<Term> bracket = {{w2, -1, -1}, {-wx, 0, -1}, {-wx, 1, -1}, {w2, 2, -1},
                                           {-wx, -1, 0}, {x2, 0, 0},   {x2, 1, 0},   {-wx, 2, 0},
                                           {-wx, -1, 1}, {x2, 0, 1},   {x2, 1, 1},   {-wx, 2, 1},
                                           {w2, -1, 2},  {-wx, 0, 2},  {-wx, 1, 2},  {w2, 2, 2}};
        Mat printed = FromTerms(bracket, 1);
        printed[0][0] /= 256; // 1/256 on the first term only
        const Mat corrected = FromTerms(bracket, Q(1, 256));
        // Reference 1-D rule from the tension w = omega/16 (docs/math.md section 3) ...
        const Vec u{-omega / 16, (8 + omega) / 16, (8 + omega) / 16, -omega / 16};
        EXPECT_TRUE(Reproduces(u, -1, Q(1, 2), 1));
        EXPECT_EQ(u, ConstructedRule(2, 0, {-omega / 16}, 1));
        EXPECT_EQ(u, LagrangeMask(2, 4, {-omega / 16}).GetRule(1));
        const Mat face = Outer(u, u);
        // ... and the edge point f_{2i+1,2j} of (3.14), which the printed label names.
        const Mat edge = Outer(u, Vec{Rational(0), Rational(1), Rational(0), Rational(0)});
        auto px = [](const Rational& x, const Rational&) { return x; };
        auto py = [](const Rational&, const Rational& y) { return y; };
        auto pxy = [](const Rational& x, const Rational& y) -> Rational { return x * y; };
        // Printed.
        EXPECT_NE(Sum(printed), 1);
        EXPECT_NE(printed, face);
        EXPECT_NE(corrected, edge);                 // the bracket is not the rule of f_{2i+1,2j}
        EXPECT_NE(Apply(corrected, -1, -1, py), 0); // y of f_{2i+1,2j} (at j = 0)
        // Corrected.
        EXPECT_EQ(Sum(corrected), 1);
        EXPECT_EQ(corrected, face);
        EXPECT_EQ(Apply(corrected, -1, -1, px), Q(1, 2));
        EXPECT_EQ(Apply(corrected, -1, -1, py), Q(1, 2));
        EXPECT_EQ(Apply(corrected, -1, -1, pxy), Q(1, 4));
        EXPECT_EQ(Apply(edge, -1, -1, py), 0);
    }
}

// (3.19) f_{3i+1,3j+1}: the first printed row names f_{i+1,j}, f_{i+2,j}, and the whole
// printed rule is that of f_{3i+1,3j+2} (u1 x u2). The face point is u1 x u1 with
// u1 = (-5, 60, 30, -4)/81 (docs/math.md section 6 gives the matrix over 6561).
TEST(Errata, Eq3_19_TernaryFacePoint) {
    auto terms = [](const std::vector<int>& c, const std::vector<int>& di,
                    const std::vector<int>& dj) {
        std::vector<Term> t;
        for (std::size_t k = 0; k < c.size(); ++k) {
            t.push_back({Rational(c[k]), di[k], dj[k]});
        }
        return t;
    };
    // Numerators of f_{3i+1,3j+1} and of f_{3i+1,3j+2}, each in the printed order.
    const std::vector<int> coefficients = {20,   -240, -120, 16,   -150, 1800, 900,  -120,
                                           -300, 3600, 1800, -240, 25,   -300, -150, 20};
    const std::vector<int> coefficients12 = {20,   -240, -120, 16,   -150, 1800, 900,  -120,
                                             -300, 3600, 1800, -240, 25,   -300, -150, 20};
    const std::vector<int> di = {-1, 0, 1, 2, -1, 0, 1, 2, -1, 0, 1, 2, -1, 0, 1, 2};
    // As printed for f_{3i+1,3j+1}: the first row's last two terms sit on row j.
    const std::vector<int> djPrinted = {-1, -1, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2};
    const std::vector<int> djRows = {-1, -1, -1, -1, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2};
    const Rational scale = Q(1, 6561);
    const Mat printed11 = FromTerms(terms(coefficients, di, djPrinted), scale);
    const Mat printed11Rows = FromTerms(terms(coefficients, di, djRows), scale);
    const Mat printed12 = FromTerms(terms(coefficients12, di, djRows), scale);

    const Vec u1 = LagrangeWeights(-1, 2, Q(1, 3));
    const Vec u2 = LagrangeWeights(-1, 2, Q(2, 3));
    const Mat face11 = Outer(u1, u1);
    const Mat face12 = Outer(u1, u2);
    auto py = [](const Rational&, const Rational& y) { return y; };
    // Printed: wrong, and (its row typo repaired) a duplicate of f_{3i+1,3j+2}.
    EXPECT_NE(printed11, face11);
    EXPECT_NE(printed11Rows, face11);
    EXPECT_EQ(coefficients, coefficients12);
    EXPECT_EQ(printed11Rows, face12);
    EXPECT_EQ(printed12, face12); // f_{3i+1,3j+2} itself is printed correctly
    EXPECT_NE(Apply(printed11Rows, -1, -1, py), Q(1, 3));
    EXPECT_EQ(Apply(printed11Rows, -1, -1, py), Q(2, 3));
    // Corrected: the matrix of docs/math.md, rows j-1 .. j+2, columns i-1 .. i+2.
    const int corrected[4][4] = {{25, -300, -150, 20},
                                 {-300, 3600, 1800, -240},
                                 {-150, 1800, 900, -120},
                                 {20, -240, -120, 16}};
    Mat correctedMat(4, Vec(4));
    for (int row = 0; row < 4; ++row) {
        for (int col = 0; col < 4; ++col) {
            correctedMat[col][row] = Q(corrected[row][col], 6561); // [mu][nu]
        }
    }
    EXPECT_EQ(correctedMat, face11);
    EXPECT_EQ(Sum(correctedMat), 1);
    EXPECT_EQ(Apply(correctedMat, -1, -1, py), Q(1, 3));
    LagrangeMask lib(3, 4);
    EXPECT_EQ(correctedMat, Outer(lib.GetRule(1), lib.GetRule(1)));
    EXPECT_EQ(u1, (Vec{Q(-5, 81), Q(60, 81), Q(30, 81), Q(-4, 81)}));
}

// (2.12): the printed end rule uses f_{-(i+1)} and f_{i+1} (the digit 1 for the letter l)
// and the upper limit b+2; it is f_{-(i+l)}, f_{i+l} and N+2. Reference: linear
// reproduction (the paper's reflection f_{-m} = 2 f_0 - f_m is exact on linear data) and
// the library's end stencils.
TEST(Errata, Eq2_12_OpenPolygonRule) {
    struct Case {
        int n, N;
    };
    for (const Case& c :
         {Case{3, 1}, Case{2, 0}, Case{2, 1}, Case{2, 2}, Case{3, 0}, Case{4, 1}, Case{3, 2}}) {
        const int n = c.n, N = c.N;
        Sparse a = ReferenceMask(n, N);
        const int M = 2 * N + 6;
        const std::vector<Sparse> lib = LibraryOpenStencils(n, N, M);
        auto linear = [](int k) { return Rational(k); };
        for (int i = 0; i <= N; ++i) {
            for (int alpha = 0; alpha < n; ++alpha) {
                const Rational x = i + Q(alpha, n);
                // Printed (with b read as N): every point collapses onto f_{i+1}.
                const Rational printed = PrintedEq2_12(a, n, N, N, i, alpha, linear);
                EXPECT_NE(printed, x) << "n=" << n << " N=" << N << " i=" << i;
                EXPECT_EQ(printed, i + 1);
                // Corrected.
                const Sparse corrected = CorrectedEq2_12(a, n, N, i, alpha);
                EXPECT_EQ(Sum(corrected), 1);
                EXPECT_EQ(Apply(corrected, [](const Rational& t) { return t; }), x);
                EXPECT_EQ(corrected, EndRule(a, n, N, i, alpha, ReflectionAux(N), -i));
                EXPECT_EQ(corrected, lib[n * i + alpha]) << "n=" << n << " N=" << N;
            }
        }
    }
}

// (2.12) example (6-point ternary): printed f_{-2} = f_0 - f_2 and the second sum from
// l = 0; they are f_{-2} = 2 f_0 - f_2 and l = -i. Reference: the end rules over 729 of
// docs/math.md section 5, the paper's own expanded rules, and the library.
TEST(Errata, Eq2_12_TernaryExample) {
    const int n = 3, N = 1;
    Sparse a = ReferenceMask(n, N);
    auto A = [&](int k) { return At(a, k); };
    const std::vector<Vec> aux = ReflectionAux(N); // f_{-1} = 2f_0 - f_1, f_{-2} = 2f_0 - f_2
    std::vector<Vec> printedAux = aux;
    printedAux[1] = Vec{Rational(1), Rational(0), Rational(-1)}; // f_{-2} = f_0 - f_2
    const Sparse f1 = Numerators({436, 350, -64, 7}, 729);
    const Sparse f2 = Numerators({182, 616, -77, 8}, 729);
    const Sparse f4 = Numerators({-54, 552, 280, -56, 7}, 729);
    const Sparse f5 = Numerators({-42, 273, 560, -70, 8}, 729);

    // Printed auxiliary point: loses the constants, so the rule of f_1 does too.
    auto one = [](const Rational&) { return Rational(1); };
    EXPECT_NE(Apply(printedAux[1], 0, one), 1);
    const Sparse printedF1 = EndRule(a, n, N, 0, 1, printedAux, 0);
    EXPECT_NE(printedF1, f1);
    EXPECT_EQ(Sum(printedF1), Q(721, 729));
    // Printed lower limit l = 0: the rule of f_4 (i = 1) drops its l = -1 term.
    const Sparse printedF4 = EndRule(a, n, N, 1, 1, aux, 0);
    EXPECT_NE(printedF4, f4);
    EXPECT_NE(Sum(printedF4), 1);

    // Corrected.
    EXPECT_EQ(Apply(aux[1], 0, one), 1);
    EXPECT_EQ(aux, isubd::stencils::GetAuxiliaryWeights(N, isubd::stencils::EndMode::Paper));
    EXPECT_EQ(EndRule(a, n, N, 0, 1, aux, 0), f1);
    EXPECT_EQ(EndRule(a, n, N, 0, 2, aux, 0), f2);
    EXPECT_EQ(EndRule(a, n, N, 1, 1, aux, -1), f4);
    EXPECT_EQ(EndRule(a, n, N, 1, 2, aux, -1), f5);
    // The paper's own expansions of (2.12) agree with the corrected form.
    const Sparse paperF0 =
        Clean({{0, 2 * A(-6) + 2 * A(-3) + A(0)}, {1, A(3) - A(-3)}, {2, A(6) - A(-6)}, {3, A(9)}});
    const Sparse paperF1 = Clean(
        {{0, 2 * A(-7) + 2 * A(-4) + A(-1)}, {1, A(2) - A(-4)}, {2, A(5) - A(-7)}, {3, A(8)}});
    const Sparse paperF2 = Clean(
        {{0, 2 * A(-8) + 2 * A(-5) + A(-2)}, {1, A(1) - A(-5)}, {2, A(4) - A(-8)}, {3, A(7)}});
    const Sparse paperF3 =
        Clean({{0, 2 * A(-6) + A(-3)}, {1, A(0) - A(-6)}, {2, A(3)}, {3, A(6)}, {4, A(9)}});
    const Sparse paperF4 =
        Clean({{0, 2 * A(-7) + A(-4)}, {1, A(-1) - A(-7)}, {2, A(2)}, {3, A(5)}, {4, A(8)}});
    const Sparse paperF5 =
        Clean({{0, 2 * A(-8) + A(-5)}, {1, A(-2) - A(-8)}, {2, A(1)}, {3, A(4)}, {4, A(7)}});
    EXPECT_EQ(paperF0, (Sparse{{0, Rational(1)}}));
    EXPECT_EQ(paperF1, f1);
    EXPECT_EQ(paperF2, f2);
    EXPECT_EQ(paperF3, (Sparse{{1, Rational(1)}}));
    EXPECT_EQ(paperF4, f4);
    EXPECT_EQ(paperF5, f5);
    const std::vector<Sparse> lib = LibraryOpenStencils(n, N, 8);
    EXPECT_EQ(lib[0], paperF0);
    EXPECT_EQ(lib[1], f1);
    EXPECT_EQ(lib[2], f2);
    EXPECT_EQ(lib[3], paperF3);
    EXPECT_EQ(lib[4], f4);
    EXPECT_EQ(lib[5], f5);
}
