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

/// Format version this reader understands.
const std::uint32_t kVersion = 1;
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

/// A stencil table as the file holds it.
struct StencilFile {
    std::uint32_t version = 0;
    std::uint32_t flags = 0;
    std::uint32_t numControlVertices = 0;
    std::uint32_t numStencils = 0;
    std::uint64_t numWeights = 0;
    std::string metadata;             ///< JSON: scheme, parameters, levels, topology hash
    std::vector<LevelRange> levels;   ///< in table order
    std::vector<std::uint32_t> sizes; ///< one per stencil
    std::vector<std::uint32_t> offsets;
    std::vector<std::uint32_t> indices;
    std::vector<float> weightsFloat;         ///< filled when !(flags & kDoubleWeights)
    std::vector<double> weightsDouble;       ///< filled when flags & kDoubleWeights
    std::vector<std::uint32_t> faceVertices; ///< 4 per quad, over the last level's vertices

    bool IsDouble() const { return (flags & kDoubleWeights) != 0; }
    double GetWeight(std::uint64_t i) const {
        return IsDouble() ? weightsDouble[i] : static_cast<double>(weightsFloat[i]);
    }
    /// First stencil of the last level (what faceVertices index from).
    std::uint32_t GetLastLevelBegin() const { return levels.empty() ? 0 : levels.back().begin; }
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
    if (out.version != kVersion) {
        return Fail(error, "format version " + std::to_string(out.version) +
                               " is not supported (this reader reads version " +
                               std::to_string(kVersion) + ")");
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
    // Every count must fit in the bytes present before anything is allocated.
    const std::uint64_t weightBytes = out.IsDouble() ? 8 : 4;
    const std::uint64_t available = payloadSize;
    if (numLevels > available / 12 || out.numStencils > available / 8 ||
        out.numWeights > available / (4 + weightBytes)) {
        return Fail(error, "counts exceed the file's size (corrupted counts)");
    }
    detail::Cursor in(payload, static_cast<std::size_t>(payloadSize));
    std::uint32_t metadataSize = 0;
    if (!in.U32(metadataSize) || !in.Bytes(out.metadata, metadataSize)) {
        return Fail(error, "truncated metadata");
    }
    const std::uint64_t fixed = static_cast<std::uint64_t>(numLevels) * 12 +
                                static_cast<std::uint64_t>(out.numStencils) * 8 +
                                out.numWeights * (4 + weightBytes);
    if (!in.Has(fixed)) {
        return Fail(error, "truncated: the arrays are shorter than their counts");
    }
    out.levels.resize(numLevels);
    std::uint32_t previousEnd = 0;
    for (std::uint32_t i = 0; i < numLevels; ++i) {
        LevelRange& r = out.levels[i];
        in.U32(r.level);
        in.U32(r.begin);
        in.U32(r.end);
        if (r.begin != previousEnd || r.end < r.begin || r.end > out.numStencils) {
            return Fail(error, "level range " + std::to_string(i) + " is out of order or range");
        }
        previousEnd = r.end;
    }
    if (numLevels > 0 && previousEnd != out.numStencils) {
        return Fail(error, "the level ranges do not cover the table");
    }
    out.sizes.resize(out.numStencils);
    out.offsets.resize(out.numStencils);
    for (std::uint32_t& s : out.sizes) {
        in.U32(s);
    }
    std::uint64_t total = 0;
    for (std::uint32_t i = 0; i < out.numStencils; ++i) {
        in.U32(out.offsets[i]);
        if (out.offsets[i] != total) {
            return Fail(error, "stencil " + std::to_string(i) + " has a bad offset");
        }
        total += out.sizes[i];
        if (total > out.numWeights) {
            return Fail(error, "stencil " + std::to_string(i) + " runs past the weights");
        }
    }
    if (total != out.numWeights) {
        return Fail(error, "the stencil sizes do not add up to the weight count");
    }
    const bool cascading = (out.flags & kFactorized) == 0;
    out.indices.resize(static_cast<std::size_t>(out.numWeights));
    for (std::uint32_t s = 0; s < out.numStencils; ++s) {
        // A factorized stencil reads control vertices; a cascading one reads the buffer
        // of control vertices and earlier stencils (never itself or later ones).
        const std::uint64_t limit =
            cascading ? std::uint64_t(out.numControlVertices) + s : out.numControlVertices;
        for (std::uint32_t k = 0; k < out.sizes[s]; ++k) {
            std::uint32_t& index = out.indices[out.offsets[s] + k];
            in.U32(index);
            if (index >= limit) {
                return Fail(error, "stencil " + std::to_string(s) + ": source index " +
                                       std::to_string(index) + " is out of range");
            }
        }
    }
    if (out.IsDouble()) {
        out.weightsDouble.resize(static_cast<std::size_t>(out.numWeights));
        for (double& w : out.weightsDouble) {
            in.F64(w);
        }
    } else {
        out.weightsFloat.resize(static_cast<std::size_t>(out.numWeights));
        for (float& w : out.weightsFloat) {
            in.F32(w);
        }
    }
    if (out.flags & kHasFaces) {
        std::uint32_t numFaces = 0;
        if (!in.U32(numFaces) || numFaces > in.Remaining() / 16) {
            return Fail(error, "truncated or corrupted face list");
        }
        const std::uint32_t numVertices =
            numLevels > 0 ? out.levels.back().end - out.levels.back().begin : out.numStencils;
        out.faceVertices.resize(static_cast<std::size_t>(numFaces) * 4);
        for (std::uint32_t& v : out.faceVertices) {
            in.U32(v);
            if (v >= numVertices) {
                return Fail(error, "a face names vertex " + std::to_string(v) + ", out of range");
            }
        }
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
/// table reads earlier stencils from `out` (its indices past the control vertices).
inline void ApplyStencils(const StencilFile& t, const float* control, int dim, float* out) {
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
