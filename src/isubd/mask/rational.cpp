#include "isubd/mask/rational.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace isubd {
namespace mask {

namespace {

bool IsDigits(const std::string& s) {
    if (s.empty()) {
        return false;
    }
    for (char c : s) {
        if (!std::isdigit(static_cast<unsigned char>(c))) {
            return false;
        }
    }
    return true;
}

// Digits as an integer. Leading zeros are dropped first: Boost reads "0..." as octal.
Integer FromDigits(const std::string& digits) {
    const std::size_t first = digits.find_first_not_of('0');
    return first == std::string::npos ? Integer(0) : Integer(digits.substr(first));
}

// Reads [+-]digits[.digits][e[+-]digits] exactly.
bool ParseDecimal(const std::string& text, Rational& out) {
    std::size_t pos = 0;
    bool negative = false;
    if (pos < text.size() && (text[pos] == '+' || text[pos] == '-')) {
        negative = text[pos] == '-';
        ++pos;
    }
    std::size_t ePos = text.find_first_of("eE", pos);
    std::string mantissa =
        text.substr(pos, ePos == std::string::npos ? std::string::npos : ePos - pos);
    long exponent = 0;
    if (ePos != std::string::npos) {
        std::string e = text.substr(ePos + 1);
        bool eNegative = false;
        if (!e.empty() && (e[0] == '+' || e[0] == '-')) {
            eNegative = e[0] == '-';
            e = e.substr(1);
        }
        if (!IsDigits(e) || e.size() > 4) {
            return false;
        }
        exponent = std::stol(e) * (eNegative ? -1 : 1);
    }
    std::size_t dot = mantissa.find('.');
    std::string intPart = mantissa.substr(0, dot);
    std::string fracPart = dot == std::string::npos ? "" : mantissa.substr(dot + 1);
    if ((intPart.empty() && fracPart.empty()) || (!intPart.empty() && !IsDigits(intPart)) ||
        (!fracPart.empty() && !IsDigits(fracPart))) {
        return false;
    }
    const Integer digits = FromDigits(intPart + fracPart);
    exponent -= static_cast<long>(fracPart.size());
    const Integer scale =
        boost::multiprecision::pow(Integer(10), static_cast<unsigned>(std::labs(exponent)));
    out = exponent < 0 ? MakeRational(digits, scale) : Rational(digits * scale);
    if (negative) {
        out = -out;
    }
    return true;
}

} // namespace

Rational MakeRational(const Integer& num, const Integer& den) {
    return den < 0 ? Rational(Integer(-num), Integer(-den)) : Rational(num, den);
}

Integer GetCommonDenominator(const std::vector<Rational>& values) {
    Integer common = 1;
    for (const Rational& v : values) {
        common = lcm(common, denominator(v));
    }
    return common;
}

Rational ParseRational(const std::string& text) {
    std::size_t slash = text.find('/');
    if (slash != std::string::npos) {
        std::string num = text.substr(0, slash);
        std::string den = text.substr(slash + 1);
        std::string numDigits =
            (!num.empty() && (num[0] == '-' || num[0] == '+')) ? num.substr(1) : num;
        if (IsDigits(numDigits) && IsDigits(den)) {
            const Integer d = FromDigits(den);
            if (d == 0) {
                throw std::invalid_argument("'" + text + "' has a zero denominator");
            }
            const Rational r = MakeRational(FromDigits(numDigits), d);
            return num[0] == '-' ? Rational(-r) : r;
        }
    } else {
        Rational r;
        if (ParseDecimal(text, r)) {
            return r;
        }
    }
    throw std::invalid_argument("'" + text + "' is not a number (expected p, p/q or a decimal)");
}

namespace {

// Lowest bit of the significand: 0 for the "even" one of two neighbours.
bool IsEvenSignificand(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return (bits & 1u) == 0;
}

bool IsEvenSignificand(float x) {
    std::uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return (bits & 1u) == 0;
}

// Within one ulp of value: a quotient of 63 to 64 bits, rounded once to double and scaled.
double NearlyRound(const Rational& value) {
    if (value == 0) {
        return 0;
    }
    const Integer num = abs(numerator(value)), den = denominator(value);
    const long shift = 63 - (static_cast<long>(msb(num)) - static_cast<long>(msb(den)));
    const Integer q = shift >= 0 ? Integer((num << static_cast<unsigned>(shift)) / den)
                                 : Integer(num / (den << static_cast<unsigned>(-shift)));
    const double magnitude = std::ldexp(q.convert_to<double>(), static_cast<int>(-shift));
    return value < 0 ? -magnitude : magnitude;
}

} // namespace

template <class REAL>
REAL RoundTo(const Rational& value) {
    // The nearest REAL is the guess or one of its neighbours.
    REAL guess = static_cast<REAL>(NearlyRound(value));
    REAL best = guess;
    Rational bestError = abs(value - Rational(static_cast<double>(guess)));
    const REAL inf = std::numeric_limits<REAL>::infinity();
    for (REAL candidate : {std::nextafter(guess, -inf), std::nextafter(guess, inf)}) {
        if (!std::isfinite(candidate)) {
            continue;
        }
        Rational error = abs(value - Rational(static_cast<double>(candidate)));
        if (error < bestError || (error == bestError && IsEvenSignificand(candidate))) {
            best = candidate;
            bestError = error;
        }
    }
    return best;
}

template float RoundTo<float>(const Rational&);
template double RoundTo<double>(const Rational&);

std::string ToString(const Rational& value) {
    return value.str();
}

Rational Binomial(int n, int k) {
    if (k < 0 || n < 0 || k > n) {
        return 0;
    }
    Integer b = 1; // C(n, i) for i = 1 .. k, each step an exact division
    for (int i = 1; i <= k; ++i) {
        b = b * (n - k + i) / i;
    }
    return Rational(b);
}

Rational Factorial(int n) {
    Integer f = 1;
    for (int i = 2; i <= n; ++i) {
        f *= i;
    }
    return Rational(f);
}

std::vector<Rational> LagrangeWeights(const std::vector<Rational>& nodes, const Rational& x) {
    // Each factor (x - x_j) / (x_i - x_j) in integers, x = a/b and x_k = c_k/d_k:
    // (a d_j - c_j b) d_i / (b (c_i d_j - c_j d_i)). Products of integers and one reduction
    // per weight are several times faster than reducing after every factor.
    const Integer a = numerator(x), b = denominator(x);
    std::vector<Rational> weights(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const Integer ci = numerator(nodes[i]), di = denominator(nodes[i]);
        Integer num = 1, den = 1;
        for (std::size_t j = 0; j < nodes.size(); ++j) {
            if (j != i) {
                const Integer cj = numerator(nodes[j]), dj = denominator(nodes[j]);
                num *= (a * dj - cj * b) * di;
                den *= b * (ci * dj - cj * di);
            }
        }
        weights[i] = MakeRational(num, den);
    }
    return weights;
}

std::vector<Rational> LagrangeWeights(int first, int last, const Rational& x) {
    std::vector<Rational> nodes;
    for (int i = first; i <= last; ++i) {
        nodes.emplace_back(i);
    }
    return LagrangeWeights(nodes, x);
}

} // namespace mask
} // namespace isubd
