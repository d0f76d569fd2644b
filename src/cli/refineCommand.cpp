// isubd refine: refine a quad mesh with a surface scheme, directly (level by level, no
// table) or through its stencil table and an evaluator.

#include "commands.h"

#include "isubd/far/oneShotRefinement.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/osd/evaluator.h"

#include <iostream>
#include <memory>

namespace isubd {
namespace cli {

namespace {

struct RefineOptions {
    TableJobOptions job;
    std::string output, evaluator; // no evaluator: refined directly, without a table
};

// The last level's faces (holes left out) beside its positions (copies that non-manifold
// input needed written once); the refiner is released first, so that its topology and the
// output are not held at once for long.
io::PolygonMesh TakeOutput(TableJob& job, std::vector<stencils::Point3d> points) {
    io::PolygonMesh out;
    topology::QuadTopology::EmittedMesh emitted = job.refiner->TakeLastLevelMesh();
    job.refiner.reset();
    out.topology.faceVertices = std::move(emitted.faceVertices);
    if (emitted.vertices.empty()) {
        out.points = std::move(points);
    } else {
        out.points.reserve(emitted.vertices.size());
        for (int v : emitted.vertices) {
            out.points.push_back(points[v]);
        }
    }
    out.topology.numVertices = static_cast<int>(out.points.size());
    out.topology.faceSizes.assign(out.topology.faceVertices.size() / 4, 4);
    return out;
}

// Through a factorized stencil table of the last level and an evaluator (float).
int RefineWithTable(const RefineOptions& o, TableJob& job) {
    const osd::EvaluatorKind evaluator = osd::ParseEvaluator(o.evaluator);
    const far::StencilTableFactory::Result tables = tools::BuildTable(job);
    std::vector<float> control;
    for (const stencils::Point3d& p : job.mesh.points) {
        control.insert(control.end(), {float(p[0]), float(p[1]), float(p[2])});
    }
    const std::vector<float> refined = osd::EvaluateStencils(*tables.table, evaluator, control);
    std::vector<stencils::Point3d> points(refined.size() / 3);
    for (std::size_t i = 0; i < points.size(); ++i) {
        points[i] = {{refined[3 * i], refined[3 * i + 1], refined[3 * i + 2]}};
    }
    const io::PolygonMesh out = TakeOutput(job, std::move(points));
    tools::CheckRefinedPositions(out, o.job.scheme);
    io::WriteMesh(o.output, out, io::Precision::Float);
    std::cerr << "isubd refine: " << job.scheme->GetName() << ", " << o.job.levels << " level(s), "
              << o.evaluator << ": " << tables.table->GetNumStencils() << " stencils, "
              << tables.table->GetNumWeights() << " weights ("
              << far::FormatBytes(tables.table->GetNumBytes()) << "); wrote " << out.points.size()
              << " vertices and " << out.GetNumFaces() << " faces to " << o.output << "\n";
    return 0;
}

// One shot: the rules level by level on the positions (double), two levels at a time.
int RefineDirectly(const RefineOptions& o, TableJob& job) {
    far::OneShotOptions options;
    options.maxLevel = o.job.levels;
    options.memoryLimit = job.options.memoryLimit;
    options.progress = job.options.progress;
    std::vector<stencils::Point3d> points =
        far::RefineOneShot(*job.refiner, job.mesh.points, options);
    job.mesh = io::PolygonMesh(); // the control mesh is not needed any more
    const io::PolygonMesh out = TakeOutput(job, std::move(points));
    tools::CheckRefinedPositions(out, o.job.scheme);
    io::WriteMesh(o.output, out, io::Precision::Double);
    std::cerr << "isubd refine: " << job.scheme->GetName() << ", " << o.job.levels
              << " level(s), directly (no table); wrote " << out.points.size() << " vertices and "
              << out.GetNumFaces() << " faces to " << o.output << "\n";
    return 0;
}

int RunRefine(const RefineOptions& o) {
    if (!o.evaluator.empty()) {
        osd::ParseEvaluator(o.evaluator); // refuse a bad name before reading the mesh
    }
    TableJob job = tools::PrepareTableJob(o.job, "refine");
    return o.evaluator.empty() ? RefineDirectly(o, job) : RefineWithTable(o, job);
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
                    "refine the positions directly, level by level, in double precision");
    sub->add_option("-o,--output", options->output, "output mesh (.obj, .ply, .off)")->required();
    return {sub, [options]() { return RunRefine(*options); }};
}

} // namespace cli
} // namespace isubd
