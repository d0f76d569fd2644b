#include "isubd/tools/commandLine.h"

#include <cstdio>
#include <exception>

namespace isubd {
namespace tools {

int RunMain(const char* program, int (*run)(int, char**), int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    } catch (...) {
        std::fprintf(stderr, "%s: error: unknown exception\n", program);
    }
    return 1;
}

} // namespace tools
} // namespace isubd
