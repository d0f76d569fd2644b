#ifndef ISUBD_TOOLS_COMMAND_LINE_H
#define ISUBD_TOOLS_COMMAND_LINE_H

// How the front ends' programs end: a usage error exits as a parse error does (2), any other
// failure is one line on stderr and exit code 1. Shared by isubd and isubd-viewer, so that
// both fail the same way.

#include <stdexcept>

namespace isubd {
namespace tools {

/// A command line the front ends refuse as they refuse an unknown option (exit code 2), after
/// parsing: e.g. a parameter the chosen scheme does not use.
struct UsageError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

/// A program's main: returns run(argc, argv), and turns an exception that escapes it (setting
/// up the command line can throw too, e.g. std::bad_alloc) into one line on stderr,
/// "PROGRAM: error: ...", and exit code 1. Never a crash.
int RunMain(const char* program, int (*run)(int, char**), int argc, char** argv);

} // namespace tools
} // namespace isubd

#endif // ISUBD_TOOLS_COMMAND_LINE_H
