// isubd refine: refine a quad mesh with a surface scheme, directly (level by level, no
// table) or through its stencil table and an evaluator.

#include "commands.h"

#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/far/oneShotRefinement.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/osd/evaluator.h"
#include "isubd/tools/names.h"
#include "isubd/tools/refineJob.h"

#include <iostream>
#include <memory>

namespace isubd {
namespace cli {

namespace {

struct RefineOptions {
    TableJobOptions job;
    std::string output, evaluator; // no evaluator: refined directly, without a table
    bool normals = false;
};

// xyz xyz ..., the layout the evaluators take.
std::vector<float> ToFloats(const std::vector<stencils::Point3d>& points) {
    std::vector<float> out;
    out.reserve(3 * points.size());
    for (const stencils::Point3d& p : points) {
        out.insert(out.end(), {float(p[0]), float(p[1]), float(p[2])});
    }
    return out;
}

// Through a factorized stencil table of the last level and an evaluator (float).
int RefineWithTable(const RefineOptions& o, TableJob& job, osd::EvaluatorKind evaluator) {
    tools::RefinedUvs uvs = tools::RefineUvs(job);
    const far::StencilTableFactory::Result tables = tools::BuildTable(job);
    const std::vector<float> control = ToFloats(job.mesh.points);
    const std::vector<float> refined = osd::EvaluateStencils(*tables.table, evaluator, control);
    std::vector<stencils::Point3d> points(refined.size() / 3);
    for (std::size_t i = 0; i < points.size(); ++i) {
        points[i] = {{refined[3 * i], refined[3 * i + 1], refined[3 * i + 2]}};
    }
    const io::PolygonMesh out = tools::TakeOutput(job, std::move(points), std::move(uvs));
    tools::CheckRefinedPositions(out, o.job.scheme);
    tools::WriteOutputMesh("refine", o.output, out, io::Precision::Float);
    std::cerr << "isubd refine: " << job.scheme->GetName() << ", " << o.job.levels << " level(s), "
              << o.evaluator << ": " << tables.table->GetNumStencils() << " stencils, "
              << tables.table->GetNumWeights() << " weights ("
              << far::FormatBytes(tables.table->GetNumBytes()) << "); wrote " << out.points.size()
              << " vertices and " << out.GetNumFaces() << " faces to " << o.output << "\n";
    return 0;
}

// --normals through a table: the limit table gives positions and tangents at once (its
// stencils are the emitted vertices, in order).
int RefineWithLimitTable(const RefineOptions& o, TableJob& job, osd::EvaluatorKind evaluator) {
    tools::RefinedUvs uvs = tools::RefineUvs(job);
    far::LimitStencilTableFactory::Options options;
    options.maxLevel = job.options.maxLevel;
    options.memoryLimit = job.options.memoryLimit;
    const far::LimitStencilTableFactory::Result tables =
        far::LimitStencilTableFactory::Create(*job.refiner, options);
    const std::vector<float> control = ToFloats(job.mesh.points);
    const osd::LimitEvaluation limit =
        osd::EvaluateLimitStencils(*tables.table, evaluator, control);
    const std::size_t n = limit.positions.size() / 3;
    std::vector<stencils::Point3d> points(n), du(n), dv(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) {
            points[i][k] = limit.positions[3 * i + k];
            du[i][k] = limit.du[3 * i + k];
            dv[i][k] = limit.dv[3 * i + k];
        }
    }
    const io::PolygonMesh out =
        tools::TakeOutput(job, std::move(points), std::move(uvs), far::GetNormals(du, dv), true);
    tools::CheckRefinedPositions(out, o.job.scheme);
    tools::WriteOutputMesh("refine", o.output, out, io::Precision::Float);
    std::cerr << "isubd refine: " << job.scheme->GetName() << ", " << o.job.levels << " level(s), "
              << o.evaluator << ": limit table of " << tables.table->GetNumStencils()
              << " stencils (" << tables.numExact << " with exact tangent masks); wrote "
              << out.points.size() << " vertices with normals and " << out.GetNumFaces()
              << " faces to " << o.output << "\n";
    return 0;
}

// One shot: the rules level by level on the positions (double), two levels at a time.
int RefineDirectly(const RefineOptions& o, TableJob& job) {
    const io::PolygonMesh out = tools::RefineDirectly(job, o.normals);
    tools::CheckRefinedPositions(out, o.job.scheme);
    tools::WriteOutputMesh("refine", o.output, out, io::Precision::Double);
    std::cerr << "isubd refine: " << job.scheme->GetName() << ", " << o.job.levels
              << " level(s), directly (no table); wrote " << out.points.size() << " vertices"
              << (o.normals ? " with limit normals" : "") << " and " << out.GetNumFaces()
              << " faces to " << o.output << "\n";
    return 0;
}

int RunRefine(const RefineOptions& o) {
    // A bad evaluator name is refused before the mesh is read.
    const osd::EvaluatorKind evaluator =
        o.evaluator.empty() ? osd::EvaluatorKind::Isubd
                            : tools::GetEvaluatorNames().Parse("--evaluator", o.evaluator);
    TableJob job = tools::PrepareTableJob(o.job, "refine");
    if (o.evaluator.empty()) {
        return RefineDirectly(o, job);
    }
    return o.normals ? RefineWithLimitTable(o, job, evaluator) : RefineWithTable(o, job, evaluator);
}

} // namespace

Command AddRefineCommand(CLI::App& app) {
    auto options = std::make_shared<RefineOptions>();
    CLI::App* sub = app.add_subcommand(
        "refine", "Refine a mesh (OBJ, PLY, OFF, or grid:NxM / torus:NxM) with a surface scheme");
    options->job.AddTo(*sub);
    sub->add_option("--evaluator", options->evaluator,
                    "build the last level's stencil table and apply it with isubd (isubd's "
                    "evaluator, all cores), osd-cpu, osd-omp or far; without it the rules "
                    "refine the positions directly, level by level, in double precision")
        ->check(tools::GetEvaluatorNames().GetCheck());
    sub->add_flag("--normals", options->normals,
                  "write the limit surface's normals (OBJ vn, PLY nx ny nz, OFF NOFF; one per "
                  "vertex, from the "
                  "scheme's limit tangents: docs/limit.md); with --evaluator through a limit "
                  "stencil table");
    sub->add_option("-o,--output", options->output, "output mesh (.obj, .ply, .off)")->required();
    return {sub, [options, sub]() {
                options->job.scheme.CheckGiven(*sub);
                return RunRefine(*options);
            }};
}

} // namespace cli
} // namespace isubd
