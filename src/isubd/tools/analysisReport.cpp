// isubd analyze's report: smoothness and reproduction of the Lagrange curve schemes, their
// tension families, their tensor products and the rules at irregular vertices (docs/schemes.md,
// "Analysis"), as text or JSON; the CLI prints it, the Python package parses its JSON.

#include "isubd/tools/analysisReport.h"

#include "isubd/analysis/analysis.h"
#include "isubd/analysis/subdivisionMatrix.h"
#include "isubd/tools/commandLine.h"
#include "isubd/tools/names.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

namespace isubd {
namespace tools {

namespace {

bool IsJson(const AnalyzeOptions& o) {
    return GetReportFormatNames().Parse("--format", o.format) == ReportFormat::Json;
}

using Json = nlohmann::ordered_json;

std::string Fixed(double x, int digits = 6) {
    if (std::isinf(x)) {
        return x > 0 ? "inf" : "-inf";
    }
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", digits, x);
    return buffer;
}

// JSON has no infinity: null stands for "no bound".
Json Number(double x) {
    return std::isfinite(x) ? Json(x) : Json(nullptr);
}

std::string Complex(const std::complex<double>& z) {
    if (std::abs(z.imag()) < 1e-12) {
        return Fixed(z.real());
    }
    return Fixed(z.real()) + (z.imag() < 0 ? "-" : "+") + Fixed(std::abs(z.imag())) + "i";
}

std::string Join(const std::vector<mask::Rational>& values) {
    std::string out;
    for (const mask::Rational& v : values) {
        out += (out.empty() ? "" : ", ") + mask::ToString(v);
    }
    return out;
}

analysis::AnalysisOptions Limits(const AnalyzeOptions& o) {
    if (o.maxSteps < 1 || o.maxSteps > 64) {
        throw std::invalid_argument("--max-steps " + std::to_string(o.maxSteps) +
                                    " (need 1 <= L <= 64)");
    }
    analysis::AnalysisOptions limits;
    limits.maxSteps = o.maxSteps;
    return limits;
}

// The curve scheme of one direction of the (validated) scheme options.
mask::LagrangeMask CurveMask(const stencils::SchemeOptions& s, int direction,
                             const std::string& vertexParameter) {
    // As the lagrange scheme does: the second direction takes the first one's tensions
    // when it has the same rule shape and none of its own.
    const bool sameShape = s.arity[0] == s.arity[1] && s.points[0] == s.points[1];
    const std::vector<mask::Rational>& tensions =
        direction == 1 && s.tensions[1].empty() && sameShape ? s.tensions[0]
                                                             : s.tensions[direction];
    mask::Rational v;
    try {
        v = mask::ParseRational(vertexParameter);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--vertex-parameter: ") + e.what());
    }
    return mask::LagrangeMask(s.arity[direction], s.points[direction], tensions, v);
}

Json CurveJson(const mask::LagrangeMask& m, const analysis::CurveAnalysis& a) {
    Json j;
    j["arity"] = a.arity;
    j["points"] = a.points;
    j["name"] = m.GetName();
    Json tensions = Json::array();
    for (const mask::Rational& t : a.tensions) {
        tensions.push_back(mask::ToString(t));
    }
    j["tensions"] = tensions;
    j["vertex_parameter"] = mask::ToString(a.vertexParameter);
    j["reproduction_degree"] = a.reproductionDegree;
    j["generation_degree"] = a.generationDegree;
    j["sum_rules"] = a.factorization.sumRules;
    j["support"] = {a.support.first, a.support.second};
    j["symbol"] = a.symbol.ToString();
    j["factor"] = a.factorization.remainder.ToString();
    Json continuity;
    continuity["proved_Ck"] = a.continuity.order;
    continuity["L"] = a.continuity.steps;
    continuity["norm"] = mask::ToString(a.continuity.norm);
    j["continuity"] = continuity;
    Json holder;
    holder["lower"] = Number(a.holderLower.value);
    holder["upper"] = Number(a.holderUpper.value);
    holder["lower_L"] = a.holderLower.steps;
    holder["lambda_star"] = std::abs(a.holderUpper.lambda);
    if (a.holderUpper.exact) {
        holder["lambda_star_exact"] = mask::ToString(a.holderUpper.exactLambda);
    }
    j["holder"] = holder;
    Json eigenvalues = Json::array();
    for (const std::complex<double>& e : a.spectrum.eigenvalues) {
        eigenvalues.push_back({e.real(), e.imag()});
    }
    j["eigenvalues"] = eigenvalues;
    j["floating_point"] = {"holder", "eigenvalues"};
    return j;
}

void PrintCurveText(const mask::LagrangeMask& m, const analysis::CurveAnalysis& a,
                    std::ostream& out) {
    const int n = a.arity, K = a.factorization.sumRules;
    out << m.GetName() << ": n = " << n << ", 2N+4 = " << a.points
        << ", tensions A_s = " << Join(a.tensions) << (m.HasDefaultTension() ? " (default)" : "")
        << ", v = " << mask::ToString(a.vertexParameter) << "\n";
    out << "sum rules K = " << K << "; generation degree " << a.generationDegree
        << ", reproduction degree " << a.reproductionDegree << "\n";
    out << "mask support: [" << a.support.first << ", " << a.support.second << "]\n";
    out << "symbol: a(z) = " << a.symbol.ToString() << "\n";
    out << "factorised: a(z) = " << n << " (sigma(z)/" << n << ")^" << K
        << " c(z), sigma(z) = " << analysis::GetSigma(n).ToString()
        << ",\n            c(z) = " << a.factorization.remainder.ToString() << "\n";
    if (a.continuity.order < 0) {
        out << "continuity (Dyn, exact): not even C^0 proved for L <= the limit\n";
    } else {
        out << "continuity (Dyn, exact): C^" << a.continuity.order << " proved: ||S_b^"
            << a.continuity.steps << "||_inf = " << mask::ToString(a.continuity.norm)
            << " < 1 for b = " << n << "^" << a.continuity.order << " a / sigma^"
            << a.continuity.order + 1 << " (L = " << a.continuity.steps << ")\n";
    }
    // Rioul's bound alpha > m (strictly, with a margin for the floating-point logarithm)
    // also implies C^m; say so when Dyn's test ran out of L first.
    const int implied = static_cast<int>(std::ceil(a.holderLower.value - 1e-9)) - 1;
    if (std::isfinite(a.holderLower.value) && implied > a.continuity.order) {
        out << "  note: the Hoelder lower bound implies C^" << implied
            << "; Dyn's test within the limits (--max-steps, 2^15 coefficients) did not "
               "reach it\n";
    }
    out << "Hoelder exponent (floating point): " << Fixed(a.holderLower.value)
        << " <= alpha <= " << Fixed(a.holderUpper.value) << "\n";
    out << "  lower: Rioul, K - 1 - log_" << n
        << " ||S_c^L||^(1/L) with L = " << a.holderLower.steps << "\n";
    out << "  upper: -log_" << n << " |lambda*|, |lambda*| = "
        << (a.holderUpper.exact
                ? mask::ToString(abs(a.holderUpper.exactLambda)) + " (an exact eigenvalue)"
                : Fixed(std::abs(a.holderUpper.lambda)))
        << ", local subdivision matrix " << 2 * a.spectrum.halfWidth + 1 << " x "
        << 2 * a.spectrum.halfWidth + 1 << "\n";
    out << "eigenvalues (floating point):";
    for (const std::complex<double>& e : a.spectrum.eigenvalues) {
        if (std::abs(e) > 1e-12) {
            out << ' ' << Complex(e);
        }
    }
    out << "\n";
}

int RunCurve(const AnalyzeOptions& o, const stencils::SchemeOptions& s, std::ostream& out) {
    const mask::LagrangeMask m = CurveMask(s, 0, o.vertexParameter);
    const analysis::CurveAnalysis a = analysis::AnalyzeCurveScheme(m, Limits(o));
    if (IsJson(o)) {
        out << CurveJson(m, a).dump(2) << "\n";
    } else {
        PrintCurveText(m, a, out);
    }
    return 0;
}

// Lemma 3.2 of the paper: the tensor product is as smooth as the rougher of its two curve
// schemes.
int RunTensorProduct(const AnalyzeOptions& o, const stencils::SchemeOptions& s, std::ostream& out) {
    const analysis::AnalysisOptions limits = Limits(o);
    Json directions = Json::array();
    int order = -1;
    std::vector<int> orders;
    for (int d = 0; d < 2; ++d) {
        const mask::LagrangeMask m = CurveMask(s, d, o.vertexParameter);
        const analysis::CurveAnalysis a = analysis::AnalyzeCurveScheme(m, limits);
        orders.push_back(a.continuity.order);
        directions.push_back(CurveJson(m, a));
        if (!IsJson(o)) {
            out << "direction " << d << ":\n";
            PrintCurveText(m, a, out);
        }
    }
    order = std::min(orders[0], orders[1]);
    const std::string lemma = "by Lemma 3.2 (Khan, Batool and Mukhtar 2014) the tensor product "
                              "has the lower continuity of its two curve schemes";
    if (IsJson(o)) {
        Json j;
        j["scheme"] = "lagrange";
        j["arity"] = {s.arity[0], s.arity[1]};
        j["points"] = {s.points[0], s.points[1]};
        j["continuity"] = {{"proved_Ck", order}, {"reason", lemma}};
        j["directions"] = directions;
        out << j.dump(2) << "\n";
    } else {
        out << "tensor product " << s.arity[0] << "x" << s.arity[1] << ", " << s.points[0] << "x"
            << s.points[1] << " points: C^" << order << " (" << lemma << ")\n";
    }
    return 0;
}

// The local subdivision matrix at interior vertices of the given valences (3..12 unless
// --valence says): Kobbelt's scheme, or the lagrange schemes with 4 points, whose rules
// reach irregular vertices (docs/schemes.md).
int RunVertexSpectra(const AnalyzeOptions& o, const stencils::SchemeOptions& s, std::ostream& out) {
    const bool kobbelt = s.name == "kobbelt";
    if (!kobbelt && (s.arity[0] != s.arity[1] || s.points[0] != 4 || s.points[1] != 4)) {
        throw std::invalid_argument(
            "--valence: the lagrange schemes reach irregular vertices with one arity and 4 "
            "points (--arity n --points 4); with more points they run on regular grids only");
    }
    std::vector<int> valences = o.valences;
    if (valences.empty()) {
        for (int k = 3; k <= 12; ++k) {
            valences.push_back(k);
        }
    }
    for (int k : valences) {
        if (k < 3 || k > 64) {
            throw std::invalid_argument("--valence " + std::to_string(k) + " (need 3..64)");
        }
    }
    const std::unique_ptr<stencils::Scheme> scheme = o.scheme.CreateScheme();
    const std::vector<mask::Rational> tensions =
        kobbelt ? std::vector<mask::Rational>() : CurveMask(s, 0, "0").GetTensions();
    Json rows = Json::array();
    if (!IsJson(o)) {
        out << scheme->GetName()
            << (kobbelt ? ", omega = " + o.scheme.omega : ", tensions A_s = " + Join(tensions))
            << ": local subdivision matrix around an interior vertex (4 rings), "
               "eigenvalues in floating point\n";
        out << "valence  lambda_1=lambda_2  |lambda_3|  C^1 condition (Reif, necessary)\n";
    }
    bool all = true;
    for (int valence : valences) {
        const analysis::LocalSpectrum spectrum = analysis::ComputeLocalSpectrum(*scheme, valence);
        std::string why;
        const bool ok = spectrum.SatisfiesC1Condition(&why);
        all = all && ok;
        const auto& e = spectrum.eigenvalues;
        if (!IsJson(o)) {
            out << "  " << valence << (valence < 10 ? " " : "") << "     " << Complex(e[1])
                << "           " << Fixed(std::abs(e[3])) << "    "
                << (ok ? "holds" : "fails: " + why) << "\n";
        }
        Json v;
        v["valence"] = valence;
        Json leading = Json::array();
        for (std::size_t i = 0; i < std::min<std::size_t>(8, e.size()); ++i) {
            leading.push_back({e[i].real(), e[i].imag()});
        }
        v["eigenvalues"] = leading;
        v["lambda"] = e[1].real();
        v["abs_lambda3"] = std::abs(e[3]);
        v["c1_condition"] = ok;
        if (!ok) {
            v["why"] = why;
        }
        rows.push_back(v);
    }
    const char* const notTested = "the characteristic map's regularity is not tested";
    if (IsJson(o)) {
        Json j;
        j["scheme"] = s.name;
        j["name"] = scheme->GetName();
        if (kobbelt) {
            j["omega"] = o.scheme.omega;
        } else {
            j["arity"] = s.arity[0];
            j["points"] = 4;
            Json given = Json::array();
            for (const mask::Rational& t : tensions) {
                given.push_back(mask::ToString(t));
            }
            j["tensions"] = given;
        }
        j["c1_condition_all"] = all;
        j["valences"] = rows;
        j["characteristic_map"] = notTested;
        j["floating_point"] = {"eigenvalues"};
        out << j.dump(2) << "\n";
    } else {
        out << "the necessary C^1 condition " << (all ? "holds" : "does NOT hold")
            << " at every valence given (a necessary condition, not a proof of C^1; " << notTested
            << ")\n";
    }
    return 0;
}

Json IntervalJson(const analysis::TensionInterval& i) {
    Json j;
    j["found"] = i.found;
    if (i.found) {
        j["interval"] = {mask::RoundTo<double>(i.lo), mask::RoundTo<double>(i.hi)};
        j["exact"] = {mask::ToString(i.lo), mask::ToString(i.hi)};
        j["failing"] = {mask::ToString(i.loFail), mask::ToString(i.hiFail)};
        j["L"] = {i.loSteps, i.hiSteps};
        j["interior_samples"] = i.interiorSamples;
        j["interior_failures"] = i.interiorFailures;
    }
    return j;
}

std::string IntervalText(const analysis::TensionInterval& i) {
    if (!i.found) {
        return "none found";
    }
    std::ostringstream s;
    s << "[" << Fixed(mask::RoundTo<double>(i.lo)) << ", " << Fixed(mask::RoundTo<double>(i.hi))
      << "] (endpoints " << mask::ToString(i.lo) << " with L = " << i.loSteps << " and "
      << mask::ToString(i.hi) << " with L = " << i.hiSteps << " pass; " << mask::ToString(i.loFail)
      << " and " << mask::ToString(i.hiFail) << " fail; " << i.interiorSamples - i.interiorFailures
      << " of " << i.interiorSamples << " interior samples pass)";
    return s.str();
}

int RunScan(const AnalyzeOptions& o, const stencils::SchemeOptions& s, std::ostream& out) {
    if (s.arity[0] != s.arity[1] || s.points[0] != s.points[1]) {
        throw std::invalid_argument("--scan-tension scans a curve family: give one --arity and "
                                    "one --points");
    }
    if (o.order < 0 || o.order > 4) {
        throw std::invalid_argument("--order " + std::to_string(o.order) + " (need 0..4)");
    }
    analysis::ScanOptions options;
    options.analysis.maxSteps = std::min(o.maxSteps, options.analysis.maxSteps);
    const analysis::TensionScan scan =
        analysis::ScanTension(s.arity[0], s.points[0], o.order, options);
    const std::string p = analysis::GetFamilyParameterName(scan.arity);
    const std::string family = scan.arity == 2 ? "binary 4-point, A_1 = -w"
                                               : "ternary 4-point, A_1 = -1/18 - mu/6, "
                                                 "A_2 = -1/18 + mu/6";
    if (IsJson(o)) {
        Json j;
        j["arity"] = scan.arity;
        j["points"] = scan.points;
        j["family"] = family;
        j["parameter"] = p;
        j["order"] = scan.order;
        j["two_step"] = IntervalJson(scan.twoStep);
        j["certified"] = IntervalJson(scan.certified);
        j["max_L"] = scan.maxSteps;
        out << j.dump(2) << "\n";
    } else {
        out << family << ": C^" << scan.order << " by Dyn's test (exact, per sample)\n";
        out << "two-step test (L = 2): " << p << " in " << IntervalText(scan.twoStep) << "\n";
        out << "some L <= " << scan.maxSteps << ": " << p << " in " << IntervalText(scan.certified)
            << "\n";
    }
    return 0;
}

} // namespace

namespace {

AnalysisKind GetKind(const AnalyzeOptions& o, const stencils::SchemeOptions& s) {
    if (s.name == "kobbelt" || !o.valences.empty()) {
        return AnalysisKind::VertexSpectra;
    }
    if (o.scanTension) {
        return AnalysisKind::TensionScan;
    }
    const bool surface = o.schemeGiven || s.arity[0] != s.arity[1] || s.points[0] != s.points[1] ||
                         o.scheme.arity.find('x') != std::string::npos ||
                         o.scheme.points.find('x') != std::string::npos;
    return surface ? AnalysisKind::TensorProduct : AnalysisKind::Curve;
}

} // namespace

AnalysisKind GetAnalysisKind(const AnalyzeOptions& o) {
    return GetKind(o, o.scheme.Get());
}

void CheckAnalysisOptions(const AnalyzeOptions& o, const std::vector<std::string>& given,
                          const std::function<std::string(const std::string&)>& spell) {
    using Kind = AnalysisKind;
    struct Use {
        const char* key;
        std::vector<Kind> kinds; // the analyses that read it
        const char* what;        // what it is for
    };
    static const Use uses[] = {
        {"vertex-parameter",
         {Kind::Curve, Kind::TensorProduct},
         "it sets the vertex rule of a curve scheme's analysis"},
        {"scan-tension",
         {Kind::TensionScan},
         "it asks for the tension scan, but Kobbelt's scheme and valences ask for the spectra"},
        {"order", {Kind::TensionScan}, "it is the C^order the tension scan proves"},
        {"max-steps",
         {Kind::Curve, Kind::TensorProduct, Kind::TensionScan},
         "it bounds Dyn's test in the analyses of curve rules and the scan"},
        {"valence", {Kind::VertexSpectra}, "it asks for the spectra"},
        {"tension",
         {Kind::Curve, Kind::TensorProduct, Kind::VertexSpectra},
         "it sets a tension, which the scan varies itself"},
        {"tension-v",
         {Kind::Curve, Kind::TensorProduct, Kind::VertexSpectra},
         "it sets a tension, which the scan varies itself"},
    };
    static const char* const names[] = {"the spectra at irregular vertices", "the tension scan",
                                        "the analysis of a tensor product",
                                        "the analysis of a curve scheme"};
    const Kind kind = GetAnalysisKind(o);
    for (const std::string& key : given) {
        for (const Use& use : uses) {
            if (key == use.key &&
                std::find(use.kinds.begin(), use.kinds.end(), kind) == use.kinds.end()) {
                throw UsageError(spell(key) + " is not read by " + names[static_cast<int>(kind)] +
                                 " (" + use.what + ")");
            }
        }
    }
}

int WriteAnalysis(const AnalyzeOptions& o, std::ostream& out) {
    const stencils::SchemeOptions s = o.scheme.Get();
    switch (GetKind(o, s)) {
    case AnalysisKind::VertexSpectra:
        return RunVertexSpectra(o, s, out);
    case AnalysisKind::TensionScan:
        return RunScan(o, s, out);
    case AnalysisKind::TensorProduct:
        return RunTensorProduct(o, s, out);
    case AnalysisKind::Curve:
        break;
    }
    return RunCurve(o, s, out);
}

} // namespace tools
} // namespace isubd
