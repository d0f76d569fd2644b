// isubd stencils: build a scheme's stencil table and export it (docs/stencil-format.md).
// isubd apply: apply an exported table to control points.

#include "commands.h"

#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/stencilFile.h"
#include "isubd/osd/evaluator.h"
#include "isubd/tools/refineJob.h"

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

template <class REAL>
void Write(const StencilsOptions& o, const far::StencilTableReal<REAL>& table,
           const io::StencilFileContents& contents,
           const std::vector<io::StencilFileChannel<REAL>>& channels) {
    o.format == "json" ? io::WriteStencilJson(o.output, table, contents, channels)
                       : io::WriteStencilFile(o.output, table, contents, channels);
}

int RunStencils(const StencilsOptions& o) {
    TableJob job = tools::PrepareTableJob(o.job, "stencils");
    far::StencilTableFactory::Options& options = job.options;
    options.generateIntermediateLevels = o.perLevel;
    options.factorizeIntermediateLevels = !o.perLevel;
    options.generateDoubleTable = o.precision == "double";
    // The texture coordinates first: a channel the scheme cannot refine is refused before
    // the vertex table's work.
    std::unique_ptr<far::Refiner> uvRefiner = tools::CreateUvRefiner(job);
    std::unique_ptr<tools::ExportedTable> uv;
    if (uvRefiner) {
        uv = std::make_unique<tools::ExportedTable>(tools::ExportTable(
            tools::BuildTable(*uvRefiner, options), *uvRefiner, options.maxLevel, o.perLevel));
        uvRefiner.reset();
    }
    const tools::ExportedTable vertices =
        tools::ExportTable(tools::BuildTable(job), *job.refiner, job.options.maxLevel, o.perLevel);
    io::StencilFileContents contents;
    contents.metadataJson = tools::GetTableMetadata(o.job, *job.scheme, job.mesh, o.perLevel);
    contents.lastLevelFaces = &vertices.faces;
    if (o.precision == "double") {
        std::vector<io::StencilFileChannel<double>> channels;
        if (uv) {
            channels.push_back({"uv", uv->tables.tableDouble.get(), &uv->faces});
        }
        Write(o, *vertices.tables.tableDouble, contents, channels);
    } else {
        std::vector<io::StencilFileChannel<float>> channels;
        if (uv) {
            channels.push_back({"uv", uv->tables.table.get(), &uv->faces});
        }
        Write(o, *vertices.tables.table, contents, channels);
    }
    const far::StencilTable& table = *vertices.tables.table;
    std::cerr << "isubd stencils: " << job.scheme->GetName() << ", " << o.job.levels
              << " level(s), " << (o.perLevel ? "per level" : "factorized") << ", " << o.precision
              << ": " << table.GetNumStencils() << " stencils, " << table.GetNumWeights()
              << " weights, " << vertices.faces.size() / 4 << " faces";
    if (uv) {
        std::cerr << "; uv channel: " << uv->tables.table->GetNumStencils() << " stencils, "
                  << uv->tables.table->GetNumWeights() << " weights";
    }
    std::cerr << "; wrote " << o.output << "\n";
    return 0;
}

struct ApplyOptions {
    std::string table, control, output;
};

// A table applied to control points of `dim` floats each: the last level's values.
std::vector<float> ApplyLastLevel(const isubd_reader::StencilTableData& data,
                                  const std::vector<float>& control, int dim) {
    io::LoadedTables tables = io::ToStencilTables(data);
    const std::vector<float> all =
        osd::EvaluateStencils(*tables.table, osd::EvaluatorKind::Isubd, control, dim);
    return std::vector<float>(all.begin() + std::ptrdiff_t(dim) * data.GetLastLevelBegin(),
                              all.end());
}

// The table's uv channel applied to the control mesh's texture coordinates, into `out`;
// a warning where one of the two has them and the other not.
void ApplyUvs(const ApplyOptions& o, const isubd_reader::StencilFile& file,
              const io::PolygonMesh& control, io::PolygonMesh& out) {
    const isubd_reader::FVarChannel* channel = file.FindChannel("uv");
    if (!channel || control.uvs.empty()) {
        if (channel || !control.uvs.empty()) {
            std::cerr << "isubd apply: warning: no texture coordinates written: "
                      << (channel ? o.control + " has none" : o.table + " has no uv channel")
                      << "\n";
        }
        return;
    }
    if (control.uvs.size() != channel->numControlVertices) {
        throw std::invalid_argument(o.control + " has " + std::to_string(control.uvs.size()) +
                                    " texture coordinates, but the uv channel of " + o.table +
                                    " needs " + std::to_string(channel->numControlVertices));
    }
    std::vector<float> values;
    for (const std::array<double, 2>& uv : control.uvs) {
        values.insert(values.end(), {float(uv[0]), float(uv[1])});
    }
    const std::vector<float> refined = ApplyLastLevel(*channel, values, 2);
    for (std::size_t i = 0; i < refined.size(); i += 2) {
        out.uvs.push_back({refined[i], refined[i + 1]});
    }
    topology::FVarChannel uv;
    uv.numValues = static_cast<int>(out.uvs.size());
    uv.valueIndices.assign(channel->faceValues.begin(), channel->faceValues.end());
    out.topology.fvarChannels.push_back(std::move(uv));
}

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
    std::vector<float> points;
    for (const stencils::Point3d& p : control.points) {
        points.insert(points.end(), {float(p[0]), float(p[1]), float(p[2])});
    }
    const std::vector<float> refined = ApplyLastLevel(file, points, 3);
    io::PolygonMesh out;
    for (std::size_t i = 0; i < refined.size(); i += 3) {
        out.points.push_back({{refined[i], refined[i + 1], refined[i + 2]}});
    }
    out.topology.numVertices = static_cast<int>(out.points.size());
    out.topology.faceVertices.assign(file.faceVertices.begin(), file.faceVertices.end());
    out.topology.faceSizes.assign(file.faceVertices.size() / 4, 4);
    ApplyUvs(o, file, control, out);
    tools::WriteOutputMesh("apply", o.output, out, io::Precision::Float); // evaluated in float
    std::cerr << "isubd apply: " << file.numStencils << " stencils on " << control.points.size()
              << " control points; wrote " << out.points.size() << " vertices"
              << (out.uvs.empty() ? "" : ", " + std::to_string(out.uvs.size()) + " uvs") << " and "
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
