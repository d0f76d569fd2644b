// isubd analyze: smoothness and reproduction of the Lagrange curve schemes, their tension
// families, their tensor products and Kobbelt's scheme (docs/schemes.md, "Analysis"); the
// report itself is tools/analysisReport.h's.

#include "commands.h"

#include "isubd/tools/analysisReport.h"
#include "isubd/tools/names.h"

#include <iostream>
#include <memory>

namespace isubd {
namespace cli {

Command AddAnalyzeCommand(CLI::App& app) {
    auto options = std::make_shared<tools::AnalyzeOptions>();
    CLI::App* sub = app.add_subcommand(
        "analyze", "Smoothness and reproduction of a scheme: sum rules, symbol, Dyn's "
                   "difference-scheme test, Hoelder bounds; tension scans; surfaces");
    options->scheme.AddTo(*sub);
    sub->add_option("--vertex-parameter", options->vertexParameter,
                    "v of the vertex rule f_ni = f_i + v delta^(2N+2) f_i (0: interpolatory)")
        ->capture_default_str();
    sub->add_flag("--scan-tension", options->scanTension,
                  "scan the tension family of the binary or ternary 4-point scheme for the "
                  "intervals where Dyn's test proves C^order");
    sub->add_option("--order", options->order, "--scan-tension: the C^order to prove")
        ->capture_default_str();
    sub->add_option("--max-steps", options->maxSteps,
                    "the largest L for ||S_b^L|| (also bounded by the size of b_L)")
        ->capture_default_str();
    sub->add_option("--valence", options->valences,
                    "interior valences (3..64, comma-separated) for the local subdivision "
                    "matrix: kobbelt (default 3..12), or lagrange with --points 4")
        ->delimiter(',');
    sub->add_option("--format", options->format, "text or json")
        ->check(tools::GetReportFormatNames().GetCheck())
        ->capture_default_str();
    sub->footer("A curve scheme unless --scheme is given or --arity/--points name two "
                "directions (NxM); --ends does not change the analysis (it concerns open "
                "boundaries, the analysis the regular interior).");
    return {sub, [options, sub]() {
                options->scheme.CheckGiven(*sub);
                options->schemeGiven = sub->count("--scheme") > 0;
                std::vector<std::string> given;
                for (const char* key : {"vertex-parameter", "scan-tension", "order", "max-steps",
                                        "valence", "tension", "tension-v"}) {
                    if (sub->count(std::string("--") + key) > 0) {
                        given.emplace_back(key);
                    }
                }
                tools::CheckAnalysisOptions(*options, given,
                                            [](const std::string& key) { return "--" + key; });
                return tools::WriteAnalysis(*options, std::cout);
            }};
}

} // namespace cli
} // namespace isubd
