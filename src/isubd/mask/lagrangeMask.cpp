#include "isubd/mask/lagrangeMask.h"

#include <stdexcept>

namespace isubd {
namespace mask {

namespace {

std::string Str(int i) {
    return std::to_string(i);
}

// Euclidean division k = n q + r with 0 <= r < n.
void DivMod(int k, int n, int& q, int& r) {
    q = k / n;
    r = k % n;
    if (r < 0) {
        r += n;
        --q;
    }
}

// A rule as integers over one denominator: the sums below are then integer arithmetic,
// several times faster than rationals, which reduce after every operation.
struct IntegerRule {
    std::vector<Integer> numerators; // weight times denominator, per node
    Integer denominator;
};

// p(i + x) sampled exactly at the rule's nodes and evaluated by it, for p(t) = t^degree:
// sum_mu w_mu mu^degree = (s/n)^degree, in integers.
bool ReproducesMonomial(const LagrangeMask& mask, const std::vector<IntegerRule>& rules,
                        int degree) {
    const unsigned d = static_cast<unsigned>(degree);
    const Integer scale = boost::multiprecision::pow(Integer(mask.GetArity()), d);
    for (int s = 0; s < mask.GetArity(); ++s) {
        const IntegerRule& rule = rules[static_cast<std::size_t>(s)];
        Integer value = 0;
        for (int mu = mask.GetFirstNode(); mu <= mask.GetLastNode(); ++mu) {
            value += rule.numerators[static_cast<std::size_t>(mu - mask.GetFirstNode())] *
                     boost::multiprecision::pow(Integer(mu), d);
        }
        if (value * scale != boost::multiprecision::pow(Integer(s), d) * rule.denominator) {
            return false;
        }
    }
    return true;
}

} // namespace

std::vector<Rational> LagrangeMask::GetDefaultTensions(int arity, int halfWidth) {
    std::vector<Rational> tensions;
    for (int s = 1; s < arity; ++s) {
        const Rational x(s, arity);
        tensions.push_back(LagrangeWeights(-halfWidth - 1, halfWidth + 2, x).front());
    }
    return tensions;
}

LagrangeMask::LagrangeMask(int arity, int numPoints, std::vector<Rational> tensions, Rational v)
    : _arity(arity)
    , _halfWidth((numPoints - 4) / 2)
    , _defaultTension(tensions.empty())
    , _tensions(std::move(tensions))
    , _v(std::move(v)) {
    if (arity < 2 || arity > kMaxArity) {
        throw std::invalid_argument("arity " + Str(arity) +
                                    " is not supported (need 2 <= n <= " + Str(kMaxArity) + ")");
    }
    if (numPoints < 4 || numPoints % 2 != 0 || _halfWidth > kMaxHalfWidth) {
        throw std::invalid_argument(
            "points " + Str(numPoints) +
            " is not of the form 2N+4 with 0 <= N <= " + Str(kMaxHalfWidth) + " (4, 6, 8, ...)");
    }
    if (_defaultTension) {
        _tensions = GetDefaultTensions(arity, _halfWidth);
    } else if (static_cast<int>(_tensions.size()) != arity - 1) {
        throw std::invalid_argument("a " + Str(arity) + "-ary scheme takes " + Str(arity - 1) +
                                    " tension(s) A_1..A_" + Str(arity - 1) + ", got " +
                                    Str(static_cast<int>(_tensions.size())));
    }

    const int N = _halfWidth;
    const int first = GetFirstNode();
    const int count = GetNumPoints();
    // Lagrange basis of the inner 2N+2 nodes -N .. N+1, at the outer nodes.
    const std::vector<Rational> atLeft = LagrangeWeights(-N, N + 1, Rational(-N - 1));
    const std::vector<Rational> atRight = LagrangeWeights(-N, N + 1, Rational(N + 2));

    _rules.assign(arity, std::vector<Rational>(count));
    // Vertex rule: f_i + v * central difference of order 2N+2 on nodes -N-1 .. N+1.
    for (int mu = -N - 1; mu <= N + 1; ++mu) {
        int k = N + 1 - mu;
        Rational c = Binomial(2 * N + 2, k) * ((k % 2 == 0) ? 1 : -1);
        _rules[0][mu - first] = (mu == 0 ? Rational(1) : Rational(0)) + _v * c;
    }
    for (int s = 1; s < arity; ++s) {
        const Rational x(s, arity);
        const Rational& a = _tensions[s - 1];
        const Rational& b = _tensions[arity - s - 1];
        std::vector<Rational> inner = LagrangeWeights(-N, N + 1, x);
        std::vector<Rational>& rule = _rules[s];
        rule.front() = a;
        rule.back() = b;
        for (int i = 0; i < 2 * N + 2; ++i) {
            rule[i + 1] = inner[i] - a * atLeft[i] - b * atRight[i];
        }
    }
}

Rational LagrangeMask::GetWeight(int shift, int node) const {
    if (node < GetFirstNode() || node > GetLastNode()) {
        return 0;
    }
    return _rules.at(shift)[node - GetFirstNode()];
}

template <class REAL>
std::vector<REAL> LagrangeMask::GetRuleAs(int shift) const {
    std::vector<REAL> rule;
    for (const Rational& w : GetRule(shift)) {
        rule.push_back(RoundTo<REAL>(w));
    }
    return rule;
}

template std::vector<float> LagrangeMask::GetRuleAs<float>(int) const;
template std::vector<double> LagrangeMask::GetRuleAs<double>(int) const;

Rational LagrangeMask::GetCoefficient(int k) const {
    // a_{s - n mu} = w_mu(s): solve k = s - n mu with 0 <= s < n.
    int q, s;
    DivMod(k, _arity, q, s);
    return GetWeight(s, -q);
}

std::pair<int, int> LagrangeMask::GetSupport() const {
    LaurentPolynomial symbol = GetSymbol();
    return {symbol.GetLowPower(), symbol.GetHighPower()};
}

LaurentPolynomial LagrangeMask::GetSymbol() const {
    int reach = _arity * (_halfWidth + 2);
    std::vector<Rational> c;
    for (int k = -reach; k <= reach; ++k) {
        c.push_back(GetCoefficient(k));
    }
    return LaurentPolynomial(-reach, std::move(c));
}

bool LagrangeMask::SatisfiesSumRule() const {
    for (const std::vector<Rational>& rule : _rules) {
        Rational sum = 0;
        for (const Rational& w : rule) {
            sum += w;
        }
        if (sum != 1) {
            return false;
        }
    }
    return true;
}

bool LagrangeMask::IsSymmetric() const {
    int reach = _arity * (_halfWidth + 2);
    for (int k = 1; k <= reach; ++k) {
        if (GetCoefficient(k) != GetCoefficient(-k)) {
            return false;
        }
    }
    return true;
}

int LagrangeMask::GetReproductionDegree() const {
    int degree = -1;
    // A rule with 2N+4 weights cannot reproduce degree 2N+4 unless it is degenerate; the
    // bound keeps the loop finite for any input.
    std::vector<IntegerRule> rules;
    for (const std::vector<Rational>& weights : _rules) {
        IntegerRule rule{{}, GetCommonDenominator(weights)};
        for (const Rational& w : weights) {
            rule.numerators.push_back(numerator(w) * (rule.denominator / denominator(w)));
        }
        rules.push_back(std::move(rule));
    }
    while (degree < GetNumPoints() + 1 && ReproducesMonomial(*this, rules, degree + 1)) {
        ++degree;
    }
    return degree;
}

std::string LagrangeMask::GetName() const {
    return "lagrange-" + Str(_arity) + "ary-" + Str(GetNumPoints()) + "pt";
}

Rational ClosedFormCoefficient(int n, int N, int k, const std::vector<Rational>& tensions,
                               const Rational& v) {
    const int reach = n * (N + 2);
    if (k < 0) {
        k = -k; // symmetry a_k = a_{-k}
    }
    if (k >= reach) {
        return 0; // a_{n(N+2)} = 0 and beyond the support
    }
    // The free parameter a_{n(N+1)+s}, s = 1 .. n-1.
    auto freeParameter = [&](int s) -> Rational {
        if (!tensions.empty()) {
            return tensions.at(s - 1);
        }
        Rational num = 1;
        for (int m = -N - 2; m <= N; ++m) {
            num *= s + n * m;
        }
        Rational den = Factorial(2 * N + 3);
        for (int i = 0; i < 2 * N + 3; ++i) {
            den *= n;
        }
        return -num / den;
    };
    int j, s;
    DivMod(k, n, j, s);
    if (j == N + 1) {
        return s == 0 ? v : freeParameter(s);
    }
    Rational xi2 = Binomial(2 * N + 2, N + j + 1) * (((N + j) % 2 == 0) ? 1 : -1);
    if (s == 0) {
        return Rational(j == 0 ? 1 : 0) - v * xi2;
    }
    Rational xi3 = Binomial(2 * N + 2, N - j) * (((N + j + 1) % 2 == 0) ? 1 : -1);
    Rational num = 1;
    for (int b = -N - 1; b <= N; ++b) {
        num *= n * b + s;
    }
    Rational den = Factorial(N - j) * Factorial(N + j + 1) * (n * j + s);
    for (int i = 0; i < 2 * N + 1; ++i) {
        den *= n;
    }
    if ((N + 1 + j) % 2 != 0) {
        den = -den;
    }
    Rational xi1 = num / den;
    return xi1 - freeParameter(s) * xi2 - freeParameter(n - s) * xi3;
}

std::vector<Rational> ResolveTensions(int arity,
                                      const std::vector<std::vector<Rational>>& perShift) {
    if (static_cast<int>(perShift.size()) != arity - 1) {
        throw std::invalid_argument("a " + Str(arity) + "-ary scheme takes " + Str(arity - 1) +
                                    " tension(s), one per shift s = 1.." + Str(arity - 1) +
                                    ", got " + Str(static_cast<int>(perShift.size())));
    }
    std::vector<Rational> a;
    for (const std::vector<Rational>& given : perShift) {
        if (given.empty() || given.size() > 2) {
            throw std::invalid_argument("a tension is A_s or the pair A_s:B_s");
        }
        a.push_back(given[0]);
    }
    for (int s = 1; s < arity; ++s) {
        const std::vector<Rational>& given = perShift[s - 1];
        if (given.size() == 2 && given[1] != a[arity - s - 1]) {
            throw std::invalid_argument(
                "tension of shift " + Str(s) + " gives node N+2 the weight " + ToString(given[1]) +
                ", but symmetry (a_k = a_-k) requires B_" + Str(s) + " = A_" + Str(arity - s) +
                " = " + ToString(a[arity - s - 1]));
        }
    }
    return a;
}

} // namespace mask
} // namespace isubd
