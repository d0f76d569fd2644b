#include "isubd/analysis/analysis.h"

#include "isubd/analysis/subdivisionMatrix.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace isubd {
namespace analysis {

using mask::Integer;
using mask::RoundTo;
using mask::ToString;

namespace {

// p / sigma in O(len p): p (1 - z) = q (1 - z^n), so q_i = r_i + q_(i-n) with
// r = p (1 - z), and the division is exact when the last n values of that recurrence
// vanish. (Long division by sigma costs n times as much, which matters for n = 64.)
bool DivideBySigma(const LaurentPolynomial& p, int arity, LaurentPolynomial& quotient) {
    const std::vector<Rational>& c = p.GetCoefficients();
    const std::size_t n = static_cast<std::size_t>(arity);
    if (c.size() < n) {
        return false;
    }
    std::vector<Rational> q(c.size() + 1);
    for (std::size_t i = 0; i < q.size(); ++i) {
        q[i] = (i < c.size() ? c[i] : Rational(0)) - (i > 0 ? c[i - 1] : Rational(0));
        if (i >= n) {
            q[i] += q[i - n];
        }
    }
    for (std::size_t i = c.size() + 1 - n; i < q.size(); ++i) {
        if (q[i] != 0) {
            return false;
        }
    }
    q.resize(c.size() + 1 - n);
    quotient = LaurentPolynomial(p.GetLowPower(), std::move(q));
    return true;
}

Rational Fraction(long num, long den) {
    return mask::MakeRational(num, den);
}

Rational Power(const Rational& base, int exponent) {
    Rational p = 1;
    for (int i = 0; i < exponent; ++i) {
        p *= base;
    }
    return p;
}

// The symbol b as integers B over one denominator D, so that the iterated products are
// exact integer arithmetic (much faster than rationals, which reduce after every step).
struct IntegerSymbol {
    std::vector<Integer> coefficients;
    Integer denominator = 1;
};

IntegerSymbol ToIntegers(const LaurentPolynomial& b) {
    IntegerSymbol out;
    out.denominator = mask::GetCommonDenominator(b.GetCoefficients());
    for (const Rational& c : b.GetCoefficients()) {
        out.coefficients.emplace_back(numerator(c) *
                                      (out.denominator / boost::multiprecision::denominator(c)));
    }
    return out;
}

// max_r sum_j |B_L[r + period j]|, the numerator of the norm of S_b^L.
Integer MaxResidueSum(const std::vector<Integer>& coefficients, std::size_t period) {
    std::vector<Integer> sums(std::min(period, coefficients.size()));
    for (std::size_t k = 0; k < coefficients.size(); ++k) {
        sums[k % period] += abs(coefficients[k]);
    }
    Integer best = 0;
    for (const Integer& s : sums) {
        if (s > best) {
            best = s;
        }
    }
    return best;
}

// The symbol of the scheme for a tension of a family, and whether Dyn's test proves
// C^order: the L that proves it (0: none). exactSteps > 0 asks for that L only.
int TestFamilyMember(int arity, int points, int order, const Rational& t,
                     const AnalysisOptions& options, int exactSteps) {
    const LagrangeMask mask(arity, points, GetFamilyTensions(arity, points, t));
    if (exactSteps == 0) {
        return FindContractiveStep(mask.GetSymbol(), arity, order, options);
    }
    LaurentPolynomial b;
    try {
        b = GetDifferenceSymbol(mask.GetSymbol(), arity, order);
    } catch (const std::invalid_argument&) {
        return 0;
    }
    AnalysisOptions exact = options;
    exact.maxSteps = exactSteps;
    const std::vector<Rational> norms = GetIteratedNorms(b, arity, exact);
    return static_cast<int>(norms.size()) == exactSteps && norms.back() < 1 ? exactSteps : 0;
}

// Bisection between a passing and a failing sample until they are within the tolerance.
// Dyadic midpoints keep the samples short fractions.
template <class TEST>
void Bisect(const TEST& test, Rational& pass, int& passSteps, Rational& fail,
            const Rational& tolerance) {
    while (abs(pass - fail) > tolerance) {
        const Rational mid = (pass + fail) / 2;
        const int steps = test(mid);
        if (steps > 0) {
            pass = mid;
            passSteps = steps;
        } else {
            fail = mid;
        }
    }
}

// The interval around the first passing seed: expand by doubling steps until a sample
// fails (or the parameter leaves [-limit, limit]), then bisect each end.
template <class TEST>
TensionInterval FindInterval(const TEST& test, const std::vector<Rational>& seeds,
                             const ScanOptions& options) {
    TensionInterval interval;
    const Rational limit = 4;
    for (const Rational& seed : seeds) {
        const int steps = test(seed);
        if (steps == 0) {
            continue;
        }
        interval.found = true;
        for (int side : {-1, 1}) {
            Rational pass = seed, step = Fraction(1, 64);
            int passSteps = steps;
            Rational fail = pass + side * step;
            while (abs(fail) <= limit) {
                const int s = test(fail);
                if (s == 0) {
                    break;
                }
                pass = fail;
                passSteps = s;
                step *= 2;
                fail = pass + side * step;
            }
            Bisect(test, pass, passSteps, fail, options.tolerance);
            (side < 0 ? interval.lo : interval.hi) = pass;
            (side < 0 ? interval.loFail : interval.hiFail) = fail;
            (side < 0 ? interval.loSteps : interval.hiSteps) = passSteps;
        }
        // The bisection only certifies the endpoints; sample the inside as well.
        interval.interiorSamples = options.interiorSamples;
        for (int k = 1; k <= options.interiorSamples; ++k) {
            const Rational t = interval.lo + (interval.hi - interval.lo) *
                                                 Fraction(k, options.interiorSamples + 1);
            interval.interiorFailures += test(t) == 0 ? 1 : 0;
        }
        return interval;
    }
    return interval;
}

} // namespace

LaurentPolynomial GetSigma(int arity) {
    return LaurentPolynomial(0, std::vector<Rational>(static_cast<std::size_t>(arity), 1));
}

SymbolFactorization FactorizeSymbol(const LaurentPolynomial& symbol, int arity) {
    SymbolFactorization f;
    LaurentPolynomial q = symbol, next;
    while (!q.IsZero() && DivideBySigma(q, arity, next)) {
        q = next;
        ++f.sumRules;
    }
    // c = n^(K-1) a / sigma^K, so that a = n (sigma/n)^K c.
    f.remainder =
        f.sumRules == 0 ? q * Fraction(1, arity) : q * Power(Rational(arity), f.sumRules - 1);
    return f;
}

LaurentPolynomial GetDifferenceSymbol(const LaurentPolynomial& symbol, int arity, int order) {
    LaurentPolynomial q = symbol;
    bool divides = order >= 0;
    for (int i = 0; divides && i <= order; ++i) {
        divides = DivideBySigma(q, arity, q);
    }
    if (!divides) {
        throw std::invalid_argument("sigma^" + std::to_string(order + 1) +
                                    " does not divide the symbol: no difference scheme for C^" +
                                    std::to_string(order));
    }
    return q * Power(Rational(arity), order);
}

std::vector<Rational> GetIteratedNorms(const LaurentPolynomial& b, int arity,
                                       const AnalysisOptions& options, bool stopBelowOne) {
    std::vector<Rational> norms;
    if (b.IsZero()) {
        return norms;
    }
    const IntegerSymbol base = ToIntegers(b);
    std::vector<Integer> current = base.coefficients;
    Integer denominator = base.denominator;
    std::size_t period = static_cast<std::size_t>(arity); // n^L
    for (int L = 1; L <= options.maxSteps; ++L) {
        const Rational norm = mask::MakeRational(MaxResidueSum(current, period), denominator);
        norms.push_back(norm);
        if ((stopBelowOne && norm < 1) || L == options.maxSteps) {
            break;
        }
        // b_{L+1}(z) = b_L(z) b(z^(n^L)): the second factor is sparse.
        const std::size_t size = current.size() + (base.coefficients.size() - 1) * period;
        // The residue classes count too: a monomial b never grows, n^L would overflow.
        if (size > options.maxCoefficients || period > options.maxCoefficients / arity) {
            break;
        }
        std::vector<Integer> next(size);
        Integer product; // reused: the products are the inner loop's only allocations
        for (std::size_t i = 0; i < base.coefficients.size(); ++i) {
            if (base.coefficients[i] == 0) {
                continue;
            }
            for (std::size_t k = 0; k < current.size(); ++k) {
                boost::multiprecision::multiply(product, base.coefficients[i], current[k]);
                next[k + i * period] += product;
            }
        }
        current.swap(next);
        denominator *= base.denominator;
        period *= static_cast<std::size_t>(arity);
    }
    return norms;
}

int FindContractiveStep(const LaurentPolynomial& symbol, int arity, int order,
                        const AnalysisOptions& options, Rational* norm) {
    LaurentPolynomial b;
    try {
        b = GetDifferenceSymbol(symbol, arity, order);
    } catch (const std::invalid_argument&) {
        return 0;
    }
    const std::vector<Rational> norms = GetIteratedNorms(b, arity, options, true);
    if (norms.empty() || norms.back() >= 1) {
        return 0;
    }
    if (norm) {
        *norm = norms.back();
    }
    return static_cast<int>(norms.size());
}

ContinuityProof ProveContinuity(const LaurentPolynomial& symbol, int arity,
                                const AnalysisOptions& options) {
    ContinuityProof proof;
    for (int m = 0;; ++m) {
        Rational norm;
        const int steps = FindContractiveStep(symbol, arity, m, options, &norm);
        if (steps == 0) {
            return proof;
        }
        proof.order = m;
        proof.steps = steps;
        proof.norm = norm;
    }
}

double LogBase(const Rational& x, int base) {
    if (x <= 0) {
        return -std::numeric_limits<double>::infinity();
    }
    // log of a big integer: mantissa and binary exponent, so nothing overflows a double.
    auto logOf = [](const Integer& z) {
        // The top 64 bits as a double, scaled back by the bits shifted out.
        const unsigned bits = msb(z) + 1, dropped = bits > 64 ? bits - 64 : 0;
        const Integer top = z >> dropped;
        return std::log(top.convert_to<double>()) + static_cast<double>(dropped) * std::log(2.0);
    };
    return (logOf(numerator(x)) - logOf(boost::multiprecision::denominator(x))) /
           std::log(static_cast<double>(base));
}

HolderLowerBound ComputeHolderLowerBound(const SymbolFactorization& factorization, int arity,
                                         const AnalysisOptions& options) {
    HolderLowerBound bound;
    bound.value = -std::numeric_limits<double>::infinity();
    const std::vector<Rational> norms =
        GetIteratedNorms(factorization.remainder, arity, options, false);
    for (std::size_t i = 0; i < norms.size(); ++i) {
        const int L = static_cast<int>(i) + 1;
        const double value = factorization.sumRules - 1 - LogBase(norms[i], arity) / L;
        if (value > bound.value) {
            bound.value = value;
            bound.steps = L;
        }
    }
    return bound;
}

CurveSpectrum ComputeCurveSpectrum(const LaurentPolynomial& symbol, int arity) {
    CurveSpectrum spectrum;
    const int lo = symbol.GetLowPower(), hi = symbol.GetHighPower();
    // The basis function has support [lo, hi]/(n-1): the coarse points with
    // |q| <= max(-lo, hi)/(n-1) influence every neighbourhood of the vertex, so the window
    // holds at least those (with fewer, eigenvalues such as the cubic B-spline's second 1/8
    // are missed). Fine point p uses the coarse q with lo <= p - n q <= hi; the window
    // [-W, W] must hold those q for p = -W .. W. Floor division for negative numerators.
    auto floorDiv = [](int a, int b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); };
    int W = std::max(-lo, hi) / (arity - 1);
    while (floorDiv(W - lo, arity) > W || -floorDiv(W + hi, arity) < -W) {
        ++W;
    }
    spectrum.halfWidth = W;
    const int size = 2 * W + 1;
    std::vector<double> matrix;
    for (int p = -W; p <= W; ++p) {
        for (int q = -W; q <= W; ++q) {
            matrix.push_back(RoundTo<double>(symbol.GetCoefficient(p - arity * q)));
        }
    }
    spectrum.eigenvalues = GetEigenvaluesByModulus(matrix, size);
    return spectrum;
}

HolderUpperBound ComputeHolderUpperBound(const CurveSpectrum& spectrum, int arity, int sumRules) {
    std::vector<std::complex<double>> rest = spectrum.eigenvalues;
    // Remove one copy of each n^-j; multiple roots (Jordan blocks) come out perturbed by
    // about sqrt(machine epsilon), hence the tolerance.
    for (int j = 0; j < sumRules; ++j) {
        const double target = std::pow(static_cast<double>(arity), -j);
        auto closest =
            std::min_element(rest.begin(), rest.end(),
                             [&](const std::complex<double>& x, const std::complex<double>& y) {
                                 return std::abs(x - target) < std::abs(y - target);
                             });
        if (closest != rest.end() && std::abs(*closest - target) < 1e-6) {
            rest.erase(closest);
        }
    }
    HolderUpperBound bound;
    bound.value = std::numeric_limits<double>::infinity();
    if (!rest.empty() && std::abs(rest.front()) > 1e-12) {
        bound.lambda = rest.front(); // still sorted by decreasing modulus
        bound.value = -std::log(std::abs(bound.lambda)) / std::log(static_cast<double>(arity));
    }
    return bound;
}

bool IsExactEigenvalue(const LaurentPolynomial& symbol, int arity, int halfWidth,
                       const Rational& lambda) {
    const int W = halfWidth, size = 2 * W + 1;
    // One common denominator for the mask and lambda turns M - lambda I into integers.
    const Integer common = lcm(boost::multiprecision::denominator(lambda),
                               mask::GetCommonDenominator(symbol.GetCoefficients()));
    std::vector<std::vector<Integer>> m(size, std::vector<Integer>(size));
    for (int p = -W; p <= W; ++p) {
        for (int q = -W; q <= W; ++q) {
            const Rational entry =
                (symbol.GetCoefficient(p - arity * q) - (p == q ? lambda : Rational(0))) *
                Rational(common);
            m[p + W][q + W] = numerator(entry); // an integer: the denominator divides common
        }
    }
    // Bareiss: every division is exact, the last pivot is the determinant.
    Integer previous = 1;
    for (int k = 0; k < size - 1; ++k) {
        int pivot = k;
        while (pivot < size && m[pivot][k] == 0) {
            ++pivot;
        }
        if (pivot == size) {
            return true; // a zero column below the diagonal: singular
        }
        std::swap(m[pivot], m[k]);
        for (int i = k + 1; i < size; ++i) {
            for (int j = k + 1; j < size; ++j) {
                m[i][j] = (m[i][j] * m[k][k] - m[i][k] * m[k][j]) / previous;
            }
        }
        previous = m[k][k];
    }
    return m[size - 1][size - 1] == 0;
}

void RefineHolderUpperBound(HolderUpperBound& bound, const LaurentPolynomial& symbol, int arity,
                            int halfWidth) {
    // Bareiss on big integers is cubic in the size: keep it for the matrices of the
    // schemes people use (up to 41 x 41), and try a few candidates only.
    if (!std::isfinite(bound.value) || std::abs(bound.lambda.imag()) > 1e-6 || halfWidth > 20) {
        return;
    }
    int candidates = 0;
    // Continued-fraction convergents of lambda*: those close enough are the candidates (a
    // double root is off by about 1e-8, a simple one by about 1e-15).
    double x = bound.lambda.real();
    Integer h0 = 1, h1 = 0, k0 = 0, k1 = 1; // h/k: the convergents
    for (int i = 0; i < 40; ++i) {
        const double a = std::floor(x);
        const Integer ai(a);
        Integer h = ai * h0 + h1, k = ai * k0 + k1;
        h1 = h0;
        h0 = h;
        k1 = k0;
        k0 = k;
        if (k0 > (1 << 24)) {
            return;
        }
        const Rational candidate = mask::MakeRational(h0, k0);
        if (std::abs(mask::RoundTo<double>(candidate) - bound.lambda.real()) < 1e-7 &&
            ++candidates <= 4 && IsExactEigenvalue(symbol, arity, halfWidth, candidate)) {
            bound.exact = true;
            bound.exactLambda = candidate;
            bound.value = -LogBase(abs(candidate), arity);
            return;
        }
        if (x - a < 1e-12) {
            return;
        }
        x = 1 / (x - a);
    }
}

CurveAnalysis AnalyzeCurveScheme(const LagrangeMask& mask, const AnalysisOptions& options) {
    CurveAnalysis a;
    a.arity = mask.GetArity();
    a.points = mask.GetNumPoints();
    a.tensions = mask.GetTensions();
    a.vertexParameter = mask.GetVertexParameter();
    a.symbol = mask.GetSymbol();
    a.factorization = FactorizeSymbol(a.symbol, a.arity);
    a.reproductionDegree = mask.GetReproductionDegree();
    a.generationDegree = a.factorization.sumRules - 1;
    a.support = mask.GetSupport();
    a.continuity = ProveContinuity(a.symbol, a.arity, options);
    a.holderLower = ComputeHolderLowerBound(a.factorization, a.arity, options);
    a.spectrum = ComputeCurveSpectrum(a.symbol, a.arity);
    a.holderUpper = ComputeHolderUpperBound(a.spectrum, a.arity, a.factorization.sumRules);
    RefineHolderUpperBound(a.holderUpper, a.symbol, a.arity, a.spectrum.halfWidth);
    return a;
}

std::vector<Rational> GetFamilyTensions(int arity, int points, const Rational& t) {
    if (points == 4 && arity == 2) {
        return {-t};
    }
    if (points == 4 && arity == 3) {
        return {Fraction(-1, 18) - t / 6, Fraction(-1, 18) + t / 6};
    }
    throw std::invalid_argument("tension scans cover the binary and ternary 4-point families "
                                "(arity 2 or 3, 4 points)");
}

std::string GetFamilyParameterName(int arity) {
    return arity == 2 ? "w" : "mu";
}

TensionScan ScanTension(int arity, int points, int order, const ScanOptions& options) {
    GetFamilyTensions(arity, points, 0); // validates the family
    TensionScan scan;
    scan.arity = arity;
    scan.points = points;
    scan.order = order;
    scan.maxSteps = options.analysis.maxSteps;
    // Seeds: the Lagrange member (w = 1/16, mu = 1/27), then a grid.
    std::vector<Rational> seeds = {Fraction(1, arity == 2 ? 16 : 27)};
    for (int k = -16; k <= 16; ++k) {
        seeds.push_back(Fraction(k, 32));
    }
    auto twoStep = [&](const Rational& t) {
        return TestFamilyMember(arity, points, order, t, options.analysis, 2);
    };
    scan.twoStep = FindInterval(twoStep, seeds, options);
    auto anyStep = [&](const Rational& t) {
        return TestFamilyMember(arity, points, order, t, options.analysis, 0);
    };
    if (scan.twoStep.found) {
        seeds.insert(seeds.begin(), scan.twoStep.lo);
    }
    scan.certified = FindInterval(anyStep, seeds, options);
    return scan;
}

} // namespace analysis
} // namespace isubd
