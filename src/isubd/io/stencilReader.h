// isubd stencil-table reader: one header, C++11 and the standard library only.
//
// Copy this file into a renderer's tree to load the stencil tables that `isubd stencils`
// writes (format: docs/stencil-format.md). Everything is validated before use: the magic,
// version and sizes, both checksums, every count against the bytes actually present (so
// no count can trigger a huge allocation), and every index against its range. Errors are
// reported through the return value and a message; no exceptions are thrown.
//
//   isubd_reader::StencilFile table;
//   std::string error;
//   if (!isubd_reader::ReadStencilFile("table.isst", table, error)) { report(error); }
//   std::vector<float> out(table.numStencils * 3);
//   isubd_reader::ApplyStencils(table, control.data(), 3, out.data());

#ifndef ISUBD_IO_STENCIL_READER_H
#define ISUBD_IO_STENCIL_READER_H

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace isubd_reader {

/// The format version isubd writes; this reader reads versions kOldestVersion to kVersion.
const std::uint32_t kVersion = 2;
const std::uint32_t kOldestVersion = 1;
const std::size_t kHeaderSize = 64;

enum Flags : std::uint32_t {
    kDoubleWeights = 1u << 0,        ///< weights are float64 (else float32)
    kHasFaces = 1u << 1,             ///< the refined faces of the last level follow
    kFactorized = 1u << 2,           ///< every stencil is over the control vertices
    kControlVertexStencils = 1u << 3 ///< the table starts with identity stencils
};

/// The stencils of one refinement level: [begin, end) of the table.
struct LevelRange {
    std::uint32_t level, begin, end;
};

/// One stencil table as the file holds it: the vertex table, or a face-varying channel's
/// (same precision and layout, its own counts).
struct StencilTableData {
    std::uint32_t flags = 0;              ///< the file's flags: precision and layout
    std::uint32_t numControlVertices = 0; ///< control points (a channel's control values)
    std::uint32_t numStencils = 0;
    std::uint64_t numWeights = 0;
    std::vector<LevelRange> levels;   ///< in table order
    std::vector<std::uint32_t> sizes; ///< one per stencil
    std::vector<std::uint32_t> offsets;
    std::vector<std::uint32_t> indices;
    std::vector<float> weightsFloat;   ///< filled when !(flags & kDoubleWeights)
    std::vector<double> weightsDouble; ///< filled when flags & kDoubleWeights

    bool IsDouble() const { return (flags & kDoubleWeights) != 0; }
    double GetWeight(std::uint64_t i) const {
        return IsDouble() ? weightsDouble[i] : static_cast<double>(weightsFloat[i]);
    }
    /// First stencil of the last level (what the faces index from).
    std::uint32_t GetLastLevelBegin() const { return levels.empty() ? 0 : levels.back().begin; }
    /// Stencils of the last level (what the faces index).
    std::uint32_t GetNumLastLevel() const { return numStencils - GetLastLevelBegin(); }
};

/// A face-varying channel (version 2), e.g. texture coordinates: its table over the
/// channel's control values, and the values the refined faces' corners index.
struct FVarChannel : StencilTableData {
    std::string name;                      ///< "uv" for texture coordinates
    std::vector<std::uint32_t> faceValues; ///< with kHasFaces: 4 per face of faceVertices,
                                           ///< over the channel's last level
};

/// A stencil file: the vertex table, its faces and (version 2) face-varying channels.
struct StencilFile : StencilTableData {
    std::uint32_t version = 0;
    std::string metadata;                    ///< JSON: scheme, parameters, levels, topology hash
    std::vector<std::uint32_t> faceVertices; ///< 4 per quad, over the last level's vertices
    std::vector<FVarChannel> channels;       ///< empty in version 1

    /// The channel of that name, or null.
    const FVarChannel* FindChannel(const std::string& name) const {
        for (const FVarChannel& channel : channels) {
            if (channel.name == name) {
                return &channel;
            }
        }
        return nullptr;
    }
};

/// FNV-1a, 64 bits: the payload checksum.
inline std::uint64_t Fnv1a64(const unsigned char* data, std::size_t size) {
    std::uint64_t h = 14695981039346656037ull;
    for (std::size_t i = 0; i < size; ++i) {
        h ^= data[i];
        h *= 1099511628211ull;
    }
    return h;
}

/// FNV-1a, 32 bits: the header checksum.
inline std::uint32_t Fnv1a32(const unsigned char* data, std::size_t size) {
    std::uint32_t h = 2166136261u;
    for (std::size_t i = 0; i < size; ++i) {
        h ^= data[i];
        h *= 16777619u;
    }
    return h;
}

namespace detail {

// Little-endian reads from a bounded buffer; every read is checked.
class Cursor {
public:
    Cursor(const unsigned char* data, std::size_t size)
        : _data(data)
        , _size(size)
        , _pos(0) {}

    bool Has(std::uint64_t bytes) const { return bytes <= _size - _pos; }
    std::size_t Remaining() const { return _size - _pos; }

    bool U32(std::uint32_t& v) {
        if (!Has(4)) {
            return false;
        }
        v = static_cast<std::uint32_t>(_data[_pos]) |
            static_cast<std::uint32_t>(_data[_pos + 1]) << 8 |
            static_cast<std::uint32_t>(_data[_pos + 2]) << 16 |
            static_cast<std::uint32_t>(_data[_pos + 3]) << 24;
        _pos += 4;
        return true;
    }
    bool U64(std::uint64_t& v) {
        std::uint32_t lo = 0, hi = 0;
        if (!Has(8) || !U32(lo) || !U32(hi)) {
            return false;
        }
        v = static_cast<std::uint64_t>(hi) << 32 | lo;
        return true;
    }
    bool F32(float& v) {
        std::uint32_t bits = 0;
        if (!U32(bits)) {
            return false;
        }
        std::memcpy(&v, &bits, 4);
        return true;
    }
    bool F64(double& v) {
        std::uint64_t bits = 0;
        if (!U64(bits)) {
            return false;
        }
        std::memcpy(&v, &bits, 8);
        return true;
    }
    bool Bytes(std::string& s, std::uint32_t n) {
        if (!Has(n)) {
            return false;
        }
        s.assign(reinterpret_cast<const char*>(_data + _pos), n);
        _pos += n;
        return true;
    }

private:
    const unsigned char* _data;
    std::size_t _size;
    std::size_t _pos;
};

inline bool Fail(std::string& error, const std::string& what) {
    error = what;
    return false;
}

// The arrays of one table whose counts `t` holds: level ranges, sizes, offsets, indices and
// weights. Every count is checked against the bytes that remain before anything is sized by
// it; `what` prefixes the messages ("" for the vertex table, "channel 0 ('uv'): ").
inline bool ReadTable(Cursor& in, std::uint32_t numLevels, StencilTableData& t,
                      const std::string& what, std::string& error) {
    const std::uint64_t weightBytes = t.IsDouble() ? 8 : 4;
    const std::uint64_t available = in.Remaining();
    if (numLevels > available / 12 || t.numStencils > available / 8 ||
        t.numWeights > available / (4 + weightBytes)) {
        return Fail(error, what + "counts exceed the file's size (corrupted counts)");
    }
    const std::uint64_t fixed = static_cast<std::uint64_t>(numLevels) * 12 +
                                static_cast<std::uint64_t>(t.numStencils) * 8 +
                                t.numWeights * (4 + weightBytes);
    if (!in.Has(fixed)) {
        return Fail(error, what + "truncated: the arrays are shorter than their counts");
    }
    t.levels.resize(numLevels);
    std::uint32_t previousEnd = 0;
    for (std::uint32_t i = 0; i < numLevels; ++i) {
        LevelRange& r = t.levels[i];
        in.U32(r.level);
        in.U32(r.begin);
        in.U32(r.end);
        if (r.begin != previousEnd || r.end < r.begin || r.end > t.numStencils) {
            return Fail(error,
                        what + "level range " + std::to_string(i) + " is out of order or range");
        }
        previousEnd = r.end;
    }
    if (numLevels > 0 && previousEnd != t.numStencils) {
        return Fail(error, what + "the level ranges do not cover the table");
    }
    t.sizes.resize(t.numStencils);
    t.offsets.resize(t.numStencils);
    for (std::uint32_t& s : t.sizes) {
        in.U32(s);
    }
    std::uint64_t total = 0;
    for (std::uint32_t i = 0; i < t.numStencils; ++i) {
        in.U32(t.offsets[i]);
        if (t.offsets[i] != total) {
            return Fail(error, what + "stencil " + std::to_string(i) + " has a bad offset");
        }
        total += t.sizes[i];
        if (total > t.numWeights) {
            return Fail(error, what + "stencil " + std::to_string(i) + " runs past the weights");
        }
    }
    if (total != t.numWeights) {
        return Fail(error, what + "the stencil sizes do not add up to the weight count");
    }
    const bool cascading = (t.flags & kFactorized) == 0;
    t.indices.resize(static_cast<std::size_t>(t.numWeights));
    for (std::uint32_t s = 0; s < t.numStencils; ++s) {
        // A factorized stencil reads control points; a cascading one reads the buffer of
        // control points and earlier stencils (never itself or later ones).
        const std::uint64_t limit =
            cascading ? std::uint64_t(t.numControlVertices) + s : t.numControlVertices;
        for (std::uint32_t k = 0; k < t.sizes[s]; ++k) {
            std::uint32_t& index = t.indices[t.offsets[s] + k];
            in.U32(index);
            if (index >= limit) {
                return Fail(error, what + "stencil " + std::to_string(s) + ": source index " +
                                       std::to_string(index) + " is out of range");
            }
        }
    }
    if (t.IsDouble()) {
        t.weightsDouble.resize(static_cast<std::size_t>(t.numWeights));
        for (double& w : t.weightsDouble) {
            in.F64(w);
        }
    } else {
        t.weightsFloat.resize(static_cast<std::size_t>(t.numWeights));
        for (float& w : t.weightsFloat) {
            in.F32(w);
        }
    }
    return true;
}

// numFaces x 4 indices into the last level of `t`; the caller has checked that they fit.
// `element` names what they index in the message ("vertex", "value").
inline bool ReadFaces(Cursor& in, std::uint32_t numFaces, const StencilTableData& t,
                      std::vector<std::uint32_t>& faces, const std::string& what,
                      const char* element, std::string& error) {
    const std::uint32_t limit = t.GetNumLastLevel();
    faces.resize(static_cast<std::size_t>(numFaces) * 4);
    for (std::uint32_t& v : faces) {
        in.U32(v);
        if (v >= limit) {
            return Fail(error, what + "a face names " + element + " " + std::to_string(v) +
                                   ", out of range");
        }
    }
    return true;
}

// The smallest channel: a name length, numControlValues, numStencils, numWeights, numLevels.
const std::uint64_t kMinChannelBytes = 4 + 4 + 4 + 8 + 4;

// The channels section of version 2: u32 numChannels, then each channel.
inline bool ReadChannels(Cursor& in, StencilFile& out, std::string& error) {
    std::uint32_t numChannels = 0;
    if (!in.U32(numChannels) || numChannels > in.Remaining() / kMinChannelBytes) {
        return Fail(error, "truncated or corrupted channel count");
    }
    out.channels.resize(numChannels);
    const std::uint32_t numFaces = static_cast<std::uint32_t>(out.faceVertices.size() / 4);
    for (std::uint32_t i = 0; i < numChannels; ++i) {
        FVarChannel& c = out.channels[i];
        std::uint32_t nameSize = 0, numLevels = 0;
        const std::string at = "channel " + std::to_string(i);
        if (!in.U32(nameSize) || !in.Bytes(c.name, nameSize) || !in.U32(c.numControlVertices) ||
            !in.U32(c.numStencils) || !in.U64(c.numWeights) || !in.U32(numLevels)) {
            return Fail(error, at + ": truncated name or counts");
        }
        if (c.name.empty() || out.FindChannel(c.name) != &c) {
            return Fail(error, at + ": no name, or the name of an earlier channel");
        }
        c.flags = out.flags;
        const std::string what = at + " ('" + c.name + "'): ";
        if (!ReadTable(in, numLevels, c, what, error)) {
            return false;
        }
        if ((out.flags & kHasFaces) != 0) {
            if (!in.Has(static_cast<std::uint64_t>(numFaces) * 16)) {
                return Fail(error, what + "truncated face values");
            }
            if (!ReadFaces(in, numFaces, c, c.faceValues, what, "value", error)) {
                return false;
            }
        }
    }
    return true;
}

} // namespace detail

/// Parses a whole file already in memory. Returns false with a one-line reason in `error`.
inline bool ReadStencilMemory(const unsigned char* data, std::size_t size, StencilFile& out,
                              std::string& error) {
    using detail::Fail;
    out = StencilFile();
    if (size < kHeaderSize) {
        return Fail(error, "truncated: " + std::to_string(size) + " bytes, a header needs " +
                               std::to_string(kHeaderSize));
    }
    if (std::memcmp(data, "ISUBDST", 8) != 0) {
        return Fail(error, "not an isubd stencil file (bad magic)");
    }
    detail::Cursor header(data + 8, kHeaderSize - 8);
    std::uint32_t endian = 0, headerSize = 0, numLevels = 0, headerSum = 0;
    std::uint64_t payloadSize = 0, payloadSum = 0;
    header.U32(out.version);
    header.U32(endian);
    header.U32(out.flags);
    header.U32(headerSize);
    header.U64(payloadSize);
    header.U64(payloadSum);
    header.U32(out.numControlVertices);
    header.U32(out.numStencils);
    header.U64(out.numWeights);
    header.U32(numLevels);
    header.U32(headerSum);
    if (endian != 0x01020304u) {
        return Fail(error, "bad byte-order mark (the file is little-endian by definition)");
    }
    if (headerSum != Fnv1a32(data, kHeaderSize - 4)) {
        return Fail(error, "header checksum mismatch (corrupted header)");
    }
    if (out.version < kOldestVersion || out.version > kVersion) {
        return Fail(error, "format version " + std::to_string(out.version) +
                               " is not supported (this reader reads versions " +
                               std::to_string(kOldestVersion) + " to " + std::to_string(kVersion) +
                               ")");
    }
    if (headerSize != kHeaderSize || (out.flags & ~0xFu) != 0) {
        return Fail(error, "unknown header size or flags");
    }
    if (payloadSize != size - kHeaderSize) {
        return Fail(error, size - kHeaderSize < payloadSize
                               ? "truncated: the payload is shorter than the header says"
                               : "trailing bytes after the payload");
    }
    const unsigned char* payload = data + kHeaderSize;
    if (payloadSum != Fnv1a64(payload, static_cast<std::size_t>(payloadSize))) {
        return Fail(error, "payload checksum mismatch (corrupted data)");
    }
    detail::Cursor in(payload, static_cast<std::size_t>(payloadSize));
    std::uint32_t metadataSize = 0;
    if (!in.U32(metadataSize) || !in.Bytes(out.metadata, metadataSize)) {
        return Fail(error, "truncated metadata");
    }
    if (!detail::ReadTable(in, numLevels, out, "", error)) {
        return false;
    }
    if (out.flags & kHasFaces) {
        std::uint32_t numFaces = 0;
        if (!in.U32(numFaces) || numFaces > in.Remaining() / 16) {
            return Fail(error, "truncated or corrupted face list");
        }
        if (!detail::ReadFaces(in, numFaces, out, out.faceVertices, "", "vertex", error)) {
            return false;
        }
    }
    if (out.version >= 2 && !detail::ReadChannels(in, out, error)) {
        return false;
    }
    if (in.Remaining() != 0) {
        return Fail(error, "unexpected bytes after the last section");
    }
    return true;
}

/// Reads and validates a file. Returns false with a one-line reason in `error`.
inline bool ReadStencilFile(const char* path, StencilFile& out, std::string& error) {
    std::FILE* f = std::fopen(path, "rb");
    if (!f) {
        error = std::string(path) + ": cannot open file";
        return false;
    }
    std::vector<unsigned char> bytes;
    unsigned char chunk[65536];
    std::size_t n;
    while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0) {
        bytes.insert(bytes.end(), chunk, chunk + n);
    }
    const bool readError = std::ferror(f) != 0;
    std::fclose(f);
    if (readError) {
        error = std::string(path) + ": read error";
        return false;
    }
    if (!ReadStencilMemory(bytes.empty() ? nullptr : bytes.data(), bytes.size(), out, error)) {
        error = std::string(path) + ": " + error;
        return false;
    }
    return true;
}

/// The plain evaluation loop: out[s] = sum_k w_k * buffer[index_k], `dim` floats per vertex.
/// `control` holds numControlVertices * dim floats; `out` numStencils * dim. A cascading
/// table reads earlier stencils from `out` (its indices past the control vertices). For the
/// vertex table (a StencilFile) or a channel's (its control values in `control`).
inline void ApplyStencils(const StencilTableData& t, const float* control, int dim, float* out) {
    for (std::uint32_t s = 0; s < t.numStencils; ++s) {
        float* dst = out + static_cast<std::size_t>(s) * dim;
        for (int c = 0; c < dim; ++c) {
            dst[c] = 0;
        }
        for (std::uint32_t k = 0; k < t.sizes[s]; ++k) {
            const std::uint64_t i = t.offsets[s] + k;
            const std::uint32_t index = t.indices[i];
            const float* src =
                index < t.numControlVertices
                    ? control + static_cast<std::size_t>(index) * dim
                    : out + static_cast<std::size_t>(index - t.numControlVertices) * dim;
            const float w = static_cast<float>(t.GetWeight(i));
            for (int c = 0; c < dim; ++c) {
                dst[c] += w * src[c];
            }
        }
    }
}

} // namespace isubd_reader

#endif // ISUBD_IO_STENCIL_READER_H
