// isubd: the command-line tool. Each subcommand lives in its own file; this one parses,
// dispatches, and turns every failure into one line on stderr and a non-zero exit.

#include "commands.h"

#include "isubd/tools/commandLine.h"

#include <opensubdiv/version.h>

#define ISUBD_STRINGIFY2(x) #x
#define ISUBD_STRINGIFY(x) ISUBD_STRINGIFY2(x)
#define OPENSUBDIV_VERSION_STRING                                                                  \
    ISUBD_STRINGIFY(OPENSUBDIV_VERSION_MAJOR)                                                      \
    "." ISUBD_STRINGIFY(OPENSUBDIV_VERSION_MINOR) "." ISUBD_STRINGIFY(OPENSUBDIV_VERSION_PATCH)

#include <iostream>
#include <vector>

namespace {

int Run(int argc, char** argv) {
    CLI::App app{"isubd: interpolatory subdivision (Lagrange n-ary schemes, Kobbelt) as "
                 "OpenSubdiv stencil tables"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("isubd ") + ISUBD_VERSION + " (OpenSubdiv " +
                                          OPENSUBDIV_VERSION_STRING + ")");
    const std::vector<isubd::cli::Command> commands = {
        isubd::cli::AddMaskCommand(app),   isubd::cli::AddCurveCommand(app),
        isubd::cli::AddRefineCommand(app), isubd::cli::AddStencilsCommand(app),
        isubd::cli::AddApplyCommand(app),  isubd::cli::AddAnalyzeCommand(app),
        isubd::cli::AddLimitCommand(app),
    };

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "isubd: error: " << e.what() << " (see isubd --help)\n";
        return 2;
    }
    for (const isubd::cli::Command& command : commands) {
        if (command.app->parsed()) {
            try {
                return command.run();
            } catch (const std::exception& e) {
                std::cerr << "isubd " << command.app->get_name() << ": error: " << e.what() << "\n";
                // A usage error exits as a parse error does.
                return dynamic_cast<const isubd::tools::UsageError*>(&e) ? 2 : 1;
            }
        }
    }
    return 2;
}

} // namespace

int main(int argc, char** argv) {
    return isubd::tools::RunMain("isubd", Run, argc, argv);
}
