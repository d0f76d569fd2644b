#include "isubd/io/meshIO.h"

#include "isubd/io/atomicFile.h"
#include "isubd/io/objReader.h"
#include "isubd/io/offCheck.h"
#include "isubd/io/plyCheck.h"
#include "isubd/io/shapes.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/reader/OFFReader.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <omp.h>
#include <unistd.h>

namespace isubd {
namespace io {

namespace {

using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

std::string Extension(const std::string& path) {
    const std::size_t dot = path.rfind('.');
    const std::size_t slash = path.rfind('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
        return "";
    }
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) {
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return ext;
}

// OpenMesh's readers and writers are process-wide singletons that keep the state of the
// file being read in mutable members (OFFReader, PLYReader: options_, element counts), so
// two threads reading at once would corrupt each other: every OpenMesh call holds this
// lock. OpenMesh also reports problems on its own (global) streams; isubd reports them
// itself, in one line, so they are silenced, once, under the same lock.
std::unique_lock<std::mutex> LockOpenMesh() {
    static std::mutex mutex;
    std::unique_lock<std::mutex> lock(mutex);
    static const bool silenced = [] {
        omerr().disable();
        omlog().disable();
        omout().disable();
        return true;
    }();
    (void)silenced;
    return lock;
}

// OpenMesh's OFF reader reads a stream as its keyword line says ([ST][C][N]OFF) only after
// can_u_read() has parsed that line into the reader's state, which reading a stream never
// does: it would read every OFF stream as the last file it checked (in isubd, plain OFF:
// texture coordinates dropped and COFF face colours taken for the next face). The public
// can_u_read() takes a file name only, so the keyword line goes into a temporary .off file.
void PrepareOffReader(std::istream& in, const std::string& name) {
    const std::streampos start = in.tellg();
    std::string keyword;
    std::getline(in, keyword);
    in.clear();
    in.seekg(start);
    const char* dir = std::getenv("TMPDIR");
    std::string path = std::string(dir && *dir ? dir : "/tmp") + "/isubd-off-XXXXXX.off";
    const int fd = mkstemps(path.data(), 4);
    keyword += "\n";
    const bool written = fd >= 0 && write(fd, keyword.data(), keyword.size()) ==
                                        static_cast<ssize_t>(keyword.size());
    if (fd >= 0) {
        close(fd);
    }
    const bool prepared = written && OpenMesh::IO::OFFReader().can_u_read(path);
    if (fd >= 0) {
        std::remove(path.c_str());
    }
    if (!prepared) {
        throw std::runtime_error(name + ": cannot prepare OpenMesh's OFF reader (a temporary "
                                        "file in $TMPDIR or /tmp is needed)");
    }
}

// Per-vertex texture coordinates (PLY `u v` or `s t`, OFF `ST`), if the file has them: the
// values of a face-varying channel with the vertices' own topology.
void TakeVertexTexcoords(const OmMesh& om, const std::string& path, PolygonMesh& mesh) {
    for (const auto& v : om.vertices()) {
        const OmMesh::TexCoord2D& t = om.texcoord2D(v);
        if (!std::isfinite(t[0]) || !std::isfinite(t[1])) {
            throw std::runtime_error(path + ": vertex " + std::to_string(v.idx()) +
                                     " has a texture coordinate that is not finite");
        }
        mesh.uvs.push_back({{t[0], t[1]}});
    }
    topology::FVarChannel uv;
    uv.numValues = static_cast<int>(mesh.uvs.size());
    uv.valueIndices = mesh.topology.faceVertices;
    mesh.topology.fvarChannels.push_back(std::move(uv));
}

PolygonMesh ReadWithOpenMesh(std::istream& in, const std::string& format, const std::string& path) {
    // OpenMesh trusts the counts in a file: PLY and OFF files are checked against what it
    // will read first.
    if (format == "ply") {
        internal::CheckPlyFile(in, path);
    } else if (format == "off") {
        internal::CheckOffFile(in, path);
    }
    OmMesh om;
    om.request_vertex_texcoords2D();
    OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexTexCoord;
    const std::unique_lock<std::mutex> lock = LockOpenMesh();
    if (format == "off") {
        PrepareOffReader(in, path);
    }
    if (!OpenMesh::IO::read_mesh(om, in, format, options)) {
        throw std::runtime_error(path + ": OpenMesh could not read it as ." + format);
    }
    PolygonMesh mesh;
    topology::MeshTopology& t = mesh.topology;
    for (const auto& v : om.vertices()) {
        const OmMesh::Point& p = om.point(v);
        for (int i = 0; i < 3; ++i) {
            if (!std::isfinite(p[i])) {
                throw std::runtime_error(path + ": vertex " + std::to_string(v.idx()) +
                                         " has a coordinate that is not finite");
            }
        }
        mesh.points.push_back({{p[0], p[1], p[2]}});
    }
    t.numVertices = static_cast<int>(mesh.points.size());
    for (const auto& f : om.faces()) {
        int size = 0;
        for (auto v : om.fv_range(f)) {
            t.faceVertices.push_back(v.idx());
            ++size;
        }
        t.faceSizes.push_back(size);
    }
    if (options.vertex_has_texcoord()) {
        TakeVertexTexcoords(om, path, mesh);
    }
    return mesh;
}

// Channel 0's values per vertex, when every corner of a vertex has the same value (no
// seams): what PLY and OFF can hold. Empty otherwise, or without texture coordinates.
std::vector<std::array<double, 2>> GetVertexTexcoords(const PolygonMesh& mesh) {
    const topology::MeshTopology& t = mesh.topology;
    if (mesh.uvs.empty() || t.fvarChannels.empty()) {
        return {};
    }
    const std::vector<int>& values = t.fvarChannels[0].valueIndices;
    std::vector<std::array<double, 2>> perVertex(mesh.points.size(), {{0.0, 0.0}});
    std::vector<char> seen(mesh.points.size(), 0);
    for (std::size_t corner = 0; corner < t.faceVertices.size(); ++corner) {
        const int v = t.faceVertices[corner];
        const std::array<double, 2>& uv = mesh.uvs[static_cast<std::size_t>(values[corner])];
        if (seen[v] && perVertex[v] != uv) {
            return {};
        }
        perVertex[v] = uv;
        seen[v] = 1;
    }
    return perVertex;
}

// Writes the shortest text that reads back as the same value: of a float when the data
// was computed in float (a float is not written as a 17-digit double), else of a double.
// Returns the end of what was written (at most 32 characters).
char* PutNumber(char* at, double x, Precision precision) {
    return precision == Precision::Float ? std::to_chars(at, at + 32, float(x)).ptr
                                         : std::to_chars(at, at + 32, x).ptr;
}

// OBJ text in blocks of lines, formatted in parallel into buffers sized for the longest
// lines (no stream, no zero-filling, no growth) and written in order: formatting was most
// of a one-shot refinement's writing time otherwise.
template <class FORMAT>
void WriteBlocks(std::ostream& out, long long numLines, std::size_t maxLineBytes, FORMAT format) {
    // Small blocks, a few per thread: the buffers are fresh memory, whose first touch costs
    // more than formatting into it (page faults; docs/performance.md), and at 2048 lines
    // (200 KB) they are a tenth of a small job's peak, not a fifth.
    const long long block = 1 << 11;
    const long long numBlocks = (numLines + block - 1) / block;
    const long long perBatch = 4 * static_cast<long long>(omp_get_max_threads());
    const std::size_t blockBytes = static_cast<std::size_t>(block) * maxLineBytes;
    std::vector<std::unique_ptr<char[]>> buffers(
        static_cast<std::size_t>(std::min(numBlocks, perBatch)));
    std::vector<std::size_t> sizes(buffers.size());
    for (long long first = 0; first < numBlocks; first += perBatch) {
        const long long count = std::min(perBatch, numBlocks - first);
#pragma omp parallel for schedule(dynamic, 1) if (count > 1)
        for (long long b = 0; b < count; ++b) {
            std::unique_ptr<char[]>& buffer = buffers[static_cast<std::size_t>(b)];
            if (!buffer) {
                buffer.reset(new char[blockBytes]);
            }
            char* at = buffer.get();
            const long long begin = (first + b) * block;
            const long long end = std::min(numLines, begin + block);
            for (long long i = begin; i < end; ++i) {
                at = format(at, i);
            }
            sizes[static_cast<std::size_t>(b)] = static_cast<std::size_t>(at - buffer.get());
        }
        for (long long b = 0; b < count; ++b) {
            out.write(buffers[static_cast<std::size_t>(b)].get(),
                      static_cast<std::streamsize>(sizes[static_cast<std::size_t>(b)]));
        }
    }
}

// Lines "<tag> x y [z]", `dims` numbers each from get(i): positions, texture coordinates,
// normals.
template <class GET>
void WriteTagged(std::ostream& out, const std::string& tag, std::size_t count, int dims,
                 Precision precision, GET get) {
    WriteBlocks(out, static_cast<long long>(count), tag.size() + 1 + 33 * std::size_t(dims),
                [&](char* at, long long i) {
                    at = std::copy(tag.begin(), tag.end(), at);
                    const double* x = get(static_cast<std::size_t>(i));
                    for (int k = 0; k < dims; ++k) {
                        *at++ = ' ';
                        at = PutNumber(at, x[k], precision);
                    }
                    *at++ = '\n';
                    return at;
                });
}

void WriteObj(std::ostream& out, const PolygonMesh& mesh, Precision precision) {
    const topology::MeshTopology& t = mesh.topology;
    out << "# written by isubd: " << mesh.points.size() << " vertices, " << mesh.GetNumFaces()
        << " faces\n";
    WriteTagged(out, "v", mesh.points.size(), 3, precision,
                [&](std::size_t v) { return mesh.points[v].coords.data(); });
    // Texture coordinates: channel 0's values, indexed beside the vertices ("f v/vt").
    const std::vector<int>* uvIndices =
        !mesh.uvs.empty() && !t.fvarChannels.empty() ? &t.fvarChannels[0].valueIndices : nullptr;
    if (uvIndices) {
        WriteTagged(out, "vt", mesh.uvs.size(), 2, precision,
                    [&](std::size_t v) { return mesh.uvs[v].data(); });
    }
    // Normals: one per vertex, so "vn" shares the vertex index ("f v//v" or "f v/vt/v").
    const bool normals = !mesh.normals.empty();
    if (normals) {
        WriteTagged(out, "vn", mesh.normals.size(), 3, precision,
                    [&](std::size_t v) { return mesh.normals[v].coords.data(); });
    }
    // Face f's first index, for blocks that start anywhere.
    std::vector<long long> offsets;
    const bool allQuads = t.IsAllQuads();
    int largest = 4;
    if (!allQuads) {
        offsets.resize(t.faceSizes.size() + 1, 0);
        for (std::size_t f = 0; f < t.faceSizes.size(); ++f) {
            offsets[f + 1] = offsets[f] + t.faceSizes[f];
            largest = std::max(largest, t.faceSizes[f]);
        }
    }
    WriteBlocks(out, t.GetNumFaces(),
                2 + (12 + (uvIndices ? 12 : 0) + (normals ? 13 : 0)) *
                        static_cast<std::size_t>(largest),
                [&](char* at, long long f) {
                    const long long first = allQuads ? 4 * f : offsets[static_cast<std::size_t>(f)];
                    const int size = t.faceSizes[static_cast<std::size_t>(f)];
                    *at++ = 'f';
                    for (int k = 0; k < size; ++k) {
                        *at++ = ' ';
                        const std::size_t corner = static_cast<std::size_t>(first + k);
                        at = std::to_chars(at, at + 11, t.faceVertices[corner] + 1).ptr;
                        if (uvIndices) {
                            *at++ = '/';
                            at = std::to_chars(at, at + 11, (*uvIndices)[corner] + 1).ptr;
                        }
                        if (normals) {
                            *at++ = '/';
                            if (!uvIndices) {
                                *at++ = '/';
                            }
                            at = std::to_chars(at, at + 11, t.faceVertices[corner] + 1).ptr;
                        }
                    }
                    *at++ = '\n';
                    return at;
                });
}

} // namespace

PolygonMesh ReadMesh(const std::string& path, std::vector<std::string>* warnings) {
    PolygonMesh mesh;
    try {
        if (CreateFromSpec(path, mesh)) {
            return mesh;
        }
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(e.what());
    }
    std::ifstream in(path, std::ios::binary); // binary: PLY and OFF may be binary
    if (!in) {
        throw std::runtime_error(path + ": cannot open file");
    }
    return ReadMesh(in, Extension(path), path, warnings);
}

PolygonMesh ReadMesh(std::istream& in, const std::string& format, const std::string& name,
                     std::vector<std::string>* warnings) {
    PolygonMesh mesh =
        format == "obj" ? ReadObjMesh(in, name, warnings) : ReadWithOpenMesh(in, format, name);
    if (mesh.topology.faceSizes.empty()) {
        throw std::runtime_error(name + ": the mesh has no faces");
    }
    return mesh;
}

void WriteMesh(const std::string& path, const PolygonMesh& mesh, Precision precision,
               std::vector<std::string>* warnings) {
    // Never a non-finite value in a file: refused before anything is written.
    try {
        CheckPositions(mesh, "the mesh");
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(path + ": not written: " + e.what());
    }
    const std::string ext = Extension(path);
    if (ext == "obj" || ext.empty()) {
        WriteFileAtomically(path, [&](std::ostream& out) { WriteObj(out, mesh, precision); });
        return;
    }
    OmMesh om;
    OpenMesh::IO::Options options;
    const std::vector<std::array<double, 2>> texcoords = GetVertexTexcoords(mesh);
    if (!texcoords.empty()) {
        om.request_vertex_texcoords2D();
        options += OpenMesh::IO::Options::VertexTexCoord;
    } else if (!mesh.uvs.empty() && warnings) {
        warnings->push_back(path + ": texture coordinates not written: they have seams, and ." +
                            ext + " holds one per vertex (write .obj to keep them)");
    }
    const bool normals = !mesh.normals.empty();
    if (normals) {
        om.request_vertex_normals();
        options += OpenMesh::IO::Options::VertexNormal; // PLY nx ny nz, OFF "NOFF"
    }
    std::vector<OmMesh::VertexHandle> handles;
    for (const stencils::Point3d& p : mesh.points) {
        handles.push_back(om.add_vertex(OmMesh::Point(float(p[0]), float(p[1]), float(p[2]))));
        if (!texcoords.empty()) {
            const std::array<double, 2>& uv = texcoords[handles.size() - 1];
            om.set_texcoord2D(handles.back(), OmMesh::TexCoord2D(float(uv[0]), float(uv[1])));
        }
        if (normals) {
            const stencils::Point3d& n = mesh.normals[handles.size() - 1];
            om.set_normal(handles.back(), OmMesh::Normal(float(n[0]), float(n[1]), float(n[2])));
        }
    }
    std::size_t k = 0;
    for (int size : mesh.topology.faceSizes) {
        std::vector<OmMesh::VertexHandle> face;
        face.reserve(size);
        for (int i = 0; i < size; ++i) {
            face.push_back(handles[mesh.topology.faceVertices[k++]]);
        }
        if (!om.add_face(face).is_valid()) {
            // OpenMesh's halfedge mesh cannot hold it (a non-manifold configuration).
            throw std::runtime_error(path + ": face " + std::to_string(om.n_faces()) +
                                     " cannot be written as ." + ext +
                                     " by OpenMesh (not manifold); write .obj");
        }
    }
    // The temporary name keeps the extension: OpenMesh picks the writer by it.
    const std::string temp =
        path + ".tmp." + std::to_string(static_cast<long>(getpid())) + "." + ext;
    const std::unique_lock<std::mutex> lock = LockOpenMesh();
    // OpenMesh 9 writes PLY and OFF coordinates as floats, by default with 6 digits: 9 keep
    // every bit of the float (OBJ output keeps the doubles).
    const std::streamsize floatDigits = std::numeric_limits<float>::max_digits10;
    if (!OpenMesh::IO::write_mesh(om, temp, options, floatDigits)) {
        std::remove(temp.c_str());
        throw std::runtime_error(path + ": OpenMesh cannot write ." + ext + " files here");
    }
    if (std::rename(temp.c_str(), path.c_str()) != 0) {
        std::remove(temp.c_str());
        throw std::runtime_error(path + ": cannot rename temporary file");
    }
}

} // namespace io
} // namespace isubd
