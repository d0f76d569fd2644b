#ifndef ISUBD_MASK_LAURENT_POLYNOMIAL_H
#define ISUBD_MASK_LAURENT_POLYNOMIAL_H

#include "isubd/mask/rational.h"

#include <string>
#include <vector>

namespace isubd {
namespace mask {

/// A Laurent polynomial sum_k c_k z^k with exact rational coefficients: the symbol of a
/// subdivision mask. Stored as the lowest power and a dense coefficient list, kept trimmed
/// (no zero coefficient at either end; the zero polynomial has no coefficients).
class LaurentPolynomial {
public:
    LaurentPolynomial() = default;

    /// c[0] z^lowPower + c[1] z^(lowPower+1) + ...
    LaurentPolynomial(int lowPower, std::vector<Rational> coefficients);

    /// The monomial c z^power.
    static LaurentPolynomial Monomial(int power, const Rational& c = 1);

    bool IsZero() const { return _coefficients.empty(); }
    /// Lowest and highest power with a non-zero coefficient (0 and -1 for the zero polynomial).
    int GetLowPower() const { return _lowPower; }
    int GetHighPower() const { return _lowPower + static_cast<int>(_coefficients.size()) - 1; }
    /// Coefficient of z^power (0 outside the stored range).
    Rational GetCoefficient(int power) const;
    const std::vector<Rational>& GetCoefficients() const { return _coefficients; }

    Rational Evaluate(const Rational& z) const;

    LaurentPolynomial operator+(const LaurentPolynomial& other) const;
    LaurentPolynomial operator-(const LaurentPolynomial& other) const;
    LaurentPolynomial operator*(const LaurentPolynomial& other) const;
    LaurentPolynomial operator*(const Rational& c) const;
    bool operator==(const LaurentPolynomial& other) const;
    bool operator!=(const LaurentPolynomial& other) const { return !(*this == other); }

    /// Exact division by a divisor: true and the quotient when the remainder is zero.
    /// Division is of the ordinary polynomials z^-low * p(z); the power offsets are carried.
    bool DivideExactly(const LaurentPolynomial& divisor, LaurentPolynomial& quotient) const;

    /// p(z^factor): the symbol of the scheme applied on a grid refined by `factor`.
    LaurentPolynomial Dilate(int factor) const;

    /// Human-readable form, e.g. "(-1/16) z^-3 + (9/16) z^-1 + 1 + ...".
    std::string ToString() const;

private:
    void Trim();

    int _lowPower = 0;
    std::vector<Rational> _coefficients;
};

} // namespace mask
} // namespace isubd

#endif // ISUBD_MASK_LAURENT_POLYNOMIAL_H
