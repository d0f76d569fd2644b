// isubd refine: refine a quad mesh with a surface scheme through its stencil table.

#include "commands.h"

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
    std::string output, evaluator = "isubd";
};

int RunRefine(const RefineOptions& o) {
    const osd::EvaluatorKind evaluator = osd::ParseEvaluator(o.evaluator);
    TableJob job = tools::PrepareTableJob(o.job, "refine");
    const far::StencilTableFactory::Result tables = tools::BuildTable(job);
    const io::PolygonMesh& mesh = job.mesh;

    std::vector<float> control;
    for (const stencils::Point3d& p : mesh.points) {
        control.insert(control.end(), {float(p[0]), float(p[1]), float(p[2])});
    }
    const std::vector<float> refined = osd::EvaluateStencils(*tables.table, evaluator, control);

    const topology::QuadTopology& last = job.refiner->GetLevel(o.job.levels);
    io::PolygonMesh out;
    for (std::size_t i = 0; i < refined.size(); i += 3) {
        out.points.push_back({{refined[i], refined[i + 1], refined[i + 2]}});
    }
    out.topology.numVertices = static_cast<int>(out.points.size());
    out.topology.faceVertices = last.GetEmittedFaceVertices();
    out.topology.faceSizes.assign(out.topology.faceVertices.size() / 4, 4);
    tools::CheckRefinedPositions(out, o.job.scheme);
    io::WriteMesh(o.output, out);
    std::cerr << "isubd refine: " << job.scheme->GetName() << ", " << o.job.levels << " level(s), "
              << o.evaluator << ": " << tables.table->GetNumStencils() << " stencils, "
              << tables.table->GetNumWeights() << " weights ("
              << far::FormatBytes(tables.table->GetNumBytes()) << "); wrote " << out.points.size()
              << " vertices and " << out.GetNumFaces() << " faces to " << o.output << "\n";
    return 0;
}

} // namespace

Command AddRefineCommand(CLI::App& app) {
    auto options = std::make_shared<RefineOptions>();
    CLI::App* sub = app.add_subcommand(
        "refine", "Refine a mesh (OBJ, PLY, OFF, or grid:NxM / torus:NxM) with a surface scheme");
    options->job.AddTo(*sub);
    sub->add_option("--evaluator", options->evaluator,
                    "isubd (isubd's evaluator, all cores), osd-cpu, osd-omp or far")
        ->capture_default_str();
    sub->add_option("-o,--output", options->output, "output mesh (.obj, .ply, .off)")->required();
    return {sub, [options]() { return RunRefine(*options); }};
}

} // namespace cli
} // namespace isubd
