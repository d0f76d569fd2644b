#ifndef ISUBD_CLI_COMMANDS_H
#define ISUBD_CLI_COMMANDS_H

#include "isubd/mask/lagrangeMask.h"
#include "isubd/tools/schemeOptions.h"
#include "isubd/tools/tableJob.h"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

namespace isubd {
namespace cli {

using tools::SchemeCliOptions;
using tools::TableJob;
using tools::TableJobOptions;

/// The options every Lagrange-mask command shares: --arity, --points, --tension,
/// --vertex-parameter.
struct MaskOptions {
    int arity = 2;
    int points = 4;
    std::vector<std::string> tensions;
    std::string vertexParameter = "0";

    void AddTo(CLI::App& app);
    /// Builds the exact mask; throws std::invalid_argument with a one-line reason.
    mask::LagrangeMask CreateMask() const;
};

/// A registered subcommand and the function that runs it after parsing; the function
/// returns the exit code and throws std::exception on failure.
struct Command {
    CLI::App* app;
    std::function<int()> run;
};

Command AddMaskCommand(CLI::App& app);
Command AddCurveCommand(CLI::App& app);
Command AddRefineCommand(CLI::App& app);
Command AddStencilsCommand(CLI::App& app);
Command AddApplyCommand(CLI::App& app);
Command AddAnalyzeCommand(CLI::App& app);
Command AddLimitCommand(CLI::App& app);

} // namespace cli
} // namespace isubd

#endif // ISUBD_CLI_COMMANDS_H
