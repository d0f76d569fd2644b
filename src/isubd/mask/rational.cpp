#include "isubd/mask/rational.h"

#include <cctype>
#include <cmath>
#include <cstdint>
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
    mpz_class digits(intPart + fracPart, 10);
    exponent -= static_cast<long>(fracPart.size());
    mpz_class scale;
    mpz_ui_pow_ui(scale.get_mpz_t(), 10,
                  static_cast<unsigned long>(exponent < 0 ? -exponent : exponent));
    out = exponent < 0 ? Rational(digits, scale) : Rational(digits * scale);
    out.canonicalize();
    if (negative) {
        out = -out;
    }
    return true;
}

} // namespace

Rational ParseRational(const std::string& text) {
    std::size_t slash = text.find('/');
    if (slash != std::string::npos) {
        std::string num = text.substr(0, slash);
        std::string den = text.substr(slash + 1);
        std::string numDigits =
            (!num.empty() && (num[0] == '-' || num[0] == '+')) ? num.substr(1) : num;
        if (IsDigits(numDigits) && IsDigits(den)) {
            mpz_class d(den, 10);
            if (d == 0) {
                throw std::invalid_argument("'" + text + "' has a zero denominator");
            }
            Rational r(mpz_class(numDigits, 10), d);
            r.canonicalize();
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

} // namespace

template <class REAL>
REAL RoundTo(const Rational& value) {
    // mpq_get_d truncates toward zero; the nearest REAL is it or one of its neighbours.
    REAL guess = static_cast<REAL>(value.get_d());
    REAL best = guess;
    Rational bestError = abs(value - Rational(static_cast<double>(guess)));
    const REAL inf = std::numeric_limits<REAL>::infinity();
    for (REAL candidate : {std::nextafter(guess, -inf), std::nextafter(guess, inf)}) {
        if (!std::isfinite(candidate)) {
            continue;
        }
        Rational error = abs(value - Rational(static_cast<double>(candidate)));
        int order = cmp(error, bestError);
        if (order < 0 || (order == 0 && IsEvenSignificand(candidate))) {
            best = candidate;
            bestError = error;
        }
    }
    return best;
}

template float RoundTo<float>(const Rational&);
template double RoundTo<double>(const Rational&);

std::string ToString(const Rational& value) {
    return value.get_str(10);
}

Rational Binomial(int n, int k) {
    if (k < 0 || n < 0 || k > n) {
        return 0;
    }
    mpz_class b;
    mpz_bin_uiui(b.get_mpz_t(), static_cast<unsigned long>(n), static_cast<unsigned long>(k));
    return Rational(b);
}

Rational Factorial(int n) {
    mpz_class f;
    mpz_fac_ui(f.get_mpz_t(), static_cast<unsigned long>(n < 0 ? 0 : n));
    return Rational(f);
}

std::vector<Rational> LagrangeWeights(const std::vector<Rational>& nodes, const Rational& x) {
    std::vector<Rational> weights(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        Rational w = 1;
        for (std::size_t j = 0; j < nodes.size(); ++j) {
            if (j != i) {
                w *= (x - nodes[j]) / (nodes[i] - nodes[j]);
            }
        }
        weights[i] = w;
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
