// isubd stencils: build a scheme's stencil table and export it (docs/stencil-format.md).
// isubd apply: apply an exported table to control points.

#include "commands.h"

#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/stencilFile.h"
#include "isubd/osd/evaluator.h"
#include "isubd/tools/names.h"
#include "isubd/tools/refineJob.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <functional>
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
    tools::GetTableFormatNames().Parse("--format", o.format) == tools::TableFormat::Json
        ? io::WriteStencilJson(o.output, table, contents, channels)
        : io::WriteStencilFile(o.output, table, contents, channels);
}

int RunStencils(const StencilsOptions& o) {
    TableJob job = tools::PrepareTableJob(o.job, "stencils");
    far::StencilTableFactory::Options& options = job.options;
    options.generateIntermediateLevels = o.perLevel;
    options.factorizeIntermediateLevels = !o.perLevel;
    const bool useDouble =
        tools::GetPrecisionNames().Parse("--precision", o.precision) == io::Precision::Double;
    options.generateDoubleTable = useDouble;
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
    if (useDouble) {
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
    std::string table;
    std::vector<std::string> controls;
    std::string output;
    int firstFrame = 1;
};

// A loaded table applied to control values of `dim` floats each: the last level's values.
struct LoadedTable {
    io::LoadedTables tables;
    std::uint32_t lastLevelBegin = 0;

    explicit LoadedTable(const isubd_reader::StencilTableData& data)
        : tables(io::ToStencilTables(data))
        , lastLevelBegin(data.GetLastLevelBegin()) {}

    std::vector<float> Apply(const std::vector<float>& control, int dim) const {
        const std::vector<float> all =
            osd::EvaluateStencils(*tables.table, osd::EvaluatorKind::Isubd, control, dim);
        return std::vector<float>(all.begin() + std::ptrdiff_t(dim) * lastLevelBegin, all.end());
    }
};

// Where an output path names its frame: the first %d, %0Nd or {} (size 0: none).
struct FramePattern {
    std::size_t at = std::string::npos, size = 0;
    int width = 0;
};

FramePattern FindFramePattern(const std::string& pattern) {
    FramePattern out;
    const std::size_t braces = pattern.find("{}");
    if (braces != std::string::npos) {
        out = {braces, 2, 0};
    }
    for (std::size_t at = pattern.find('%'); at != std::string::npos && at < out.at;
         at = pattern.find('%', at + 1)) {
        std::size_t k = at + 1;
        while (k < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[k]))) {
            ++k;
        }
        if (k < pattern.size() && pattern[k] == 'd') {
            const int width = k > at + 1 ? std::stoi(pattern.substr(at + 1, k - at - 1)) : 0;
            return {at, k + 1 - at, width};
        }
    }
    return out;
}

// The pattern with its frame field replaced by the (zero-padded) frame number.
std::string FramePath(const std::string& pattern, const FramePattern& field, int frame) {
    std::string number = std::to_string(frame);
    if (int(number.size()) < field.width) {
        number.insert(number.begin() + (frame < 0 ? 1 : 0), field.width - number.size(), '0');
    }
    return pattern.substr(0, field.at) + number + pattern.substr(field.at + field.size);
}

// A string of the table's metadata (e.g. "topology_hash"), empty if it has none.
std::string GetMetadataString(const isubd_reader::StencilFile& file, const char* key) {
    const nlohmann::json j = nlohmann::json::parse(file.metadata, nullptr, false);
    if (j.is_object() && j.contains(key) && j[key].is_string()) {
        return j[key].get<std::string>();
    }
    return {};
}

// The table's uv channel applied to the control mesh's texture coordinates, into `out`;
// a warning where one of the two has them and the other not.
void ApplyUvs(const ApplyOptions& o, const std::string& controlPath,
              const isubd_reader::FVarChannel* channel, const LoadedTable* uvTable,
              const std::string& uvHash, const io::PolygonMesh& control, io::PolygonMesh& out) {
    if (!channel || control.uvs.empty()) {
        if (channel || !control.uvs.empty()) {
            std::cerr << "isubd apply: warning: no texture coordinates written: "
                      << (channel ? controlPath + " has none" : o.table + " has no uv channel")
                      << "\n";
        }
        return;
    }
    if (control.uvs.size() != channel->numControlVertices) {
        throw std::invalid_argument(controlPath + " has " + std::to_string(control.uvs.size()) +
                                    " texture coordinates, but the uv channel of " + o.table +
                                    " needs " + std::to_string(channel->numControlVertices));
    }
    if (!uvHash.empty() && !control.topology.fvarChannels.empty()) {
        const std::string hash =
            tools::FormatHash(io::HashChannelTopology(control.topology.fvarChannels[0]));
        if (hash != uvHash) {
            throw std::invalid_argument(controlPath +
                                        ": its texture coordinates' indices are not "
                                        "those the uv channel of " +
                                        o.table + " was built for (uv topology hash " + hash +
                                        ", the table's " + uvHash + ")");
        }
    }
    std::vector<float> values;
    for (const std::array<double, 2>& uv : control.uvs) {
        values.insert(values.end(), {float(uv[0]), float(uv[1])});
    }
    const std::vector<float> refined = uvTable->Apply(values, 2);
    for (std::size_t i = 0; i < refined.size(); i += 2) {
        out.uvs.push_back({refined[i], refined[i + 1]});
    }
    topology::FVarChannel uv;
    uv.numValues = static_cast<int>(out.uvs.size());
    uv.valueIndices.assign(channel->faceValues.begin(), channel->faceValues.end());
    out.topology.fvarChannels.push_back(std::move(uv));
}

int RunApply(const ApplyOptions& o) {
    const FramePattern field = FindFramePattern(o.output);
    const bool frames = field.size > 0;
    if (o.controls.size() > 1 && !frames) {
        throw std::invalid_argument("-o " + o.output + ": " + std::to_string(o.controls.size()) +
                                    " control meshes need an output pattern with %04d or {}");
    }
    isubd_reader::StencilFile file;
    std::string error;
    if (!isubd_reader::ReadStencilFile(o.table.c_str(), file, error)) {
        char first = 0;
        std::ifstream(o.table, std::ios::binary).get(first);
        if (first == '{') {
            // The JSON form is for reading by eye; it is not read back (its numbers are
            // decimal, the binary form's exact).
            throw std::runtime_error(o.table + ": the JSON form of a table (stencils --format "
                                               "json) is for inspection; apply reads the "
                                               "binary form (stencils without --format json)");
        }
        throw std::runtime_error(error);
    }
    const std::string tableHash = GetMetadataString(file, "topology_hash");
    const std::string uvHash = GetMetadataString(file, "uv_topology_hash");
    if (tableHash.empty()) {
        std::cerr << "isubd apply: warning: " << o.table
                  << " has no topology hash: the control meshes' faces are not checked\n";
    }
    const LoadedTable vertices(file);
    const isubd_reader::FVarChannel* channel = file.FindChannel("uv");
    std::unique_ptr<LoadedTable> uvTable;
    if (channel) {
        uvTable = std::make_unique<LoadedTable>(*channel);
    }
    const std::function<void(int, int)> progress = tools::ProgressReporter("apply");
    for (std::size_t k = 0; k < o.controls.size(); ++k) {
        const std::string& path = o.controls[k];
        const std::string output =
            frames ? FramePath(o.output, field, o.firstFrame + static_cast<int>(k)) : o.output;
        if (progress && o.controls.size() > 1) {
            std::fprintf(stderr, "isubd apply: frame %zu of %zu\n", k + 1, o.controls.size());
        }
        const io::PolygonMesh control = io::ReadMesh(path);
        if (control.points.size() != file.numControlVertices) {
            throw std::invalid_argument(path + " has " + std::to_string(control.points.size()) +
                                        " vertices, but " + o.table + " needs " +
                                        std::to_string(file.numControlVertices));
        }
        const std::string hash = tools::FormatHash(io::HashTopology(control.topology));
        if (!tableHash.empty() && hash != tableHash) {
            throw std::invalid_argument(path + ": its faces are not those " + o.table +
                                        " was built for (topology hash " + hash + ", the table's " +
                                        tableHash + ")");
        }
        io::CheckPositions(control, path);
        std::vector<float> points;
        points.reserve(3 * control.points.size());
        for (const stencils::Point3d& p : control.points) {
            points.insert(points.end(), {float(p[0]), float(p[1]), float(p[2])});
        }
        const std::vector<float> refined = vertices.Apply(points, 3);
        io::PolygonMesh out;
        for (std::size_t i = 0; i < refined.size(); i += 3) {
            out.points.push_back({{refined[i], refined[i + 1], refined[i + 2]}});
        }
        out.topology.numVertices = static_cast<int>(out.points.size());
        out.topology.faceVertices.assign(file.faceVertices.begin(), file.faceVertices.end());
        out.topology.faceSizes.assign(file.faceVertices.size() / 4, 4);
        ApplyUvs(o, path, channel, uvTable.get(), uvHash, control, out);
        tools::WriteOutputMesh("apply", output, out, io::Precision::Float); // evaluated in float
        if (o.controls.size() == 1) {
            std::cerr << "isubd apply: " << file.numStencils << " stencils on "
                      << control.points.size() << " control points; wrote " << out.points.size()
                      << " vertices"
                      << (out.uvs.empty() ? "" : ", " + std::to_string(out.uvs.size()) + " uvs")
                      << " and " << out.GetNumFaces() << " faces to " << output << "\n";
        }
    }
    if (o.controls.size() > 1) {
        std::cerr << "isubd apply: " << file.numStencils << " stencils on " << o.controls.size()
                  << " frames; wrote " << FramePath(o.output, field, o.firstFrame) << " .. "
                  << FramePath(o.output, field, o.firstFrame + int(o.controls.size()) - 1) << "\n";
    }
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
        ->check(tools::GetPrecisionNames().GetCheck())
        ->capture_default_str();
    sub->add_option("--format", options->format, "binary (for renderers) or json (to inspect)")
        ->check(tools::GetTableFormatNames().GetCheck())
        ->capture_default_str();
    sub->add_option("-o,--output", options->output, "output table")->required();
    return {sub, [options, sub]() {
                options->job.scheme.CheckGiven(*sub);
                return RunStencils(*options);
            }};
}

Command AddApplyCommand(CLI::App& app) {
    auto options = std::make_shared<ApplyOptions>();
    CLI::App* sub = app.add_subcommand(
        "apply", "Apply an exported stencil table to control points from mesh files (one, or "
                 "the frames of an animated cage)");
    sub->add_option("TABLE", options->table, "a table written by isubd stencils")->required();
    sub->add_option("CONTROL", options->controls,
                    "meshes whose vertices are the control points, with the table's faces "
                    "(checked by its topology hash); several are frames")
        ->required();
    sub->add_option("-o,--output", options->output,
                    "output mesh (.obj, .ply, .off); for frames a pattern with %04d or {} "
                    "(the frame number)")
        ->required();
    sub->add_option("--first-frame", options->firstFrame,
                    "the frame number of the first control mesh in the output names")
        ->capture_default_str();
    return {sub, [options]() { return RunApply(*options); }};
}

} // namespace cli
} // namespace isubd
