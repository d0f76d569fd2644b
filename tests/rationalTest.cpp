#include "isubd/mask/rational.h"
#include "isubd/mask/laurentPolynomial.h"

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using isubd::mask::LaurentPolynomial;
using isubd::mask::ParseRational;
using isubd::mask::Rational;
using isubd::mask::RoundTo;
using isubd::test::Q;

TEST(Rational, ParsesFractionsIntegersAndDecimalsExactly) {
    EXPECT_EQ(ParseRational("-5/81"), Q(-5, 81));
    EXPECT_EQ(ParseRational("10/30"), Q(1, 3));
    EXPECT_EQ(ParseRational("7"), Q(7, 1));
    EXPECT_EQ(ParseRational("-0.0625"), Q(-1, 16));
    EXPECT_EQ(ParseRational("0.1"), Q(1, 10)); // the decimal, not the nearest double
    EXPECT_EQ(ParseRational("1.5e-2"), Q(3, 200));
    EXPECT_EQ(ParseRational("+2E3"), Q(2000, 1));
    EXPECT_EQ(ParseRational(".5"), Q(1, 2));
}

TEST(Rational, RejectsWhatIsNotAFiniteNumber) {
    for (const char* bad :
         {"", "abc", "1/0", "1/", "/3", "1.2.3", "nan", "inf", "1e", "--1", "1/2/3", "0x10"}) {
        EXPECT_THROW(ParseRational(bad), std::invalid_argument) << bad;
    }
}

TEST(Rational, RoundsToNearestDoubleAndFloat) {
    // IEEE division is correctly rounded, so it is an independent reference.
    EXPECT_EQ(RoundTo<double>(Q(1, 3)), 1.0 / 3.0);
    EXPECT_EQ(RoundTo<double>(Q(-2, 3)), -2.0 / 3.0);
    EXPECT_EQ(RoundTo<float>(Q(1, 3)), 1.0f / 3.0f);
    EXPECT_EQ(RoundTo<float>(Q(-5, 81)), -5.0f / 81.0f);
    EXPECT_EQ(RoundTo<double>(Q(9, 16)), 0.5625);
    // A tie between two floats goes to the even significand.
    Rational tie = Rational(1) + Rational(1, 1 << 24);
    EXPECT_EQ(RoundTo<float>(tie), 1.0f);
    Rational tieUp = Rational(1) + Rational(3, 1 << 24);
    EXPECT_EQ(RoundTo<float>(tieUp), 1.0f + 2.0f / (1 << 23));
}

TEST(Rational, LagrangeWeightsInterpolatePolynomials) {
    // Nodes -1..2 at x = 1/2: the classical 4-point weights.
    std::vector<Rational> w = isubd::mask::LagrangeWeights(-1, 2, Q(1, 2));
    ASSERT_EQ(w.size(), 4u);
    EXPECT_EQ(w[0], Q(-1, 16));
    EXPECT_EQ(w[1], Q(9, 16));
    EXPECT_EQ(w[2], Q(9, 16));
    EXPECT_EQ(w[3], Q(-1, 16));
    EXPECT_EQ(isubd::mask::Binomial(6, 2), 15);
    EXPECT_EQ(isubd::mask::Factorial(5), 120);
}

TEST(LaurentPolynomial, ArithmeticDivisionAndEvaluation) {
    LaurentPolynomial onePlusZ(0, {1, 1});
    LaurentPolynomial p = onePlusZ * onePlusZ * LaurentPolynomial::Monomial(-1);
    EXPECT_EQ(p.GetLowPower(), -1);
    EXPECT_EQ(p.GetHighPower(), 1);
    EXPECT_EQ(p.GetCoefficient(0), 2);
    EXPECT_EQ(p.Evaluate(1), 4);
    EXPECT_EQ(p.Evaluate(2), Q(9, 2));
    LaurentPolynomial q;
    ASSERT_TRUE(p.DivideExactly(onePlusZ, q));
    EXPECT_EQ(q, onePlusZ * LaurentPolynomial::Monomial(-1));
    EXPECT_FALSE((p + LaurentPolynomial::Monomial(3)).DivideExactly(onePlusZ, q));
    EXPECT_EQ(onePlusZ.Dilate(2), LaurentPolynomial(0, {1, 0, 1}));
    EXPECT_TRUE((p - p).IsZero());
    EXPECT_EQ(LaurentPolynomial(0, {1, 0, Q(-1, 2)}).ToString(), "1 + (-1/2) z^2");
}
