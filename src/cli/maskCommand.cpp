// isubd mask: the exact mask of a (2N+4)-point n-ary scheme, as text or JSON.

#include "commands.h"

#include "isubd/tools/maskJson.h"
#include "isubd/tools/names.h"

#include <iostream>
#include <memory>

namespace isubd {
namespace cli {

namespace {

struct MaskCommandOptions {
    MaskOptions mask;
    std::string format = "text";
};

void PrintText(const mask::LagrangeMask& m) {
    std::cout << m.GetName() << ": n = " << m.GetArity() << ", 2N+4 = " << m.GetNumPoints()
              << " (N = " << m.GetHalfWidth() << "), tension "
              << (m.HasDefaultTension() ? "default (Lagrange)" : "user")
              << ", v = " << mask::ToString(m.GetVertexParameter()) << "\n";
    std::cout << "nodes:";
    for (int mu = m.GetFirstNode(); mu <= m.GetLastNode(); ++mu) {
        std::cout << ' ' << mu;
    }
    std::cout << "\n";
    for (int s = 0; s < m.GetArity(); ++s) {
        std::cout << "shift " << s << ":";
        const mask::Integer common = mask::GetCommonDenominator(m.GetRule(s));
        for (const mask::Rational& w : m.GetRule(s)) {
            std::cout << ' ' << mask::ToString(w);
        }
        if (common != 1) {
            // The paper's way of printing a rule: integers over a common denominator.
            std::cout << "   = (";
            const char* separator = "";
            for (const mask::Rational& w : m.GetRule(s)) {
                std::cout << separator << numerator(mask::Rational(w * common));
                separator = " ";
            }
            std::cout << ")/" << common;
        }
        std::cout << "\n";
    }
    auto support = m.GetSupport();
    std::cout << "support: [" << support.first << ", " << support.second << "]\n";
    std::cout << "symbol: " << m.GetSymbol().ToString() << "\n";
    std::cout << "sum rule (2.2): " << (m.SatisfiesSumRule() ? "holds" : "FAILS") << "\n";
    std::cout << "reproduction degree: " << m.GetReproductionDegree() << "\n";
}

} // namespace

Command AddMaskCommand(CLI::App& app) {
    auto options = std::make_shared<MaskCommandOptions>();
    CLI::App* sub = app.add_subcommand(
        "mask", "Print the exact mask of the (2N+4)-point n-ary interpolatory scheme");
    options->mask.AddTo(*sub);
    sub->add_option("--format", options->format, "text or json")
        ->check(tools::GetReportFormatNames().GetCheck())
        ->capture_default_str();
    return {sub, [options]() {
                mask::LagrangeMask m = options->mask.CreateMask();
                if (tools::GetReportFormatNames().Parse("--format", options->format) ==
                    tools::ReportFormat::Json) {
                    std::cout << tools::GetMaskJson(m) << "\n";
                } else {
                    PrintText(m);
                }
                return 0;
            }};
}

} // namespace cli
} // namespace isubd
