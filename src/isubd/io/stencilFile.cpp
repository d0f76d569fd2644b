#include "isubd/io/stencilFile.h"

#include "isubd/io/atomicFile.h"

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <iomanip>
#include <limits>
#include <stdexcept>

namespace isubd {
namespace io {

namespace {

class ByteWriter {
public:
    void U32(std::uint32_t v) {
        for (int i = 0; i < 4; ++i) {
            bytes.push_back(static_cast<unsigned char>(v >> (8 * i)));
        }
    }
    void U64(std::uint64_t v) {
        U32(static_cast<std::uint32_t>(v));
        U32(static_cast<std::uint32_t>(v >> 32));
    }
    void Weight(float w) {
        std::uint32_t bits;
        std::memcpy(&bits, &w, 4);
        U32(bits);
    }
    void Weight(double w) {
        std::uint64_t bits;
        std::memcpy(&bits, &w, 8);
        U64(bits);
    }
    std::vector<unsigned char> bytes;
};

std::uint32_t Checked32(std::size_t value, const char* what) {
    if (value > std::numeric_limits<std::uint32_t>::max()) {
        throw std::runtime_error(std::string(what) + " does not fit the format's 32 bits");
    }
    return static_cast<std::uint32_t>(value);
}

// Source index as the file defines it: below numControl a control vertex, else the
// stencil (index - numControl). isubd's cascading tables with control-vertex stencils
// index the buffer where stencil i is vertex i: shift those past the control vertices.
template <class REAL>
std::uint32_t FileIndex(const far::StencilTableReal<REAL>& t, int index) {
    const far::StencilLayout& l = t.GetLayout();
    const int numControl = t.GetNumControlVertices();
    if (!l.factorized && l.controlVertexStencils && index >= numControl) {
        return static_cast<std::uint32_t>(index + numControl);
    }
    return static_cast<std::uint32_t>(index);
}

std::uint32_t Flags(const far::StencilLayout& l, bool isDouble, bool hasFaces) {
    return (isDouble ? isubd_reader::kDoubleWeights : 0u) |
           (hasFaces ? isubd_reader::kHasFaces : 0u) |
           (l.factorized ? isubd_reader::kFactorized : 0u) |
           (l.controlVertexStencils ? isubd_reader::kControlVertexStencils : 0u);
}

// The level ranges of a table: control-vertex stencils first (level 0 if present), then
// its levels.
std::vector<isubd_reader::LevelRange> Ranges(const far::StencilLayout& l, int numStencils) {
    std::vector<isubd_reader::LevelRange> ranges;
    if (l.levelBegin.empty()) {
        ranges.push_back(
            {static_cast<std::uint32_t>(l.lastLevel), 0u, static_cast<std::uint32_t>(numStencils)});
        return ranges;
    }
    if (l.levelBegin.front() > 0) {
        ranges.push_back({0u, 0u, static_cast<std::uint32_t>(l.levelBegin.front())});
    }
    for (std::size_t i = 0; i + 1 < l.levelBegin.size(); ++i) {
        const int level = l.firstLevel == l.lastLevel ? l.lastLevel : l.firstLevel + int(i);
        ranges.push_back({static_cast<std::uint32_t>(level),
                          static_cast<std::uint32_t>(l.levelBegin[i]),
                          static_cast<std::uint32_t>(l.levelBegin[i + 1])});
    }
    return ranges;
}

// Never a non-finite weight in a file: refused, naming the first stencil, before writing.
template <class REAL>
void CheckFinite(const std::string& path, const far::StencilTableReal<REAL>& t) {
    const std::vector<REAL>& weights = t.GetWeights();
    const std::vector<int>& offsets = t.GetOffsets();
    const std::vector<int>& sizes = t.GetSizes();
    for (int s = 0; s < t.GetNumStencils(); ++s) {
        for (int k = offsets[s]; k < offsets[s] + sizes[s]; ++k) {
            if (!std::isfinite(weights[k])) {
                throw std::runtime_error(path + ": not written: stencil " + std::to_string(s) +
                                         " has a weight that is not finite");
            }
        }
    }
}

// A channel's table must share the vertex table's layout (the file's flags describe both),
// and carry values for the faces exactly when the file has faces.
template <class REAL>
void CheckChannels(const far::StencilTableReal<REAL>& t, const StencilFileContents& contents,
                   const std::vector<StencilFileChannel<REAL>>& channels) {
    for (const StencilFileChannel<REAL>& c : channels) {
        const far::StencilLayout &a = t.GetLayout(), &b = c.table->GetLayout();
        const bool plainName =
            !c.name.empty() &&
            c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                     "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") == std::string::npos;
        if (!plainName || a.factorized != b.factorized ||
            a.controlVertexStencils != b.controlVertexStencils) {
            throw std::invalid_argument(
                "channel '" + c.name +
                "': not a name of letters, digits, '_' and '-', or not the vertex table's layout");
        }
        const bool faces = contents.lastLevelFaces != nullptr;
        if (faces != (c.faceValues != nullptr) ||
            (faces && c.faceValues->size() != contents.lastLevelFaces->size())) {
            throw std::invalid_argument("channel '" + c.name +
                                        "': its faces are not the vertex table's");
        }
    }
}

// Sections 2 to 6 of a table (docs/stencil-format.md): level ranges, sizes, offsets,
// indices, weights.
template <class REAL>
void PutArrays(ByteWriter& out, const far::StencilTableReal<REAL>& t,
               const std::vector<isubd_reader::LevelRange>& ranges) {
    for (const auto& r : ranges) {
        out.U32(r.level);
        out.U32(r.begin);
        out.U32(r.end);
    }
    for (int s = 0; s < t.GetNumStencils(); ++s) {
        out.U32(static_cast<std::uint32_t>(t.GetSizes()[s]));
    }
    for (int s = 0; s < t.GetNumStencils(); ++s) {
        out.U32(static_cast<std::uint32_t>(t.GetOffsets()[s]));
    }
    for (std::size_t i = 0; i < t.GetNumWeights(); ++i) {
        out.U32(FileIndex(t, t.GetControlIndices()[i]));
    }
    for (std::size_t i = 0; i < t.GetNumWeights(); ++i) {
        out.Weight(t.GetWeights()[i]);
    }
}

void PutIndices(ByteWriter& out, const std::vector<int>& indices) {
    for (int v : indices) {
        out.U32(static_cast<std::uint32_t>(v));
    }
}

// Section 8, the channels (version 2): a count, then each channel.
template <class REAL>
void PutChannels(ByteWriter& out, const std::vector<StencilFileChannel<REAL>>& channels) {
    out.U32(Checked32(channels.size(), "the channel count"));
    for (const StencilFileChannel<REAL>& c : channels) {
        const far::StencilTableReal<REAL>& t = *c.table;
        const auto ranges = Ranges(t.GetLayout(), t.GetNumStencils());
        out.U32(Checked32(c.name.size(), "a channel name"));
        out.bytes.insert(out.bytes.end(), c.name.begin(), c.name.end());
        out.U32(static_cast<std::uint32_t>(t.GetNumControlVertices()));
        out.U32(static_cast<std::uint32_t>(t.GetNumStencils()));
        out.U64(t.GetNumWeights());
        out.U32(static_cast<std::uint32_t>(ranges.size()));
        PutArrays(out, t, ranges);
        if (c.faceValues) {
            PutIndices(out, *c.faceValues);
        }
    }
}

} // namespace

template <class REAL>
void WriteStencilFile(const std::string& path, const far::StencilTableReal<REAL>& t,
                      const StencilFileContents& contents,
                      const std::vector<StencilFileChannel<REAL>>& channels) {
    CheckChannels(t, contents, channels);
    CheckFinite(path, t);
    for (const StencilFileChannel<REAL>& c : channels) {
        CheckFinite(path, *c.table);
    }
    const bool isDouble = sizeof(REAL) == 8;
    const far::StencilLayout& layout = t.GetLayout();
    const int numStencils = t.GetNumStencils();
    const std::vector<isubd_reader::LevelRange> ranges = Ranges(layout, numStencils);

    ByteWriter payload;
    payload.U32(Checked32(contents.metadataJson.size(), "the metadata"));
    payload.bytes.insert(payload.bytes.end(), contents.metadataJson.begin(),
                         contents.metadataJson.end());
    PutArrays(payload, t, ranges);
    if (contents.lastLevelFaces) {
        payload.U32(Checked32(contents.lastLevelFaces->size() / 4, "the face count"));
        PutIndices(payload, *contents.lastLevelFaces);
    }
    PutChannels(payload, channels);

    ByteWriter header;
    header.bytes.insert(header.bytes.end(), {'I', 'S', 'U', 'B', 'D', 'S', 'T', '\0'});
    header.U32(isubd_reader::kVersion);
    header.U32(0x01020304u);
    header.U32(Flags(layout, isDouble, contents.lastLevelFaces != nullptr));
    header.U32(static_cast<std::uint32_t>(isubd_reader::kHeaderSize));
    header.U64(payload.bytes.size());
    header.U64(isubd_reader::Fnv1a64(payload.bytes.data(), payload.bytes.size()));
    header.U32(static_cast<std::uint32_t>(t.GetNumControlVertices()));
    header.U32(static_cast<std::uint32_t>(numStencils));
    header.U64(t.GetNumWeights());
    header.U32(static_cast<std::uint32_t>(ranges.size()));
    header.U32(isubd_reader::Fnv1a32(header.bytes.data(), header.bytes.size()));

    WriteFileAtomically(
        path,
        [&](std::ostream& out) {
            out.write(reinterpret_cast<const char*>(header.bytes.data()),
                      static_cast<std::streamsize>(header.bytes.size()));
            out.write(reinterpret_cast<const char*>(payload.bytes.data()),
                      static_cast<std::streamsize>(payload.bytes.size()));
        },
        true);
}

namespace {

// "levels" and "stencils" of a table, as JSON members; `indent` before each member.
template <class REAL>
void PutJsonTable(std::ostream& out, const far::StencilTableReal<REAL>& t,
                  const std::string& indent) {
    out << indent << "\"levels\": [";
    const auto ranges = Ranges(t.GetLayout(), t.GetNumStencils());
    for (std::size_t i = 0; i < ranges.size(); ++i) {
        out << (i ? ", " : "") << "{\"level\": " << ranges[i].level
            << ", \"begin\": " << ranges[i].begin << ", \"end\": " << ranges[i].end << "}";
    }
    out << "],\n" << indent << "\"stencils\": [";
    for (int s = 0; s < t.GetNumStencils(); ++s) {
        out << (s ? ",\n  " : "\n  ") << indent << "{\"sources\": [";
        const int offset = t.GetOffsets()[s];
        for (int k = 0; k < t.GetSizes()[s]; ++k) {
            out << (k ? ", " : "") << FileIndex(t, t.GetControlIndices()[offset + k]);
        }
        out << "], \"weights\": [";
        for (int k = 0; k < t.GetSizes()[s]; ++k) {
            out << (k ? ", " : "") << t.GetWeights()[offset + k];
        }
        out << "]}";
    }
    out << "\n" << indent << "]";
}

// ",\n<indent>"<name>": [[a, b, c, d], ...]" of quads.
void PutJsonFaces(std::ostream& out, const char* name, const std::vector<int>& f,
                  const std::string& indent) {
    out << ",\n" << indent << "\"" << name << "\": [";
    for (std::size_t i = 0; i < f.size(); i += 4) {
        out << (i ? ", " : "") << "[" << f[i] << ", " << f[i + 1] << ", " << f[i + 2] << ", "
            << f[i + 3] << "]";
    }
    out << "]";
}

} // namespace

template <class REAL>
void WriteStencilJson(const std::string& path, const far::StencilTableReal<REAL>& t,
                      const StencilFileContents& contents,
                      const std::vector<StencilFileChannel<REAL>>& channels) {
    CheckChannels(t, contents, channels);
    CheckFinite(path, t);
    for (const StencilFileChannel<REAL>& c : channels) {
        CheckFinite(path, *c.table);
    }
    const far::StencilLayout& layout = t.GetLayout();
    WriteFileAtomically(path, [&](std::ostream& out) {
        out << std::setprecision(std::numeric_limits<REAL>::max_digits10);
        out << "{\n  \"format\": \"isubd-stencils\",\n  \"version\": " << isubd_reader::kVersion
            << ",\n  \"metadata\": " << contents.metadataJson << ",\n  \"precision\": \""
            << (sizeof(REAL) == 8 ? "double" : "float")
            << "\",\n  \"factorized\": " << (layout.factorized ? "true" : "false")
            << ",\n  \"control_vertex_stencils\": "
            << (layout.controlVertexStencils ? "true" : "false")
            << ",\n  \"num_control_vertices\": " << t.GetNumControlVertices() << ",\n";
        PutJsonTable(out, t, "  ");
        if (contents.lastLevelFaces) {
            PutJsonFaces(out, "faces", *contents.lastLevelFaces, "  ");
        }
        out << ",\n  \"channels\": [";
        for (std::size_t i = 0; i < channels.size(); ++i) {
            const StencilFileChannel<REAL>& c = channels[i];
            // CheckChannels: no character in the name that JSON would need escaped.
            out << (i ? ", " : "") << "{\n    \"name\": \"" << c.name
                << "\",\n    \"num_control_values\": " << c.table->GetNumControlVertices() << ",\n";
            PutJsonTable(out, *c.table, "    ");
            if (c.faceValues) {
                PutJsonFaces(out, "face_values", *c.faceValues, "    ");
            }
            out << "\n  }";
        }
        out << "]\n}\n";
    });
}

template void WriteStencilFile<float>(const std::string&, const far::StencilTableReal<float>&,
                                      const StencilFileContents&,
                                      const std::vector<StencilFileChannel<float>>&);
template void WriteStencilFile<double>(const std::string&, const far::StencilTableReal<double>&,
                                       const StencilFileContents&,
                                       const std::vector<StencilFileChannel<double>>&);
template void WriteStencilJson<float>(const std::string&, const far::StencilTableReal<float>&,
                                      const StencilFileContents&,
                                      const std::vector<StencilFileChannel<float>>&);
template void WriteStencilJson<double>(const std::string&, const far::StencilTableReal<double>&,
                                       const StencilFileContents&,
                                       const std::vector<StencilFileChannel<double>>&);

LoadedTables ToStencilTables(const isubd_reader::StencilTableData& f) {
    far::StencilLayout layout;
    layout.numControlVertices = static_cast<int>(f.numControlVertices);
    layout.factorized = (f.flags & isubd_reader::kFactorized) != 0;
    layout.controlVertexStencils = (f.flags & isubd_reader::kControlVertexStencils) != 0;
    std::size_t first = 0;
    if (layout.controlVertexStencils && !f.levels.empty() && f.levels.front().level == 0 &&
        f.levels.size() > 1) {
        first = 1; // the identity stencils are not a level
    }
    for (std::size_t i = first; i < f.levels.size(); ++i) {
        layout.levelBegin.push_back(static_cast<int>(f.levels[i].begin));
    }
    layout.levelBegin.push_back(static_cast<int>(f.numStencils));
    if (f.levels.size() > first) {
        layout.firstLevel = static_cast<int>(f.levels[first].level);
        layout.lastLevel = static_cast<int>(f.levels.back().level);
    }
    std::vector<int> sizes(f.sizes.begin(), f.sizes.end());
    std::vector<int> offsets(f.offsets.begin(), f.offsets.end());
    std::vector<int> sources(f.indices.size());
    const int numControl = static_cast<int>(f.numControlVertices);
    for (std::size_t i = 0; i < sources.size(); ++i) {
        int index = static_cast<int>(f.indices[i]);
        if (!layout.factorized && layout.controlVertexStencils && index >= 2 * numControl) {
            index -= numControl; // back to isubd's buffer numbering
        }
        sources[i] = index;
    }
    LoadedTables loaded;
    if (f.IsDouble()) {
        std::vector<float> rounded(f.weightsDouble.begin(), f.weightsDouble.end());
        loaded.tableDouble = std::make_unique<far::StencilTableDouble>(
            numControl, sizes, offsets, sources, f.weightsDouble, layout);
        loaded.table = std::make_unique<far::StencilTable>(numControl, sizes, offsets, sources,
                                                           std::move(rounded), layout);
    } else {
        loaded.table = std::make_unique<far::StencilTable>(numControl, sizes, offsets, sources,
                                                           f.weightsFloat, layout);
    }
    return loaded;
}

namespace {

// FNV-1a 64 of u32 little-endian numbers: the counts given, then every element of each list.
std::uint64_t HashU32s(std::initializer_list<std::size_t> counts,
                       std::initializer_list<const std::vector<int>*> lists) {
    ByteWriter b;
    for (std::size_t c : counts) {
        b.U32(static_cast<std::uint32_t>(c));
    }
    for (const std::vector<int>* list : lists) {
        for (int v : *list) {
            b.U32(static_cast<std::uint32_t>(v));
        }
    }
    return isubd_reader::Fnv1a64(b.bytes.data(), b.bytes.size());
}

} // namespace

std::uint64_t HashTopology(const topology::MeshTopology& mesh) {
    return HashU32s({std::size_t(mesh.numVertices), mesh.faceSizes.size()},
                    {&mesh.faceSizes, &mesh.faceVertices});
}

std::uint64_t HashChannelTopology(const topology::FVarChannel& channel) {
    return HashU32s({std::size_t(channel.numValues), channel.valueIndices.size()},
                    {&channel.valueIndices});
}

} // namespace io
} // namespace isubd
