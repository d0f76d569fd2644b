#ifndef ISUBD_TOOLS_SCHEME_OPTIONS_H
#define ISUBD_TOOLS_SCHEME_OPTIONS_H

// The tools layer: the command-line options that choose a surface scheme and a refinement
// job, parsed from text into the library's typed parameters. Shared by the isubd tool and
// isubd-viewer, so that both spell every option the same way; the library itself never
// names a flag.

#include "isubd/far/refiner.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/polygonMesh.h"
#include "isubd/mask/rational.h"
#include "isubd/stencils/endMode.h"
#include "isubd/stencils/schemeRegistry.h"

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace isubd {
namespace tools {

/// A command line the front ends refuse as they refuse an unknown option (exit code 2), after
/// parsing: e.g. a parameter the chosen scheme does not use.
struct UsageError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

/// The options that choose a surface scheme: --scheme, --arity NxM, --points PxQ,
/// --tension, --tension-v, --ends, --omega.
struct SchemeCliOptions {
    std::string scheme = "lagrange";
    std::string arity = "2";
    std::string points = "4";
    std::vector<std::string> tensions, tensionsV;
    std::string ends = "paper";
    std::string omega = "1";

    void AddTo(CLI::App& app);
    /// After `app` (where AddTo added the options) parsed: throws UsageError if an option was
    /// given (even with its default value) that the chosen scheme does not use, in one line
    /// naming it and the scheme that does: "--omega is Kobbelt's parameter; the lagrange
    /// scheme does not use it (add --scheme kobbelt)". Never a parameter dropped silently.
    void CheckGiven(const CLI::App& app) const;
    /// The typed parameters. Throws std::invalid_argument with a one-line reason naming
    /// the option.
    stencils::SchemeOptions Get() const;
    /// The scheme itself (Get(), then stencils::CreateScheme), with the option named in
    /// any error.
    std::unique_ptr<stencils::Scheme> CreateScheme() const;
    /// The options that set the scheme's parameters, as given: "--scheme kobbelt --omega 2".
    std::string Describe() const;
};

/// Refuses refined positions that are not finite (the rules overflowed), naming the first
/// vertex and the scheme's parameters: std::runtime_error.
void CheckRefinedPositions(const io::PolygonMesh& refined, const SchemeCliOptions& scheme);

/// What `refine` and `stencils` share: the input mesh, the scheme, --levels and
/// --memory-limit; Prepare() reads the mesh, prints its warnings and sets up the refiner
/// and the factory options (last level only, factorized).
struct TableJobOptions {
    std::string input;
    SchemeCliOptions scheme;
    int levels = 1;
    double memoryLimitGiB;           ///< default: GetDefaultMemoryLimit()
    std::string fvarLinear = "none"; ///< --fvar-linear, for the texture coordinates
    std::string split = "smooth";    ///< --split: how non-quad faces become quads

    TableJobOptions();

    void AddTo(CLI::App& app);
};

/// The default of --memory-limit: three quarters of the machine's physical memory (4 GiB
/// where it cannot be read), so that what the machine can hold runs.
std::uint64_t GetDefaultMemoryLimit();

/// --memory-limit in GiB to bytes; throws std::invalid_argument unless it is a finite
/// number > 0 (saturates at the largest byte count).
std::uint64_t ParseMemoryLimit(double gib);

/// --tension texts, one per shift s = 1 .. n-1, "A_s" or "A_s:B_s", each value p, p/q or a
/// decimal, resolved by mask::ResolveTensions(). Empty input gives the default (an empty
/// result). Throws std::invalid_argument naming `option` with a one-line reason.
std::vector<mask::Rational> ParseTensions(const std::string& option, int arity,
                                          const std::vector<std::string>& perShift);

struct TableJob {
    std::unique_ptr<stencils::Scheme> scheme;
    io::PolygonMesh mesh;
    std::unique_ptr<far::Refiner> refiner;
    far::StencilTableFactory::Options options;
    topology::FVarLinear fvarLinear = topology::FVarLinear::None;
    far::SplitRule split = far::SplitRule::Smooth;
};

/// "3" -> {3, 3}, "2x3" -> {2, 3}: counts of up to 4 digits. Throws std::invalid_argument
/// naming the option otherwise.
void ParsePair(const std::string& option, const std::string& text, int out[2]);

/// A program's main: returns run(argc, argv), and turns an exception that escapes it (setting
/// up the command line can throw too, e.g. std::bad_alloc) into one line on stderr,
/// "PROGRAM: error: ...", and exit code 1. Never a crash.
int RunMain(const char* program, int (*run)(int, char**), int argc, char** argv);

/// Reads the mesh, creates the scheme and the refiner at level 0 (warnings on stderr), and
/// checks the level count. options.maxLevel is the refiner's: --levels counts the smooth
/// split of non-quad input as level 1, as OpenSubdiv does. Throws std::exception with a one-line
/// reason.
TableJob PrepareTableJob(const TableJobOptions& o, const std::string& command);
/// The same for a mesh in memory (o.input is not read; `name` names the mesh in messages),
/// its warnings appended to `warnings` instead of printed, and no progress lines.
TableJob PrepareTableJob(const TableJobOptions& o, io::PolygonMesh mesh, const std::string& name,
                         std::vector<std::string>& warnings);

/// Checks the memory estimate, refines the job's refiner to its levels and builds its
/// table (the last level, factorized, unless the options say otherwise).
far::StencilTableFactory::Result BuildTable(TableJob& job);
/// The same for another refiner of the job's mesh (e.g. CreateUvRefiner's).
far::StencilTableFactory::Result BuildTable(far::Refiner& refiner,
                                            const far::StencilTableFactory::Options& options);

/// The refiner of the mesh's texture coordinates (face-varying channel 0, with the job's
/// --fvar-linear mode), unrefined; null when the mesh has none. Throws std::invalid_argument
/// naming the element if the scheme cannot refine them.
std::unique_ptr<far::Refiner> CreateUvRefiner(const TableJob& job);

/// io::WriteMesh, with its warnings (texture coordinates a format cannot hold) on stderr as
/// "isubd <command>: warning: ...".
void WriteOutputMesh(const std::string& command, const std::string& path,
                     const io::PolygonMesh& mesh, io::Precision precision);

/// Progress lines on stderr for long work, only when stderr is a terminal (the CLI
/// contract): "isubd <command>: composing level k of L".
std::function<void(int, int)> ProgressReporter(const std::string& command);

} // namespace tools
} // namespace isubd

#endif // ISUBD_TOOLS_SCHEME_OPTIONS_H
