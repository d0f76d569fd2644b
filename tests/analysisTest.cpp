// Smoothness analysis against the published figures of docs/math.md section 7 and against
// exact results derived by hand (or with an independent fraction script, noted where so):
// symbol factorisations, difference schemes and their norms, exact eigenvalues.

#include "isubd/analysis/analysis.h"

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace isubd::mask;
using namespace isubd::analysis;
using isubd::test::Q;

namespace {

// sum_k c[k] z^(low + k) from integer numerators over one denominator.
LaurentPolynomial Poly(int low, const std::vector<long>& numerators, long den) {
    std::vector<Rational> c;
    c.reserve(numerators.size());
    for (long n : numerators) {
        c.push_back(Q(n, den));
    }
    return LaurentPolynomial(low, c);
}

// det(M - lambda I) in exact arithmetic for the local subdivision matrix of half-width W,
// built here from the mask alone (independent of ComputeCurveSpectrum).
Rational CharacteristicValue(const LagrangeMask& mask, int W, const Rational& lambda) {
    const int size = 2 * W + 1;
    std::vector<std::vector<Rational>> m(size, std::vector<Rational>(size));
    for (int p = -W; p <= W; ++p) {
        for (int q = -W; q <= W; ++q) {
            m[p + W][q + W] =
                mask.GetCoefficient(p - mask.GetArity() * q) - (p == q ? lambda : Rational(0));
        }
    }
    Rational det = 1;
    for (int c = 0; c < size; ++c) {
        int pivot = c;
        while (pivot < size && m[pivot][c] == 0) {
            ++pivot;
        }
        if (pivot == size) {
            return 0;
        }
        if (pivot != c) {
            std::swap(m[pivot], m[c]);
            det = -det;
        }
        det *= m[c][c];
        for (int r = c + 1; r < size; ++r) {
            const Rational f = m[r][c] / m[c][c];
            for (int k = c; k < size; ++k) {
                m[r][k] -= f * m[c][k];
            }
        }
    }
    return det;
}

AnalysisOptions Small(int maxSteps) {
    AnalysisOptions o;
    o.maxSteps = maxSteps;
    return o;
}

// A quick scan for tests (also under the sanitizers).
ScanOptions QuickScan(int maxSteps) {
    ScanOptions options;
    options.analysis = Small(maxSteps);
    options.tolerance = Q(1, 1 << 14);
    options.interiorSamples = 4;
    return options;
}

} // namespace

TEST(Analysis, SigmaAndTheFourPointFactorisation) {
    EXPECT_EQ(GetSigma(3), Poly(0, {1, 1, 1}, 1));
    // By hand: 16 z^3 a(z) = (1 + z)^4 (-1 + 4z - z^2), so a = 2 ((1+z)/2)^4 c with
    // c(z) = z^-3 (-1 + 4z - z^2)/2, c(1) = 1.
    const SymbolFactorization f = FactorizeSymbol(LagrangeMask(2, 4).GetSymbol(), 2);
    EXPECT_EQ(f.sumRules, 4);
    EXPECT_EQ(f.remainder, Poly(-3, {-1, 4, -1}, 2));
    EXPECT_EQ(f.remainder.Evaluate(1), 1);
}

TEST(Analysis, DifferenceSchemesOfTheFourPointScheme) {
    const LaurentPolynomial a = LagrangeMask(2, 4).GetSymbol();
    // By hand: b^(1) = 2a/(1+z)^2 = z^-3 (-1 + 2z + 6z^2 + 2z^3 - z^4)/8.
    const LaurentPolynomial b1 = GetDifferenceSymbol(a, 2, 1);
    EXPECT_EQ(b1, Poly(-3, {-1, 2, 6, 2, -1}, 8));
    // ||S_b|| = max(1 + 6 + 1, 2 + 2)/8 = 1; L = 2, 3 (fraction script): 3/4, 1/2.
    const std::vector<Rational> norms = GetIteratedNorms(b1, 2, Small(3));
    ASSERT_EQ(norms.size(), 3u);
    EXPECT_EQ(norms[0], 1);
    EXPECT_EQ(norms[1], Q(3, 4));
    EXPECT_EQ(norms[2], Q(1, 2));
    EXPECT_EQ(FindContractiveStep(a, 2, 1, Small(8)), 2);
    // Four sum rules: no difference scheme beyond b^(3).
    EXPECT_NO_THROW(GetDifferenceSymbol(a, 2, 3));
    EXPECT_THROW(GetDifferenceSymbol(a, 2, 4), std::invalid_argument);
}

TEST(Analysis, CubicBSplineIsExactlyC2WithExponent3) {
    // a(z) = (1+z)^4 / (8 z^2): K = 4, c = z^-2, so Rioul gives 3 at L = 1;
    // b^(2) = (1+z)/(2 z^2) has norm 1/2, b^(3) = z^-2 norm 1 at every L: C^2 exactly.
    const LaurentPolynomial a = Poly(-2, {1, 4, 6, 4, 1}, 8);
    const SymbolFactorization f = FactorizeSymbol(a, 2);
    EXPECT_EQ(f.sumRules, 4);
    EXPECT_EQ(f.remainder, Poly(-2, {1}, 1));
    const ContinuityProof proof = ProveContinuity(a, 2, Small(6));
    EXPECT_EQ(proof.order, 2);
    EXPECT_EQ(proof.steps, 1);
    EXPECT_EQ(proof.norm, Q(1, 2));
    EXPECT_DOUBLE_EQ(ComputeHolderLowerBound(f, 2, Small(4)).value, 3.0);
    // The 5 x 5 matrix has 1, 1/2, 1/4, 1/8, 1/8: the second 1/8 bounds alpha by 3.
    const CurveSpectrum spectrum = ComputeCurveSpectrum(a, 2);
    EXPECT_NEAR(ComputeHolderUpperBound(spectrum, 2, 4).value, 3.0, 1e-9);
}

TEST(Analysis, BinaryFourPointIsC1WithHolderExponent2) {
    // math.md section 7: C^1, Hoelder exponent 2 (not attained).
    const CurveAnalysis a = AnalyzeCurveScheme(LagrangeMask(2, 4));
    EXPECT_EQ(a.factorization.sumRules, 4);
    EXPECT_EQ(a.generationDegree, 3);
    EXPECT_EQ(a.reproductionDegree, 3);
    EXPECT_EQ(a.support, std::make_pair(-3, 3));
    EXPECT_EQ(a.continuity.order, 1);
    EXPECT_EQ(a.continuity.steps, 2);
    EXPECT_EQ(a.continuity.norm, Q(3, 4));
    // ||S_c|| = max(1/2 + 1/2, 2) = 2: 4 - 1 - log2 2 = 2.
    EXPECT_DOUBLE_EQ(a.holderLower.value, 2.0);
    // 1/4 is a double, defective eigenvalue (exactly: det(M - I/4) = 0 on the 7 x 7
    // matrix of |q| <= 3), so double precision finds it to about 1e-8 only; the exact
    // refinement recovers 1/4.
    EXPECT_NEAR(std::abs(a.holderUpper.lambda), 0.25, 1e-6);
    EXPECT_TRUE(a.holderUpper.exact);
    EXPECT_EQ(a.holderUpper.exactLambda, Q(1, 4));
    EXPECT_DOUBLE_EQ(a.holderUpper.value, 2.0);
    EXPECT_EQ(a.spectrum.halfWidth, 3);
    EXPECT_EQ(CharacteristicValue(LagrangeMask(2, 4), 3, Q(1, 4)), 0);
}

TEST(Analysis, BinarySixPointIsC2WithHolderExponent2830) {
    const CurveAnalysis a = AnalyzeCurveScheme(LagrangeMask(2, 6));
    EXPECT_EQ(a.factorization.sumRules, 6);
    EXPECT_EQ(a.continuity.order, 2);
    // b^(2) = (3, -9, -7, 45, 45, -7, -9, 3)/64: norm 1 at L = 1, 91/128 at L = 2
    // (fraction script).
    EXPECT_EQ(GetDifferenceSymbol(a.symbol, 2, 2), Poly(-5, {3, -9, -7, 45, 45, -7, -9, 3}, 64));
    EXPECT_EQ(a.continuity.steps, 2);
    EXPECT_EQ(a.continuity.norm, Q(91, 128));
    // Published: alpha about 2.830. Exactly: lambda* = 9/64 (det(M - 9/64 I) = 0 on the
    // 11 x 11 matrix), alpha <= 6 - 2 log2 3 = 2.83007...
    EXPECT_EQ(a.spectrum.halfWidth, 5);
    EXPECT_EQ(CharacteristicValue(LagrangeMask(2, 6), 5, Q(9, 64)), 0);
    EXPECT_NEAR(a.holderUpper.value, 6 - 2 * std::log2(3.0), 1e-9);
    EXPECT_EQ(a.holderUpper.exactLambda, Q(9, 64));
    EXPECT_NEAR(a.holderUpper.value, 2.830, 5e-4);
    EXPECT_LE(a.holderLower.value, a.holderUpper.value);
    EXPECT_GT(a.holderLower.value, 2.8);
}

TEST(Analysis, BinaryEightPointIsC3WithHolderExponent3551) {
    const CurveAnalysis a = AnalyzeCurveScheme(LagrangeMask(2, 8));
    EXPECT_EQ(a.factorization.sumRules, 8);
    EXPECT_EQ(a.continuity.order, 3);
    EXPECT_NEAR(a.holderUpper.value, 3.551, 5e-4);
    EXPECT_FALSE(a.holderUpper.exact); // lambda* = 0.0853106... is not a short fraction
    EXPECT_LE(a.holderLower.value, a.holderUpper.value);
    EXPECT_GT(a.holderLower.value, 3.5);
}

TEST(Analysis, TernaryAndQuaternaryFourPointExponentsAreExact) {
    // Ternary: c = z^-5 (-4 + 11 z - 4 z^2)/3, one coefficient per residue class, so
    // ||S_c^1|| = 11/3 and Rioul gives 3 - log3(11/3) = 4 - log3 11; the eigenvalue 11/81
    // (exact: det(M - 11/81 I) = 0) gives the same upper bound: alpha = 4 - log3 11.
    const CurveAnalysis t = AnalyzeCurveScheme(LagrangeMask(3, 4));
    EXPECT_EQ(t.factorization.remainder, Poly(-5, {-4, 11, -4}, 3));
    EXPECT_EQ(GetIteratedNorms(t.factorization.remainder, 3, Small(1))[0], Q(11, 3));
    const double exact = 4 - std::log(11.0) / std::log(3.0);
    EXPECT_NEAR(t.holderLower.value, exact, 1e-12);
    EXPECT_NEAR(t.holderUpper.value, exact, 1e-9);
    EXPECT_EQ(CharacteristicValue(LagrangeMask(3, 4), t.spectrum.halfWidth, Q(11, 81)), 0);
    EXPECT_EQ(t.holderUpper.exactLambda, Q(11, 81));
    // The exact test agrees with the independent determinant, also where it is not zero.
    EXPECT_TRUE(IsExactEigenvalue(t.symbol, 3, t.spectrum.halfWidth, Q(11, 81)));
    EXPECT_FALSE(IsExactEigenvalue(t.symbol, 3, t.spectrum.halfWidth, Q(11, 80)));
    EXPECT_NE(CharacteristicValue(LagrangeMask(3, 4), t.spectrum.halfWidth, Q(11, 80)), 0);
    // C^1 at L = 1: b^(1) = (-4, 3, 6, 17, 6, 3, -4)/27 (fraction script), norm 25/27.
    EXPECT_EQ(GetDifferenceSymbol(t.symbol, 3, 1), Poly(-5, {-4, 3, 6, 17, 6, 3, -4}, 27));
    EXPECT_EQ(t.continuity.order, 1);
    EXPECT_EQ(t.continuity.steps, 1);
    EXPECT_EQ(t.continuity.norm, Q(25, 27));
    // Quaternary (c by fraction script): c = (-5, 12, -5)/2, so 3 - log4 6; eigenvalue 3/32.
    const CurveAnalysis q = AnalyzeCurveScheme(LagrangeMask(4, 4));
    EXPECT_EQ(q.factorization.remainder, Poly(-7, {-5, 12, -5}, 2));
    EXPECT_NEAR(q.holderLower.value, 3 - std::log(6.0) / std::log(4.0), 1e-12);
    EXPECT_NEAR(q.holderUpper.value, 3 - std::log(6.0) / std::log(4.0), 1e-9);
    EXPECT_EQ(CharacteristicValue(LagrangeMask(4, 4), q.spectrum.halfWidth, Q(3, 32)), 0);
}

TEST(Analysis, TensionOfTheCodeBaseIsMinusTheClassicalW) {
    // The rule of shift 1 is (A_1, 1/2 - A_1, 1/2 - A_1, A_1) (math.md section 2 with the
    // inner nodes 0, 1), the classical (-w, 1/2 + w, 1/2 + w, -w): A_1 = -w = -omega/16.
    for (const Rational& w : {Q(1, 16), Q(1, 10), Q(-1, 32)}) {
        const LagrangeMask m(2, 4, GetFamilyTensions(2, 4, w));
        EXPECT_EQ(m.GetTensions(), std::vector<Rational>({-w}));
        EXPECT_EQ(m.GetRule(1), std::vector<Rational>({-w, Q(1, 2) + w, Q(1, 2) + w, -w}));
    }
    EXPECT_EQ(LagrangeMask::GetDefaultTensions(2, 0), std::vector<Rational>({Q(-1, 16)}));
}

TEST(Analysis, FourPointTwoStepTestProvesC1ForWBelowSqrt5Minus1Over8) {
    // math.md: C^1 for 0 < w < (sqrt5 - 1)/8 = 0.154508... by the two-step test.
    auto twoStepNorm = [](const Rational& w) {
        const LagrangeMask m(2, 4, GetFamilyTensions(2, 4, w));
        return GetIteratedNorms(GetDifferenceSymbol(m.GetSymbol(), 2, 1), 2, Small(2)).back();
    };
    EXPECT_EQ(twoStepNorm(0), 1); // linear interpolation: b^(1) = z^-1
    EXPECT_LT(twoStepNorm(Q(1, 1000)), 1);
    EXPECT_LT(twoStepNorm(Q(1545, 10000)), 1);
    EXPECT_GT(twoStepNorm(Q(1546, 10000)), 1);
    EXPECT_GT(twoStepNorm(Q(-1, 100)), 1);

    const TensionScan scan = ScanTension(2, 4, 1, QuickScan(6));
    ASSERT_TRUE(scan.twoStep.found);
    const double limit = (std::sqrt(5.0) - 1) / 8;
    EXPECT_NEAR(RoundTo<double>(scan.twoStep.lo), 0.0, 1e-4);
    EXPECT_NEAR(RoundTo<double>(scan.twoStep.hi), limit, 1e-4);
    EXPECT_LT(RoundTo<double>(scan.twoStep.hi), limit); // a passing sample is inside
    EXPECT_GT(RoundTo<double>(scan.twoStep.hiFail), limit);
    EXPECT_EQ(scan.twoStep.interiorFailures, 0);
    // More steps certify more.
    ASSERT_TRUE(scan.certified.found);
    EXPECT_GT(scan.certified.hi, scan.twoStep.hi + Q(1, 100));
    EXPECT_GT(scan.certified.hiSteps, 2);
}

TEST(Analysis, TernaryFamilyReproducesQuadraticsAndIsC2For1Over15To1Over9) {
    // mu = 1/27 is the Lagrange (cubic) scheme; the family is the line A_1 + A_2 = -1/9,
    // which we derive as the tensions that reproduce x^2 (1/3 + 2 (A_1 + A_2) = 1/9).
    EXPECT_EQ(GetFamilyTensions(3, 4, Q(1, 27)), LagrangeMask::GetDefaultTensions(3, 0));
    EXPECT_EQ(LagrangeMask(3, 4, GetFamilyTensions(3, 4, Q(1, 10))).GetReproductionDegree(), 2);
    EXPECT_EQ(LagrangeMask(3, 4, {Q(-1, 18), Q(0)}).GetReproductionDegree(), 1);
    // Hassan, Ivrissimtzis, Dodgson and Sabin: C^2 for 1/15 < mu < 1/9. The two-step norm
    // of b^(2) is exactly 1 at both ends and below 1 just inside (fraction script:
    // 15976009/16000000 at 1/15 + 1/10000).
    auto c2Norm = [](const Rational& mu) {
        const LagrangeMask m(3, 4, GetFamilyTensions(3, 4, mu));
        return GetIteratedNorms(GetDifferenceSymbol(m.GetSymbol(), 3, 2), 3, Small(2)).back();
    };
    EXPECT_EQ(c2Norm(Q(1, 15)), 1);
    EXPECT_EQ(c2Norm(Q(1, 9)), 1);
    EXPECT_EQ(c2Norm(Q(1, 15) + Q(1, 10000)), Q(15976009, 16000000));
    EXPECT_LT(c2Norm(Q(1, 9) - Q(1, 10000)), 1);
    const TensionScan scan = ScanTension(3, 4, 2, QuickScan(3));
    ASSERT_TRUE(scan.twoStep.found);
    EXPECT_NEAR(RoundTo<double>(scan.twoStep.lo), 1.0 / 15, 1e-4);
    EXPECT_NEAR(RoundTo<double>(scan.twoStep.hi), 1.0 / 9, 1e-4);
    EXPECT_EQ(ProveContinuity(LagrangeMask(3, 4, GetFamilyTensions(3, 4, Q(1, 11))).GetSymbol(), 3,
                              Small(4))
                  .order,
              2);
}

TEST(Analysis, ScansAreRefusedOutsideTheFourPointFamilies) {
    EXPECT_THROW(ScanTension(2, 6, 1), std::invalid_argument);
    EXPECT_THROW(ScanTension(4, 4, 1), std::invalid_argument);
}

TEST(Analysis, LogBaseOfHugeRationals) {
    // 3^200 / 2^10 overflows a double; its log_3 does not.
    const Rational x(boost::multiprecision::pow(isubd::mask::Integer(3), 200), 1024);
    EXPECT_NEAR(LogBase(x, 3), 200 - 10 * std::log(2.0) / std::log(3.0), 1e-9);
}
