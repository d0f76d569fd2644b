#ifndef ISUBD_ANALYSIS_ANALYSIS_H
#define ISUBD_ANALYSIS_ANALYSIS_H

#include "isubd/mask/lagrangeMask.h"
#include "isubd/mask/laurentPolynomial.h"
#include "isubd/mask/rational.h"

#include <complex>
#include <cstddef>
#include <string>
#include <vector>

namespace isubd {
namespace analysis {

// The analysis works on mask/'s exact types.
using mask::LagrangeMask;
using mask::LaurentPolynomial;
using mask::Rational;

/// \file
/// Smoothness and reproduction of univariate n-ary schemes from their symbol (docs/math.md
/// section 7): sum rules, Dyn's difference-scheme test, Rioul's Hoelder lower bound and the
/// eigenvalue upper bound of the local subdivision matrix.
///
/// Exact: the symbol, its factorisation, the difference schemes and every norm
/// ||S_b^L||_inf (integers over a common denominator, GMP), so "< 1" is decided exactly.
/// Floating point: the logarithms of those norms (the Hoelder lower bound) and the
/// eigenvalues (Eigen, double).

/// sigma(z) = 1 + z + ... + z^(n-1), the symbol of the n-ary "sum of a residue class".
LaurentPolynomial GetSigma(int arity);

/// a(z) = n (sigma(z)/n)^K c(z): K is the number of sum rules (the largest K with sigma^K
/// dividing a), c the remainder, c(1) = 1 when a(1) = n.
struct SymbolFactorization {
    int sumRules = 0;
    LaurentPolynomial remainder;
};

/// Factorises the symbol of an n-ary scheme. K = 0 (and c = a/n) when sigma does not divide.
SymbolFactorization FactorizeSymbol(const LaurentPolynomial& symbol, int arity);

/// The difference scheme of the order-th divided differences, b(z) = n^m a(z)/sigma^(m+1)
/// (Dyn, "Subdivision schemes in CAGD", 1992). Throws std::invalid_argument when
/// sigma^(m+1) does not divide a (the scheme has fewer than m+1 sum rules).
LaurentPolynomial GetDifferenceSymbol(const LaurentPolynomial& symbol, int arity, int order);

/// Limits on the work of the iterated norms: the support of b_L grows like n^L.
struct AnalysisOptions {
    int maxSteps = 24;                      ///< the largest L tried
    std::size_t maxCoefficients = 1u << 15; ///< stop before b_L would have more coefficients
};

/// ||S_b^L||_inf = max_r sum_j |b_L[r + n^L j]| with b_L(z) = prod_{l<L} b(z^(n^l)), exact,
/// for L = 1, 2, ... (element L-1) up to the limits; with stopBelowOne, stops at the first
/// L whose norm is below 1.
std::vector<Rational> GetIteratedNorms(const LaurentPolynomial& b, int arity,
                                       const AnalysisOptions& options, bool stopBelowOne = false);

/// A proof by Dyn's test: the difference scheme of the order-th divided differences has
/// ||S_b^steps||_inf = norm < 1, so the limit curves are C^order. order = -1 when not even
/// C^0 could be proved within the limits (steps = 0).
struct ContinuityProof {
    int order = -1;
    int steps = 0;
    Rational norm;
};

/// The smallest L within the limits with ||S_{b^(order)}^L|| < 1, or 0 when there is none
/// (also when the scheme has too few sum rules for that order).
int FindContractiveStep(const LaurentPolynomial& symbol, int arity, int order,
                        const AnalysisOptions& options, Rational* norm = nullptr);

/// The largest order m proved by FindContractiveStep, trying m = 0, 1, ... (C^(m+1)
/// implies C^m, so the first failure ends the search).
ContinuityProof ProveContinuity(const LaurentPolynomial& symbol, int arity,
                                const AnalysisOptions& options);

/// log_n(x) for an exact positive x, in double (valid for any size of x).
double LogBase(const Rational& x, int base);

/// Rioul's lower bound alpha >= K - 1 - log_n ||S_c^L||^(1/L), the best over L within the
/// limits (floating point: the logarithm). steps is the L that gives it.
struct HolderLowerBound {
    double value = 0;
    int steps = 0;
};
HolderLowerBound ComputeHolderLowerBound(const SymbolFactorization& factorization, int arity,
                                         const AnalysisOptions& options);

/// The local subdivision matrix of a curve scheme around a vertex: fine points p and
/// coarse points q with |p|, |q| <= halfWidth, entries a_{p - n q}. halfWidth is the
/// smallest that holds every coarse point influencing a neighbourhood of the vertex (|q| <=
/// R/(n-1) for a mask supported in [-R, R]) and for which the fine points depend on those
/// coarse points alone. Its eigenvalues (Eigen, double) by decreasing modulus; a repeated
/// eigenvalue with a Jordan block comes out perturbed by about 1e-8 (sqrt of the machine
/// epsilon).
struct CurveSpectrum {
    int halfWidth = 0;
    std::vector<std::complex<double>> eigenvalues;
};
CurveSpectrum ComputeCurveSpectrum(const LaurentPolynomial& symbol, int arity);

/// The upper bound alpha <= -log_n |lambda*|, lambda* the largest eigenvalue left after one
/// each of 1, 1/n, ..., 1/n^(K-1) (the polynomials of degree < K the scheme generates) is
/// removed. value is +infinity when nothing non-zero is left.
struct HolderUpperBound {
    double value = 0;
    std::complex<double> lambda; ///< lambda*
    /// Set when lambda* is real and the rational nearest to it (continued fractions,
    /// denominators up to 2^24) is an exact eigenvalue: then value is -log_n of it.
    bool exact = false;
    Rational exactLambda;
};
HolderUpperBound ComputeHolderUpperBound(const CurveSpectrum& spectrum, int arity, int sumRules);

/// Whether lambda is an eigenvalue of the local subdivision matrix of the given half-width,
/// decided exactly: det(M - lambda I) = 0 by fraction-free (Bareiss) elimination in
/// integers.
bool IsExactEigenvalue(const LaurentPolynomial& symbol, int arity, int halfWidth,
                       const Rational& lambda);

/// Replaces a floating-point lambda* by the exact rational eigenvalue it approximates, when
/// there is one with a denominator up to 2^24 (e.g. 1/4 for the 4-point scheme, whose
/// double root Eigen finds only to about 1e-8).
void RefineHolderUpperBound(HolderUpperBound& bound, const LaurentPolynomial& symbol, int arity,
                            int halfWidth);

/// Everything `isubd analyze` reports for one curve scheme.
struct CurveAnalysis {
    int arity = 0;
    int points = 0;
    std::vector<Rational> tensions;
    Rational vertexParameter;
    LaurentPolynomial symbol;
    SymbolFactorization factorization;
    int reproductionDegree = -1; ///< primal parametrisation (LagrangeMask)
    int generationDegree = -1;   ///< K - 1
    std::pair<int, int> support; ///< of the mask
    ContinuityProof continuity;
    HolderLowerBound holderLower;
    CurveSpectrum spectrum;
    HolderUpperBound holderUpper;
};

/// Analyses a (2N+4)-point n-ary scheme.
CurveAnalysis AnalyzeCurveScheme(const LagrangeMask& mask, const AnalysisOptions& options = {});

/// \brief The one-parameter tension families that --scan-tension scans.
///
///  - binary 4-point: the classical w of (1/2 + w)(f_i + f_{i+1}) - w (f_{i-1} + f_{i+2}),
///    A_1 = -w (Kobbelt: w = omega/16);
///  - ternary 4-point: Hassan, Ivrissimtzis, Dodgson and Sabin's mu, A_1 = -1/18 - mu/6,
///    A_2 = -1/18 + mu/6: the line A_1 + A_2 = -1/9 on which the scheme reproduces
///    quadratics; mu = 1/27 is the cubic-reproducing Lagrange scheme.
/// Throws std::invalid_argument for any other (arity, points).
std::vector<Rational> GetFamilyTensions(int arity, int points, const Rational& t);
/// "w" or "mu".
std::string GetFamilyParameterName(int arity);

/// An interval [lo, hi] of the family parameter on which the test passes at the sampled
/// endpoints (exactly), found by bisection to within the tolerance; loFail and hiFail are
/// the failing samples just outside. loSteps/hiSteps: the L that certified each endpoint.
struct TensionInterval {
    bool found = false;
    Rational lo, hi, loFail, hiFail;
    int loSteps = 0, hiSteps = 0;
    int interiorSamples = 0;  ///< equally spaced samples inside, each tested exactly
    int interiorFailures = 0; ///< of which failed (0 expected)
};

struct TensionScan {
    int arity = 0;
    int points = 0;
    int order = 1;             ///< the C^order proved
    TensionInterval twoStep;   ///< the test with L = 2 exactly
    TensionInterval certified; ///< some L <= the limits
    int maxSteps = 0;          ///< the largest L the certified scan allowed
};

struct ScanOptions {
    AnalysisOptions analysis{12, 1u << 14};
    Rational tolerance = Rational(1, 1 << 20);
    int interiorSamples = 16;
};

/// Scans the family of GetFamilyTensions for the intervals on which Dyn's test proves
/// C^order with L = 2 and with some L within the limits.
TensionScan ScanTension(int arity, int points, int order, const ScanOptions& options = {});

} // namespace analysis
} // namespace isubd

#endif // ISUBD_ANALYSIS_ANALYSIS_H
