#ifndef ISUBD_TOOLS_TABLE_JOB_H
#define ISUBD_TOOLS_TABLE_JOB_H

// The job `isubd refine`, `isubd stencils`, isubd-viewer and the Python package share: the
// options that name a mesh, a scheme and a level count, and the mesh read, the refiner set
// up and the stencil table built from them.

#include "isubd/far/refiner.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/polygonMesh.h"
#include "isubd/tools/schemeOptions.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace isubd {
namespace tools {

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

struct TableJob {
    std::unique_ptr<stencils::Scheme> scheme;
    io::PolygonMesh mesh;
    std::unique_ptr<far::Refiner> refiner;
    far::StencilTableFactory::Options options;
    topology::FVarLinear fvarLinear = topology::FVarLinear::None;
    far::SplitRule split = far::SplitRule::Smooth;
};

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

#endif // ISUBD_TOOLS_TABLE_JOB_H
