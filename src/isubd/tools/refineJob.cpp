#include "isubd/tools/refineJob.h"

#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/far/oneShotRefinement.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/io/stencilFile.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace isubd {
namespace tools {

RefinedUvs RefineUvs(const TableJob& job) {
    RefinedUvs out;
    const std::unique_ptr<far::Refiner> refiner = CreateUvRefiner(job);
    if (!refiner) {
        return out;
    }
    std::vector<stencils::Point3d> control;
    control.reserve(job.mesh.uvs.size());
    for (const auto& uv : job.mesh.uvs) {
        control.push_back({{uv[0], uv[1], 0.0}});
    }
    far::OneShotOptions options;
    options.maxLevel = job.options.maxLevel;
    options.memoryLimit = job.options.memoryLimit;
    std::vector<stencils::Point3d> values = far::RefineOneShot(*refiner, control, options);
    topology::QuadTopology::EmittedMesh emitted =
        far::internal::RefinerAccess::TakeLastLevelMesh(*refiner);
    out.faceValues = std::move(emitted.faceVertices);
    const std::vector<stencils::Point3d> kept = emitted.Select(std::move(values));
    for (const stencils::Point3d& p : kept) {
        out.values.push_back({p[0], p[1]});
    }
    return out;
}

io::PolygonMesh TakeOutput(TableJob& job, std::vector<stencils::Point3d> points, RefinedUvs uvs,
                           std::vector<stencils::Point3d> normals, bool emittedOnly) {
    io::PolygonMesh out;
    topology::QuadTopology::EmittedMesh emitted =
        far::internal::RefinerAccess::TakeLastLevelMesh(*job.refiner);
    job.refiner.reset();
    if (emittedOnly) {
        emitted.vertices.clear(); // Select() then moves the data through
    }
    out.topology.faceVertices = std::move(emitted.faceVertices);
    out.points = emitted.Select(std::move(points));
    if (!normals.empty()) {
        out.normals = emitted.Select(std::move(normals));
    }
    out.topology.numVertices = static_cast<int>(out.points.size());
    out.topology.faceSizes.assign(out.topology.faceVertices.size() / 4, 4);
    if (!uvs.values.empty()) {
        if (uvs.faceValues.size() != out.topology.faceVertices.size()) {
            throw std::logic_error("the texture coordinates' faces are not the vertices'");
        }
        out.uvs = std::move(uvs.values);
        topology::FVarChannel channel;
        channel.numValues = static_cast<int>(out.uvs.size());
        channel.valueIndices = std::move(uvs.faceValues);
        out.topology.fvarChannels.push_back(std::move(channel));
    }
    return out;
}

io::PolygonMesh RefineDirectly(TableJob& job, bool normals) {
    RefinedUvs uvs = RefineUvs(job);
    far::OneShotOptions options;
    options.maxLevel = job.options.maxLevel;
    options.memoryLimit = job.options.memoryLimit;
    options.progress = job.options.progress;
    options.fullTopologyInLastLevel = normals;
    std::vector<stencils::Point3d> points =
        far::RefineOneShot(*job.refiner, job.mesh.points, options);
    job.mesh = io::PolygonMesh(); // the control mesh is not needed any more
    std::vector<stencils::Point3d> n;
    if (normals) {
        std::vector<stencils::Point3d> du, dv;
        far::EvaluateLimitTangents(*job.refiner, points, {}, du, dv);
        n = far::GetNormals(du, dv);
    }
    return TakeOutput(job, std::move(points), std::move(uvs), std::move(n));
}

ExportedTable ExportTable(far::StencilTableFactory::Result tables, const far::Refiner& refiner,
                          int levels, bool perLevel) {
    ExportedTable out{std::move(tables), {}};
    topology::QuadTopology::EmittedMesh emitted =
        far::internal::RefinerAccess::GetLevel(refiner, levels).GetEmittedMesh();
    if (!emitted.vertices.empty() && !perLevel) {
        out.tables.table = std::make_unique<far::StencilTable>(
            far::SelectStencils(*out.tables.table, emitted.vertices));
        if (out.tables.tableDouble) {
            out.tables.tableDouble = std::make_unique<far::StencilTableDouble>(
                far::SelectStencils(*out.tables.tableDouble, emitted.vertices));
        }
    } else if (!emitted.vertices.empty()) {
        emitted.faceVertices = refiner.GetLevel(levels).GetEmittedFaceVertices();
    }
    out.faces = std::move(emitted.faceVertices);
    return out;
}

std::string FormatHash(std::uint64_t hash) {
    char text[24];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
    return text;
}

std::string GetTableMetadata(const TableJobOptions& o, const stencils::Scheme& scheme,
                             const io::PolygonMesh& mesh, bool perLevel) {
    nlohmann::ordered_json j;
    j["scheme"] = scheme.GetName();
    nlohmann::ordered_json params;
    params["scheme"] = o.scheme.scheme;
    params["arity"] = o.scheme.arity;
    params["points"] = o.scheme.points;
    params["tension"] = o.scheme.tensions;
    params["tension_v"] = o.scheme.tensionsV;
    params["ends"] = o.scheme.ends;
    params["omega"] = o.scheme.omega;
    j["parameters"] = params;
    j["levels"] = o.levels;
    j["layout"] = perLevel ? "per-level" : "factorized";
    j["control_vertices"] = mesh.points.size();
    j["topology_hash"] = FormatHash(io::HashTopology(mesh.topology));
    if (!mesh.uvs.empty() && !mesh.topology.fvarChannels.empty()) {
        j["uv_topology_hash"] = FormatHash(io::HashChannelTopology(mesh.topology.fvarChannels[0]));
    }
    // The file name alone: a shipped table does not carry the directory it was made in.
    j["input"] = std::filesystem::path(o.input).filename().string();
    return j.dump();
}

} // namespace tools
} // namespace isubd
