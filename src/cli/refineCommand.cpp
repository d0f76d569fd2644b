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
    SchemeCliOptions scheme;
    std::string input, output, evaluator = "isubd";
    int levels = 1;
    double memoryLimitGiB = 4.0;
};

int RunRefine(const RefineOptions& o) {
    if (o.levels < 1) {
        throw std::invalid_argument("--levels " + std::to_string(o.levels) + " (need at least 1)");
    }
    const osd::EvaluatorKind evaluator = osd::ParseEvaluator(o.evaluator);
    std::unique_ptr<stencils::Scheme> scheme = stencils::CreateScheme(o.scheme.Get());
    std::vector<std::string> warnings;
    const topology::PolygonMesh mesh = io::ReadMesh(o.input, &warnings);
    std::unique_ptr<far::Refiner> refinerPtr = far::Refiner::Create(*scheme, mesh, &warnings);
    far::Refiner& refiner = *refinerPtr;
    for (const std::string& w : warnings) {
        std::cerr << "isubd refine: warning: " << w << "\n";
    }

    far::StencilTableFactory::Options options;
    options.maxLevel = o.levels;
    options.generateIntermediateLevels = false;
    options.memoryLimit = static_cast<std::uint64_t>(o.memoryLimitGiB * (1ull << 30));
    options.progress = ProgressReporter("refine");
    const far::StencilTableFactory::Result tables =
        far::StencilTableFactory::Create(refiner, options);

    std::vector<float> control;
    for (const far::Point3d& p : mesh.points) {
        control.insert(control.end(), {float(p[0]), float(p[1]), float(p[2])});
    }
    const std::vector<float> refined = osd::EvaluateStencils(*tables.table, evaluator, control);

    const topology::QuadTopology& last = refiner.GetLevel(o.levels);
    topology::PolygonMesh out;
    for (std::size_t i = 0; i < refined.size(); i += 3) {
        out.points.push_back({{refined[i], refined[i + 1], refined[i + 2]}});
    }
    out.faceVertices = last.GetFaceVertexIndices();
    out.faceSizes.assign(last.GetNumFaces(), 4);
    io::WriteMesh(o.output, out);
    std::cerr << "isubd refine: " << scheme->GetName() << ", " << o.levels << " level(s), "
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
    sub->add_option("IN", options->input, "input mesh file or generator spec")->required();
    options->scheme.AddTo(*sub);
    sub->add_option("--levels", options->levels, "number of refinement levels")
        ->capture_default_str();
    sub->add_option("--evaluator", options->evaluator,
                    "isubd (isubd's evaluator, all cores), osd-cpu, osd-omp or far")
        ->capture_default_str();
    sub->add_option("--memory-limit", options->memoryLimitGiB,
                    "refuse requests estimated to need more (GiB)")
        ->capture_default_str();
    sub->add_option("-o,--output", options->output, "output mesh (.obj, .ply, .off)")->required();
    return {sub, [options]() { return RunRefine(*options); }};
}

} // namespace cli
} // namespace isubd
