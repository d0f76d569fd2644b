#include "isubd/tools/schemeOptions.h"

#include "isubd/io/meshIO.h"
#include "isubd/mask/lagrangeMask.h"
#include "isubd/tools/commandLine.h"
#include "isubd/tools/names.h"

#include <stdexcept>

namespace isubd {
namespace tools {

namespace {

bool ParseCount(const std::string& text, int& out) {
    if (text.empty() || text.size() > 4 ||
        text.find_first_not_of("0123456789") != std::string::npos) {
        return false;
    }
    out = std::stoi(text);
    return true;
}

} // namespace

void ParsePair(const std::string& option, const std::string& text, int out[2]) {
    const std::size_t x = text.find('x');
    const bool ok = x == std::string::npos ? ParseCount(text, out[0]) && ParseCount(text, out[1])
                                           : ParseCount(text.substr(0, x), out[0]) &&
                                                 ParseCount(text.substr(x + 1), out[1]);
    if (!ok) {
        throw std::invalid_argument(option + " '" + text + "': expected N or NxM");
    }
}

// An option that one scheme reads and the others do not goes into kSchemeFlags as well.
void SchemeCliOptions::AddTo(CLI::App& app) {
    std::string help;
    for (const stencils::SchemeInfo& info : stencils::GetSchemes()) {
        help += (help.empty() ? "" : "; ") + info.name + ": " + info.description;
    }
    app.add_option("--scheme", scheme, help)
        ->check(GetNameCheck(stencils::GetSchemeNames()))
        ->capture_default_str();
    app.add_option("--arity", arity,
                   "lagrange: n or nxm (the first along edge 0 of face 0, the second across)")
        ->capture_default_str();
    app.add_option("--points", points, "lagrange: 2N+4 or PxQ points per rule")
        ->capture_default_str();
    app.add_option("--tension", tensions,
                   "lagrange: A_s for s = 1..n-1 along the first direction (repeat the option); "
                   "also the second's when it has the same arity and points")
        ->take_all();
    app.add_option("--tension-v", tensionsV, "lagrange: A_s along the second direction")
        ->take_all();
    app.add_option("--ends", ends, "lagrange: open boundaries, paper or polynomial")
        ->check(GetEndModeNames().GetCheck())
        ->capture_default_str();
    app.add_option("--omega", omega,
                   "kobbelt: tension omega of the 4-point rule (-omega, 8+omega, 8+omega, "
                   "-omega)/16; C^1 for 0 < omega < 2(sqrt5-1)")
        ->capture_default_str();
}

namespace {

// The scheme options that one scheme reads and the others do not: the flag, that scheme,
// and whose parameter it is (for the message).
struct SchemeFlag {
    const char* flag;
    const char* scheme;
    const char* owner;
};

const SchemeFlag kSchemeFlags[] = {
    {"--arity", "lagrange", "the Lagrange schemes'"},
    {"--points", "lagrange", "the Lagrange schemes'"},
    {"--tension", "lagrange", "the Lagrange schemes'"},
    {"--tension-v", "lagrange", "the Lagrange schemes'"},
    {"--ends", "lagrange", "the Lagrange schemes'"},
    {"--omega", "kobbelt", "Kobbelt's"},
};

} // namespace

void SchemeCliOptions::CheckGiven(const CLI::App& app) const {
    // The given options of the first other scheme that has any, in the order of AddTo.
    std::vector<const SchemeFlag*> unused;
    for (const SchemeFlag& f : kSchemeFlags) {
        if (scheme != f.scheme && app.count(f.flag) > 0 &&
            (unused.empty() || unused[0]->scheme == std::string(f.scheme))) {
            unused.push_back(&f);
        }
    }
    if (unused.empty()) {
        return;
    }
    const bool one = unused.size() == 1;
    std::string flags;
    for (std::size_t i = 0; i < unused.size(); ++i) {
        if (i > 0) {
            flags += i + 1 == unused.size() ? " and " : ", ";
        }
        flags += unused[i]->flag;
    }
    const std::string other = unused[0]->scheme;
    const std::string hint =
        app.count("--scheme") > 0
            ? "use --scheme " + other + ", or leave " + (one ? flags : std::string("them")) + " out"
            : "add --scheme " + other;
    throw UsageError(flags + (one ? " is " : " are ") + unused[0]->owner +
                     (one ? " parameter" : " parameters") + "; the " + scheme +
                     " scheme does not use " + (one ? "it" : "them") + " (" + hint + ")");
}

stencils::SchemeOptions SchemeCliOptions::Get() const {
    stencils::SchemeOptions o;
    o.name = scheme;
    ParsePair("--arity", arity, o.arity);
    ParsePair("--points", points, o.points);
    o.tensions[0] = ParseTensions("--tension", o.arity[0], tensions);
    o.tensions[1] = ParseTensions("--tension-v", o.arity[1], tensionsV);
    o.ends = GetEndModeNames().Parse("--ends", ends);
    try {
        o.omega = mask::ParseRational(omega);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--omega: ") + e.what());
    }
    return o;
}

std::unique_ptr<stencils::Scheme> SchemeCliOptions::CreateScheme() const {
    const stencils::SchemeOptions o = Get();
    try {
        return stencils::CreateScheme(o);
    } catch (const std::invalid_argument& e) {
        // The library names the parameter; the tool adds the flag that set it.
        throw std::invalid_argument("--scheme " + scheme + ": " + e.what());
    }
}

std::string SchemeCliOptions::Describe() const {
    std::string out = "--scheme " + scheme;
    if (scheme == "kobbelt") {
        return out + " --omega " + omega;
    }
    out += " --arity " + arity + " --points " + points;
    for (const std::string& t : tensions) {
        out += " --tension " + t;
    }
    for (const std::string& t : tensionsV) {
        out += " --tension-v " + t;
    }
    return out;
}

void CheckRefinedPositions(const io::PolygonMesh& refined, const SchemeCliOptions& scheme) {
    try {
        io::CheckPositions(refined, "the refined mesh");
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(std::string(e.what()) + " with " + scheme.Describe() +
                                 ": the parameters make the rules overflow");
    }
}

std::vector<mask::Rational> ParseTensions(const std::string& option, int arity,
                                          const std::vector<std::string>& perShift) {
    if (perShift.empty()) {
        return {};
    }
    std::vector<std::vector<mask::Rational>> values;
    for (const std::string& t : perShift) {
        std::vector<mask::Rational> pair;
        const std::size_t colon = t.find(':');
        try {
            pair.push_back(mask::ParseRational(t.substr(0, colon)));
            if (colon != std::string::npos) {
                pair.push_back(mask::ParseRational(t.substr(colon + 1)));
            }
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(option + ": " + e.what());
        }
        values.push_back(pair);
    }
    if (arity < 2 || arity > mask::LagrangeMask::kMaxArity) {
        throw std::invalid_argument(option + ": arity " + std::to_string(arity) +
                                    " is not supported (need 2 <= n <= " +
                                    std::to_string(mask::LagrangeMask::kMaxArity) + ")");
    }
    try {
        return mask::ResolveTensions(arity, values);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(option + ": " + e.what());
    }
}

} // namespace tools
} // namespace isubd
