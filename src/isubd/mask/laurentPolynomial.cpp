#include "isubd/mask/laurentPolynomial.h"

#include <algorithm>
#include <sstream>

namespace isubd {
namespace mask {

LaurentPolynomial::LaurentPolynomial(int lowPower, std::vector<Rational> coefficients)
    : _lowPower(lowPower)
    , _coefficients(std::move(coefficients)) {
    Trim();
}

LaurentPolynomial LaurentPolynomial::Monomial(int power, const Rational& c) {
    return LaurentPolynomial(power, {c});
}

void LaurentPolynomial::Trim() {
    while (!_coefficients.empty() && _coefficients.back() == 0) {
        _coefficients.pop_back();
    }
    const auto first = std::find_if(_coefficients.begin(), _coefficients.end(),
                                    [](const Rational& r) { return r != 0; });
    const std::ptrdiff_t lead = first - _coefficients.begin();
    _coefficients.erase(_coefficients.begin(), first);
    _lowPower = _coefficients.empty() ? 0 : _lowPower + static_cast<int>(lead);
}

Rational LaurentPolynomial::GetCoefficient(int power) const {
    int i = power - _lowPower;
    if (i < 0 || i >= static_cast<int>(_coefficients.size())) {
        return 0;
    }
    return _coefficients[i];
}

Rational LaurentPolynomial::Evaluate(const Rational& z) const {
    if (IsZero()) {
        return 0;
    }
    Rational acc = 0;
    for (auto it = _coefficients.rbegin(); it != _coefficients.rend(); ++it) {
        acc = acc * z + *it;
    }
    Rational scale = 1;
    Rational base = _lowPower < 0 ? Rational(1 / z) : z;
    for (int i = 0; i < std::abs(_lowPower); ++i) {
        scale *= base;
    }
    return acc * scale;
}

LaurentPolynomial LaurentPolynomial::operator+(const LaurentPolynomial& other) const {
    if (IsZero()) {
        return other;
    }
    if (other.IsZero()) {
        return *this;
    }
    int low = std::min(_lowPower, other._lowPower);
    int high = std::max(GetHighPower(), other.GetHighPower());
    std::vector<Rational> c(static_cast<std::size_t>(high - low + 1));
    for (int p = low; p <= high; ++p) {
        c[p - low] = GetCoefficient(p) + other.GetCoefficient(p);
    }
    return LaurentPolynomial(low, std::move(c));
}

LaurentPolynomial LaurentPolynomial::operator-(const LaurentPolynomial& other) const {
    return *this + other * Rational(-1);
}

LaurentPolynomial LaurentPolynomial::operator*(const LaurentPolynomial& other) const {
    if (IsZero() || other.IsZero()) {
        return LaurentPolynomial();
    }
    std::vector<Rational> c(_coefficients.size() + other._coefficients.size() - 1);
    for (std::size_t i = 0; i < _coefficients.size(); ++i) {
        for (std::size_t j = 0; j < other._coefficients.size(); ++j) {
            c[i + j] += _coefficients[i] * other._coefficients[j];
        }
    }
    return LaurentPolynomial(_lowPower + other._lowPower, std::move(c));
}

LaurentPolynomial LaurentPolynomial::operator*(const Rational& c) const {
    std::vector<Rational> coefficients = _coefficients;
    for (Rational& x : coefficients) {
        x *= c;
    }
    return LaurentPolynomial(_lowPower, std::move(coefficients));
}

bool LaurentPolynomial::operator==(const LaurentPolynomial& other) const {
    return _lowPower == other._lowPower && _coefficients == other._coefficients;
}

bool LaurentPolynomial::DivideExactly(const LaurentPolynomial& divisor,
                                      LaurentPolynomial& quotient) const {
    if (divisor.IsZero()) {
        return false;
    }
    if (IsZero()) {
        quotient = LaurentPolynomial();
        return true;
    }
    // Long division from the highest power down.
    std::vector<Rational> rem = _coefficients;
    const std::vector<Rational>& d = divisor._coefficients;
    if (rem.size() < d.size()) {
        return false;
    }
    std::vector<Rational> q(rem.size() - d.size() + 1);
    for (std::size_t k = q.size(); k-- > 0;) {
        Rational factor = rem[k + d.size() - 1] / d.back();
        q[k] = factor;
        for (std::size_t j = 0; j < d.size(); ++j) {
            rem[k + j] -= factor * d[j];
        }
    }
    for (const Rational& r : rem) {
        if (r != 0) {
            return false;
        }
    }
    quotient = LaurentPolynomial(_lowPower - divisor._lowPower, std::move(q));
    return true;
}

LaurentPolynomial LaurentPolynomial::Dilate(int factor) const {
    if (IsZero()) {
        return *this;
    }
    std::vector<Rational> c((_coefficients.size() - 1) * factor + 1);
    for (std::size_t i = 0; i < _coefficients.size(); ++i) {
        c[i * factor] = _coefficients[i];
    }
    return LaurentPolynomial(_lowPower * factor, std::move(c));
}

std::string LaurentPolynomial::ToString() const {
    if (IsZero()) {
        return "0";
    }
    std::ostringstream out;
    bool first = true;
    for (std::size_t i = 0; i < _coefficients.size(); ++i) {
        const Rational& c = _coefficients[i];
        if (c == 0) {
            continue;
        }
        int p = _lowPower + static_cast<int>(i);
        out << (first ? "" : " + ");
        first = false;
        bool unit = (c == 1) && p != 0;
        if (!unit) {
            out << (denominator(c) == 1 && c > 0 ? c.str() : "(" + c.str() + ")");
        }
        if (p != 0) {
            out << (unit ? "" : " ") << "z";
            if (p != 1) {
                out << "^" << p;
            }
        }
    }
    return out.str();
}

} // namespace mask
} // namespace isubd
