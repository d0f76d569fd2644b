#include "commands.h"

#include <stdexcept>

namespace isubd {
namespace cli {

void MaskOptions::AddTo(CLI::App& app) {
    app.add_option("--arity", arity, "n, the arity (2 binary, 3 ternary, ...)")
        ->capture_default_str();
    app.add_option("--points", points, "2N+4, the number of points of each rule (4, 6, ...)")
        ->capture_default_str();
    app.add_option("--tension", tensions,
                   "A_s for s = 1..n-1 in order (repeat the option), each p, p/q or a decimal; "
                   "A_s:B_s also gives the weight of node N+2, which must equal A_{n-s}. "
                   "Default: the Lagrange tension")
        ->take_all();
    app.add_option("--vertex-parameter", vertexParameter,
                   "v of the vertex rule f_ni = f_i + v delta^(2N+2) f_i (0: interpolatory)")
        ->capture_default_str();
}

namespace {

mask::Rational ParseVertexParameter(const std::string& text) {
    try {
        return mask::ParseRational(text);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--vertex-parameter: ") + e.what());
    }
}

} // namespace

mask::LagrangeMask MaskOptions::CreateMask() const {
    std::vector<mask::Rational> resolved = tools::ParseTensions("--tension", arity, tensions);
    return mask::LagrangeMask(arity, points, resolved, ParseVertexParameter(vertexParameter));
}

} // namespace cli
} // namespace isubd
