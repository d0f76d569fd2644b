#ifndef ISUBD_IO_STENCIL_FILE_H
#define ISUBD_IO_STENCIL_FILE_H

#include "isubd/far/stencilTable.h"
#include "isubd/io/stencilReader.h"
#include "isubd/topology/meshTopology.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace isubd {
namespace io {

/// What goes into a stencil file besides the table (docs/stencil-format.md).
struct StencilFileContents {
    std::string metadataJson = "{}";                  ///< scheme, parameters, levels, topology hash
    const std::vector<int>* lastLevelFaces = nullptr; ///< quads over the last level, optional
};

/// A face-varying channel of a stencil file (version 2): its table, of the vertex table's
/// precision and layout, over the channel's control values, and (when the file has faces)
/// the values of the refined faces' corners, in the order of the vertex faces.
template <class REAL>
struct StencilFileChannel {
    std::string name; ///< "uv" for texture coordinates
    const far::StencilTableReal<REAL>* table = nullptr;
    const std::vector<int>* faceValues = nullptr; ///< 4 per face, over its last level
};

/// Writes a table and its face-varying channels in isubd's binary stencil format, version
/// 2 (docs/stencil-format.md), through a temporary file. Throws std::runtime_error naming
/// the path on failure, and the first stencil whose weight is not finite (nothing is
/// written then); std::invalid_argument if a channel's layout or faces do not match the
/// vertex table's.
template <class REAL>
void WriteStencilFile(const std::string& path, const far::StencilTableReal<REAL>& table,
                      const StencilFileContents& contents,
                      const std::vector<StencilFileChannel<REAL>>& channels = {});

/// The same content as JSON, for inspection (not meant to be read back by renderers).
template <class REAL>
void WriteStencilJson(const std::string& path, const far::StencilTableReal<REAL>& table,
                      const StencilFileContents& contents,
                      const std::vector<StencilFileChannel<REAL>>& channels = {});

/// Rebuilds isubd tables from a file read by the dependency-free reader: the float table
/// always (weights rounded if the file holds doubles), the double one when the file holds
/// doubles. The layout (levels, factorized or cascading, control-vertex stencils) is
/// restored exactly.
struct LoadedTables {
    std::unique_ptr<far::StencilTable> table;
    std::unique_ptr<far::StencilTableDouble> tableDouble;
};
/// A channel's table (isubd_reader::FVarChannel) is rebuilt the same way.
LoadedTables ToStencilTables(const isubd_reader::StencilTableData& file);

/// FNV-1a 64 of the mesh's topology (vertex count, face sizes and indices): ties a table to
/// the input it was built for.
std::uint64_t HashTopology(const topology::MeshTopology& mesh);
/// FNV-1a 64 of a face-varying channel's topology (value count, index count, indices): ties
/// a table's channel to the value indexing it was built for (metadata `uv_topology_hash`).
std::uint64_t HashChannelTopology(const topology::FVarChannel& channel);

} // namespace io
} // namespace isubd

#endif // ISUBD_IO_STENCIL_FILE_H
