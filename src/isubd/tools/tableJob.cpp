#include "isubd/tools/tableJob.h"

#include "isubd/analysis/subdivisionMatrix.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/stencils/lagrangeGrid.h"
#include "isubd/tools/names.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <utility>

#include <unistd.h>

namespace isubd {
namespace tools {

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
        ->capture_default_str()
        ->check(GetSplitRuleNames().GetCheck());
    app.add_option("--fvar-linear", fvarLinear,
                   "texture coordinates (OBJ vt, PLY/OFF per vertex) where their topology has "
                   "seams and boundaries, as OpenSubdiv's FVarLinearInterpolation: none (the "
                   "scheme everywhere, seams are boundaries; default), corners-only (the same for "
                   "isubd's schemes), boundaries (linear along seams and boundaries) or all "
                   "(bilinear)")
        ->check(GetFVarLinearNames().GetCheck());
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

} // namespace tools
} // namespace isubd
