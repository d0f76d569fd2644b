// isubd stencils: build a scheme's stencil table and export it (docs/stencil-format.md).
// isubd apply: apply an exported table to control points.

#include "commands.h"

#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/stencilFile.h"
#include "isubd/osd/evaluator.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

namespace isubd {
namespace cli {

namespace {

struct StencilsOptions {
    TableJobOptions job;
    std::string output, precision = "float", format = "binary";
    bool perLevel = false;
};

std::string Metadata(const StencilsOptions& o, const stencils::Scheme& scheme,
                     const io::PolygonMesh& mesh) {
    nlohmann::ordered_json j;
    j["scheme"] = scheme.GetName();
    nlohmann::ordered_json params;
    params["scheme"] = o.job.scheme.scheme;
    params["arity"] = o.job.scheme.arity;
    params["points"] = o.job.scheme.points;
    params["tension"] = o.job.scheme.tensions;
    params["tension_v"] = o.job.scheme.tensionsV;
    params["ends"] = o.job.scheme.ends;
    params["omega"] = o.job.scheme.omega;
    j["parameters"] = params;
    j["levels"] = o.job.levels;
    j["layout"] = o.perLevel ? "per-level" : "factorized";
    j["control_vertices"] = mesh.points.size();
    char hash[24];
    std::snprintf(hash, sizeof hash, "%016llx",
                  static_cast<unsigned long long>(io::HashTopology(mesh.topology)));
    j["topology_hash"] = hash;
    j["input"] = o.job.input;
    return j.dump();
}

int RunStencils(const StencilsOptions& o) {
    TableJob job = tools::PrepareTableJob(o.job, "stencils");
    far::StencilTableFactory::Options& options = job.options;
    options.generateIntermediateLevels = o.perLevel;
    options.factorizeIntermediateLevels = !o.perLevel;
    options.generateDoubleTable = o.precision == "double";
    auto tables = tools::BuildTable(job);
    io::StencilFileContents contents;
    contents.metadataJson = Metadata(o, *job.scheme, job.mesh);
    // A factorized table keeps the vertices the mesh emits, each once; a per-level one every
    // vertex of every level (levels cascade), its faces over the last level's.
    topology::QuadTopology::EmittedMesh emitted =
        job.refiner->GetLevel(o.job.levels).GetEmittedMesh();
    if (!emitted.vertices.empty() && !o.perLevel) {
        tables.table = std::make_unique<far::StencilTable>(
            far::SelectStencils(*tables.table, emitted.vertices));
        if (tables.tableDouble) {
            tables.tableDouble = std::make_unique<far::StencilTableDouble>(
                far::SelectStencils(*tables.tableDouble, emitted.vertices));
        }
    } else if (!emitted.vertices.empty()) {
        emitted.faceVertices = job.refiner->GetLevel(o.job.levels).GetEmittedFaceVertices();
    }
    const std::vector<int>& faces = emitted.faceVertices;
    contents.lastLevelFaces = &faces;
    const bool json = o.format == "json";
    if (o.precision == "double") {
        json ? io::WriteStencilJson(o.output, *tables.tableDouble, contents)
             : io::WriteStencilFile(o.output, *tables.tableDouble, contents);
    } else {
        json ? io::WriteStencilJson(o.output, *tables.table, contents)
             : io::WriteStencilFile(o.output, *tables.table, contents);
    }
    std::cerr << "isubd stencils: " << job.scheme->GetName() << ", " << o.job.levels
              << " level(s), " << (o.perLevel ? "per level" : "factorized") << ", " << o.precision
              << ": " << tables.table->GetNumStencils() << " stencils, "
              << tables.table->GetNumWeights() << " weights, " << faces.size() / 4
              << " faces; wrote " << o.output << "\n";
    return 0;
}

struct ApplyOptions {
    std::string table, control, output;
};

int RunApply(const ApplyOptions& o) {
    isubd_reader::StencilFile file;
    std::string error;
    if (!isubd_reader::ReadStencilFile(o.table.c_str(), file, error)) {
        throw std::runtime_error(error);
    }
    const io::PolygonMesh control = io::ReadMesh(o.control);
    if (control.points.size() != file.numControlVertices) {
        throw std::invalid_argument(o.control + " has " + std::to_string(control.points.size()) +
                                    " vertices, but " + o.table + " needs " +
                                    std::to_string(file.numControlVertices));
    }
    io::LoadedTables tables = io::ToStencilTables(file);
    std::vector<float> points;
    for (const stencils::Point3d& p : control.points) {
        points.insert(points.end(), {float(p[0]), float(p[1]), float(p[2])});
    }
    const std::vector<float> all =
        osd::EvaluateStencils(*tables.table, osd::EvaluatorKind::Isubd, points);
    // The last level: what the faces index.
    const std::uint32_t begin = file.GetLastLevelBegin();
    io::PolygonMesh out;
    for (std::size_t i = 3 * static_cast<std::size_t>(begin); i < all.size(); i += 3) {
        out.points.push_back({{all[i], all[i + 1], all[i + 2]}});
    }
    out.topology.numVertices = static_cast<int>(out.points.size());
    out.topology.faceVertices.assign(file.faceVertices.begin(), file.faceVertices.end());
    out.topology.faceSizes.assign(file.faceVertices.size() / 4, 4);
    io::WriteMesh(o.output, out, io::Precision::Float); // evaluated in float
    std::cerr << "isubd apply: " << file.numStencils << " stencils on " << control.points.size()
              << " control points; wrote " << out.points.size() << " vertices and "
              << out.GetNumFaces() << " faces to " << o.output << "\n";
    return 0;
}

} // namespace

Command AddStencilsCommand(CLI::App& app) {
    auto options = std::make_shared<StencilsOptions>();
    CLI::App* sub = app.add_subcommand(
        "stencils", "Build a scheme's stencil table and export it (docs/stencil-format.md)");
    options->job.AddTo(*sub);
    sub->add_flag("--per-level", options->perLevel,
                  "one table per level, each over the previous level (cascading), instead of "
                  "the last level factorized over the control vertices");
    sub->add_option("--precision", options->precision, "weights: float or double")
        ->check(CLI::IsMember({"float", "double"}))
        ->capture_default_str();
    sub->add_option("--format", options->format, "binary (for renderers) or json (to inspect)")
        ->check(CLI::IsMember({"binary", "json"}))
        ->capture_default_str();
    sub->add_option("-o,--output", options->output, "output table")->required();
    return {sub, [options]() { return RunStencils(*options); }};
}

Command AddApplyCommand(CLI::App& app) {
    auto options = std::make_shared<ApplyOptions>();
    CLI::App* sub = app.add_subcommand(
        "apply", "Apply an exported stencil table to control points from a mesh file");
    sub->add_option("TABLE", options->table, "a table written by isubd stencils")->required();
    sub->add_option("CONTROL", options->control, "mesh whose vertices are the control points")
        ->required();
    sub->add_option("-o,--output", options->output, "output mesh (.obj, .ply, .off)")->required();
    return {sub, [options]() { return RunApply(*options); }};
}

} // namespace cli
} // namespace isubd
