#ifndef ISUBD_MASK_RATIONAL_H
#define ISUBD_MASK_RATIONAL_H

#include <boost/multiprecision/cpp_int.hpp>

#include <string>
#include <vector>

namespace isubd {
namespace mask {

/// Exact integer and rational numbers (Boost.Multiprecision's cpp_int, header-only, so that a
/// program using isubd's schemes needs no multiprecision library at run time). Arbitrary
/// precision because mask denominators grow like n^(2N+3) (2N+3)! and overflow 64-bit
/// integers already for n = 8, N = 4. Expression templates are off: these are plain values.
/// A Rational is always canonical (reduced, positive denominator).
using Integer = boost::multiprecision::number<boost::multiprecision::cpp_int_backend<>,
                                              boost::multiprecision::et_off>;
using Rational = boost::multiprecision::number<
    boost::multiprecision::rational_adaptor<boost::multiprecision::cpp_int_backend<>>,
    boost::multiprecision::et_off>;

/// num / den in lowest terms. Boost 1.74 refuses a negative denominator: this takes any.
/// \pre den != 0
Rational MakeRational(const Integer& num, const Integer& den);

/// The least common multiple of the denominators (1 for none): values times it are integers.
Integer GetCommonDenominator(const std::vector<Rational>& values);

/// Parses "p", "p/q", or a decimal such as "-0.0625" or "1.5e-2" exactly (a decimal is
/// read as the fraction it spells, not as the nearest double).
/// Throws std::invalid_argument naming the text when it is not a finite number.
Rational ParseRational(const std::string& text);

/// The REAL (float or double) nearest to value, ties to even: correctly rounded (the
/// conversion that comes with the number type does not promise it).
template <class REAL>
REAL RoundTo(const Rational& value);

/// "p/q" in lowest terms, or "p" when q == 1.
std::string ToString(const Rational& value);

/// Binomial coefficient C(n, k) as a rational (0 outside 0 <= k <= n).
Rational Binomial(int n, int k);

/// Factorial n! as a rational.
Rational Factorial(int n);

/// Weights of the Lagrange basis on the given nodes, evaluated at x:
/// p(x) = sum_i weights[i] p(nodes[i]) for every polynomial p of degree < nodes.size().
/// Precondition: the nodes are distinct.
std::vector<Rational> LagrangeWeights(const std::vector<Rational>& nodes, const Rational& x);

/// The same for the integer nodes first, first + 1, ..., last.
std::vector<Rational> LagrangeWeights(int first, int last, const Rational& x);

} // namespace mask
} // namespace isubd

#endif // ISUBD_MASK_RATIONAL_H
