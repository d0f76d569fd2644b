#include "isubd/tools/schemeOptions.h"

#include "isubd/analysis/subdivisionMatrix.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/stencils/lagrangeGrid.h"
#include "isubd/tools/names.h"

#include "isubd/io/meshIO.h"
#include "isubd/mask/lagrangeMask.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <utility>

#include <unistd.h>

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

std::uint64_t GetDefaultMemoryLimit() {
    const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || pageSize <= 0) {
        return std::uint64_t(4) << 30;
    }
    return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize) / 4 * 3;
}

TableJobOptions::TableJobOptions()
    : memoryLimitGiB(static_cast<double>(GetDefaultMemoryLimit()) / double(1ull << 30)) {}

void TableJobOptions::AddTo(CLI::App& app) {
    app.add_option("IN", input, "input mesh file or generator spec (grid:NxM, torus:NxM)")
        ->required();
    scheme.AddTo(app);
    app.add_option("--levels", levels, "number of refinement levels")->capture_default_str();
    app.add_option("--memory-limit", memoryLimitGiB,
                   "refuse requests estimated to need more (GiB; default: 3/4 of this machine's "
                   "memory)")
        ->capture_default_str();
    app.add_option("--split", split,
                   "non-quad faces: smooth (the first level, its new points by interpolatory "
                   "rules; default) or linear (edge midpoints and centroids first, not a level)")
        ->capture_default_str();
    app.add_option("--fvar-linear", fvarLinear,
                   "texture coordinates (OBJ vt, PLY/OFF per vertex) where their topology has "
                   "seams and boundaries, as OpenSubdiv's FVarLinearInterpolation: none (the "
                   "scheme everywhere, seams are boundaries; default), corners-only (the same for "
                   "isubd's schemes), boundaries (linear along seams and boundaries) or all "
                   "(bilinear)");
}

std::uint64_t ParseMemoryLimit(double gib) {
    if (!std::isfinite(gib) || gib <= 0) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", gib);
        throw std::invalid_argument(std::string("--memory-limit ") + text +
                                    ": need a positive number of GiB");
    }
    const double bytes = gib * double(1ull << 30);
    return bytes < 1.8e19 ? static_cast<std::uint64_t>(bytes) : UINT64_MAX;
}

namespace {

// The options' checks, before any mesh is read.
TableJob StartTableJob(const TableJobOptions& o) {
    const topology::FVarLinear fvarLinear =
        GetFVarLinearNames().Parse("--fvar-linear", o.fvarLinear);
    if (o.levels < 1) {
        throw std::invalid_argument("--levels " + std::to_string(o.levels) + " (need at least 1)");
    }
    TableJob job;
    job.fvarLinear = fvarLinear;
    job.split = GetSplitRuleNames().Parse("--split", o.split);
    job.options.memoryLimit = ParseMemoryLimit(o.memoryLimitGiB);
    job.scheme = o.scheme.CreateScheme();
    const int maxLevels =
        far::GetDeepestLevelAllowed(job.scheme->GetArity(0), job.scheme->GetArity(1));
    if (o.levels > maxLevels) {
        throw std::invalid_argument("--levels " + std::to_string(o.levels) + ": " +
                                    job.scheme->GetName() + " refines at most " +
                                    std::to_string(maxLevels) +
                                    " levels (more than any mesh can hold)");
    }
    return job;
}

// The refiner of job.mesh at level 0 and the factory options.
void FinishTableJob(const TableJobOptions& o, const std::string& name, TableJob& job,
                    std::vector<std::string>& warnings) {
    io::CheckPositions(job.mesh, name);
    job.refiner = far::Refiner::Create(*job.scheme, job.mesh.topology, &warnings, job.split);
    if (o.scheme.scheme == "lagrange" &&
        !stencils::IsPlainGrid(far::internal::RefinerAccess::GetLevel(*job.refiner, 0))) {
        // Off plain grids the virtual points' spectra depend on the tensions (Kobbelt's
        // scheme warns for its omega itself).
        for (const std::string& w : analysis::GetValenceWarnings(
                 *job.scheme, far::internal::RefinerAccess::GetLevel(*job.refiner, 0))) {
            warnings.push_back(w + "; isubd analyze --valence shows the spectra");
        }
    }
    job.options.maxLevel = o.levels - job.refiner->GetNumSplitLevels();
    job.options.generateIntermediateLevels = false;
}

} // namespace

TableJob PrepareTableJob(const TableJobOptions& o, const std::string& command) {
    TableJob job = StartTableJob(o);
    std::vector<std::string> warnings;
    job.mesh = io::ReadMesh(o.input, &warnings);
    FinishTableJob(o, o.input, job, warnings);
    for (const std::string& w : warnings) {
        std::cerr << "isubd " << command << ": warning: " << w << "\n";
    }
    job.options.progress = ProgressReporter(command);
    return job;
}

TableJob PrepareTableJob(const TableJobOptions& o, io::PolygonMesh mesh, const std::string& name,
                         std::vector<std::string>& warnings) {
    TableJob job = StartTableJob(o);
    job.mesh = std::move(mesh);
    FinishTableJob(o, name, job, warnings);
    return job;
}

far::StencilTableFactory::Result BuildTable(TableJob& job) {
    return BuildTable(*job.refiner, job.options);
}

far::StencilTableFactory::Result BuildTable(far::Refiner& refiner,
                                            const far::StencilTableFactory::Options& options) {
    far::StencilTableFactory::CheckMemory(refiner, options);
    refiner.RefineUniform(options.maxLevel);
    return far::StencilTableFactory::Create(refiner, options);
}

std::unique_ptr<far::Refiner> CreateUvRefiner(const TableJob& job) {
    if (job.mesh.uvs.empty()) {
        return nullptr;
    }
    return far::Refiner::CreateFaceVarying(*job.scheme, job.mesh.topology, 0, job.fvarLinear,
                                           job.split);
}

void WriteOutputMesh(const std::string& command, const std::string& path,
                     const io::PolygonMesh& mesh, io::Precision precision) {
    std::vector<std::string> warnings;
    io::WriteMesh(path, mesh, precision, &warnings);
    for (const std::string& w : warnings) {
        std::cerr << "isubd " << command << ": warning: " << w << "\n";
    }
}

std::function<void(int, int)> ProgressReporter(const std::string& command) {
    if (!isatty(fileno(stderr))) {
        return {};
    }
    return [command](int level, int maxLevel) {
        std::fprintf(stderr, "isubd %s: composing level %d of %d\n", command.c_str(), level,
                     maxLevel);
    };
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
