#ifndef ISUBD_TOOLS_REFINE_JOB_H
#define ISUBD_TOOLS_REFINE_JOB_H

// What `isubd refine` and the Python package's isubd.refine() share: a prepared job refined
// directly into its last level's mesh, and a table exported with the faces over its last
// level, as `isubd stencils` writes it.

#include "isubd/far/stencilTableFactory.h"
#include "isubd/tools/tableJob.h"

#include <array>
#include <string>
#include <vector>

namespace isubd {
namespace tools {

/// Texture coordinates refined on their own topology by the job's scheme, directly: values
/// and the faces' corners over them. Empty when the mesh has none.
struct RefinedUvs {
    std::vector<std::array<double, 2>> values;
    std::vector<int> faceValues;
};
RefinedUvs RefineUvs(const TableJob& job);

/// The last level's faces (holes left out) beside its positions (copies that non-manifold
/// input needed written once); the job's refiner is released first, so that its topology
/// and the output are not held at once for long. Points and normals are of every vertex of
/// the level, or with `emittedOnly` already of the emitted ones (a limit table's stencils).
io::PolygonMesh TakeOutput(TableJob& job, std::vector<stencils::Point3d> points, RefinedUvs uvs,
                           std::vector<stencils::Point3d> normals = {}, bool emittedOnly = false);

/// One shot: the rules level by level on the positions (double), two levels at a time, with
/// the limit normals if asked; the job's mesh and refiner are released.
io::PolygonMesh RefineDirectly(TableJob& job, bool normals);

/// A table as a stencil file holds it with the faces over its last level: a factorized
/// table keeps the vertices (values) the mesh emits, each once; a per-level one every vertex
/// of every level (levels cascade), its faces over the last level's.
struct ExportedTable {
    far::StencilTableFactory::Result tables;
    std::vector<int> faces;
};
ExportedTable ExportTable(far::StencilTableFactory::Result tables, const far::Refiner& refiner,
                          int levels, bool perLevel);

/// A topology hash as stencil files print it: 16 lower-case hex digits.
std::string FormatHash(std::uint64_t hash);

/// The metadata JSON of a stencil file (docs/stencil-format.md): scheme, parameters, levels,
/// layout, control vertex count, topology hash (and the uv channel's, when the mesh has
/// texture coordinates), the input's file name.
std::string GetTableMetadata(const TableJobOptions& o, const stencils::Scheme& scheme,
                             const io::PolygonMesh& mesh, bool perLevel);

} // namespace tools
} // namespace isubd

#endif // ISUBD_TOOLS_REFINE_JOB_H
