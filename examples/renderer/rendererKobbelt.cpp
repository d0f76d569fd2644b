// What a renderer that already feeds OpenSubdiv writes to use isubd instead: it fills a
// Far::TopologyDescriptor, builds isubd's Kobbelt tables from it (vertices, UVs, limit
// positions and tangents) and evaluates them with Osd::CpuEvaluator, as it would
// OpenSubdiv's own tables. The steps, one function each:
//
//   1. Describe()         the mesh: a cube with a fin, a semi-sharp crease, a hole, UV seams
//   2. Build*Table()      isubd's vertex, UV (face-varying) and limit stencil tables
//   3. Evaluate*()        Osd::CpuEvaluator::EvalStencils on each; normals from du x dv
//   4. GetFaceLists()     the faces to draw, one list per table's numbering (see below)
//   5. Write*Obj()        the cage (tagged, for `isubd refine`) and the surface (v/vt/vn)
//   6. CompareTimings()   a frame of isubd's vertex table against OpenSubdiv's Catmark one
//
// The three tables number their rows differently, and so must the faces that index them:
//
//   vertex table   row v = vertex v of the refiner's level L, twins (below) included
//                  faces: refiner->GetLevel(L).GetEmittedFaceVertices()
//   UV table       row u = value u of the UV refiner's level L (a count of its own; the
//                  channel's twins included, where the channel is non-manifold)
//                  faces: uvRefiner->GetLevel(L).GetEmittedFaceVertices()
//   limit table    row i = emitted vertex i, which is level vertex limit.vertices[i]
//                  (LimitStencilTableFactory::Result); faces:
//                  refiner->GetLevel(L).GetEmittedMesh().faceVertices
//
// All three face lists leave the holes out and list the same faces in the same order, so
// corner c of one is corner c of the others. The first and last differ on non-manifold
// input: the level then holds a copy ("twin") of a non-manifold vertex per fan; the
// vertex table has a row for each, GetEmittedFaceVertices() names the originals, and the
// limit table (like `isubd refine`) has one row per vertex, the twins left out. On
// manifold input the two coincide.
//
// Usage: rendererKobbelt OUTDIR [LEVELS]. Writes OUTDIR/cage.obj and OUTDIR/kobbelt.obj
// (v, vt, vn, f v/vt/vn) and prints the tables' sizes and a line of timings.

#include <isubd/far/limitStencilTableFactory.h>
#include <isubd/far/refiner.h>
#include <isubd/far/stencilTableFactory.h>
#include <isubd/stencils/kobbelt.h>

#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/osd/cpuEvaluator.h>
#include <opensubdiv/osd/cpuVertexBuffer.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

using namespace OpenSubdiv;

namespace {

//------------------------------------------------------------------------------
// 1. The mesh: OpenSubdiv's tutorial cube (vertices 0-7, faces 0-5, counter-clockwise seen
// from outside) and a fin, face 6, on the cube's edge 1-3: three faces share that edge, so
// the mesh is non-manifold there, and the numberings above differ.
const int kNumVertices = 10, kNumFaces = 7, kNumUvs = 18;
const float kPositions[kNumVertices][3] = {
    {-0.5f, -0.5f, 0.5f}, {0.5f, -0.5f, 0.5f}, {-0.5f, 0.5f, 0.5f},   {0.5f, 0.5f, 0.5f},
    {-0.5f, 0.5f, -0.5f}, {0.5f, 0.5f, -0.5f}, {-0.5f, -0.5f, -0.5f}, {0.5f, -0.5f, -0.5f},
    {1.0f, -0.5f, 1.0f},  {1.0f, 0.5f, 1.0f}};
const int kVertsPerFace[kNumFaces] = {4, 4, 4, 4, 4, 4, 4};
const int kFaceVerts[4 * kNumFaces] = {
    0, 1, 3, 2, 2, 3, 5, 4, 4, 5, 7, 6, // faces 0-2: front, top, back
    6, 7, 1, 0, 1, 7, 5, 3, 6, 0, 2, 4, // faces 3-5: bottom, right, left
    1, 8, 9, 3};                        // face 6: the fin
// UVs: the cube unfolded into a cross, the fin an island of its own. A face corner names a
// UV value, so a vertex on a seam has several (vertex 0: values 0 and 8; vertex 3: 3 and
// 17).
const float kUvs[kNumUvs][2] = {{0.375f, 0.0f}, {0.625f, 0.0f},  {0.375f, 0.25f}, {0.625f, 0.25f},
                                {0.375f, 0.5f}, {0.625f, 0.5f},  {0.375f, 0.75f}, {0.625f, 0.75f},
                                {0.375f, 1.0f}, {0.625f, 1.0f},  {0.875f, 0.0f},  {0.875f, 0.25f},
                                {0.125f, 0.0f}, {0.125f, 0.25f}, {0.75f, 0.5f},   {1.0f, 0.5f},
                                {1.0f, 0.75f},  {0.75f, 0.75f}};
const int kFaceUvs[4 * kNumFaces] = {0,  1,  3,  2, 2, 3,  5,  4, 4,  5, 7, 6,  // faces 0-2
                                     6,  7,  9,  8, 1, 10, 11, 3, 12, 0, 2, 13, // faces 3-5
                                     14, 15, 16, 17};                           // face 6
// Three edges of the top face (2 3 5 4), semi-sharp: sharp for one level, blended in the
// second, smooth after that (OpenSubdiv's semantics). The crease ends in two darts.
const int kNumCreases = 3;
const int kCreaseVerts[2 * kNumCreases] = {2, 3, 3, 5, 5, 4};
const float kCreaseWeights[kNumCreases] = {1.5f, 1.5f, 1.5f};
// The bottom face (6 7 1 0) is a hole: its rules still shape its neighbours, but it is
// not drawn.
const int kNumHoles = 1;
const int kHoles[kNumHoles] = {3};

// The descriptor points into these arrays, as Far's does: they outlive it.
Far::TopologyDescriptor Describe() {
    static Far::TopologyDescriptor::FVarChannel uvChannel;
    uvChannel.numValues = kNumUvs;
    uvChannel.valueIndices = kFaceUvs;
    Far::TopologyDescriptor desc;
    desc.numVertices = kNumVertices;
    desc.numFaces = kNumFaces;
    desc.numVertsPerFace = kVertsPerFace;
    desc.vertIndicesPerFace = kFaceVerts;
    desc.numCreases = kNumCreases;
    desc.creaseVertexIndexPairs = kCreaseVerts;
    desc.creaseWeights = kCreaseWeights;
    desc.numHoles = kNumHoles;
    desc.holeIndices = kHoles;
    desc.numFVarChannels = 1;
    desc.fvarChannels = &uvChannel;
    return desc;
}

//------------------------------------------------------------------------------
// 2. isubd's tables, all of the last level only, over the control vertices (or values).
// omega = 1: `isubd refine --scheme kobbelt --omega 1`.
const isubd::stencils::Kobbelt kKobbelt(1.0);

// The limit table first: its factory refines the refiner itself, with the last level's
// topology complete (its tangent masks walk the level's rings). Its stencil i is emitted
// vertex i of level L (result.vertices[i] is its level vertex).
isubd::far::LimitStencilTableFactory::Result BuildLimitTable(isubd::far::Refiner& refiner,
                                                             int levels) {
    isubd::far::LimitStencilTableFactory::Options options;
    options.maxLevel = levels;
    return isubd::far::LimitStencilTableFactory::Create(refiner, options);
}

// A factorized table of level L (Far's option names): row v is vertex v of the level.
std::unique_ptr<isubd::far::StencilTable> BuildTable(const isubd::far::Refiner& refiner,
                                                     int levels) {
    isubd::far::StencilTableFactory::Options options;
    options.maxLevel = levels;
    options.generateIntermediateLevels = false;
    return isubd::far::StencilTableFactory::Create(refiner, options).table;
}

// The UV channel has its own refiner: the same scheme on the channel's topology, where a
// seam is a boundary (FVarLinear::None, as `isubd refine`'s default --fvar-linear none).
// Its level L has the vertex level's faces in the same order, over UV values.
std::unique_ptr<isubd::far::Refiner> CreateUvRefiner(const Far::TopologyDescriptor& desc,
                                                     int levels) {
    std::unique_ptr<isubd::far::Refiner> uvRefiner = isubd::far::Refiner::CreateFaceVarying(
        kKobbelt, desc, 0, isubd::topology::FVarLinear::None);
    uvRefiner->RefineUniform(levels);
    return uvRefiner;
}

//------------------------------------------------------------------------------
// 3. Evaluation with the stock CPU evaluator, on Osd::CpuVertexBuffers (`width` floats an
// element), as every frame for OpenSubdiv's own tables.
using Buffer = std::unique_ptr<Osd::CpuVertexBuffer>;

Buffer MakeBuffer(int width, int count, const std::vector<float>& data = {}) {
    Buffer buffer(Osd::CpuVertexBuffer::Create(width, count));
    if (!data.empty()) {
        buffer->UpdateData(data.data(), 0, count);
    }
    return buffer;
}

std::vector<float> Read(Osd::CpuVertexBuffer& buffer) {
    const float* p = buffer.BindCpuBuffer();
    return std::vector<float>(p, p + buffer.GetNumElements() * buffer.GetNumVertices());
}

// Vertex and UV tables (and OpenSubdiv's): `frames` evaluations, the control data uploaded
// each time as a renderer uploads a posed cage; `ms` gets the time per frame after the
// first (which touches the buffers' memory for the first time).
std::vector<float> Evaluate(const Far::StencilTable& table, const std::vector<float>& control,
                            int width, int frames = 1, double* ms = nullptr) {
    const int numControl = static_cast<int>(control.size()) / width;
    Buffer src = MakeBuffer(width, numControl), dst = MakeBuffer(width, table.GetNumStencils());
    const Osd::BufferDescriptor desc(0, width, width);
    auto start = std::chrono::steady_clock::now();
    for (int frame = 0; frame < frames; ++frame) {
        if (frame == 1) {
            start = std::chrono::steady_clock::now();
        }
        src->UpdateData(control.data(), 0, numControl);
        Osd::CpuEvaluator::EvalStencils(src.get(), desc, dst.get(), desc, &table);
    }
    const std::chrono::duration<double, std::milli> elapsed =
        std::chrono::steady_clock::now() - start;
    if (ms && frames > 1) {
        *ms = elapsed.count() / (frames - 1);
    }
    return Read(*dst);
}

// The limit table: positions, du and dv at once (EvalStencils' overload with derivative
// outputs).
struct Limit {
    std::vector<float> positions, du, dv;
};

Limit EvaluateLimit(const Far::LimitStencilTable& table, const std::vector<float>& control) {
    const int n = table.GetNumStencils();
    Buffer src = MakeBuffer(3, static_cast<int>(control.size()) / 3, control);
    Buffer dst = MakeBuffer(3, n), du = MakeBuffer(3, n), dv = MakeBuffer(3, n);
    const Osd::BufferDescriptor desc(0, 3, 3);
    Osd::CpuEvaluator::EvalStencils(src.get(), desc, dst.get(), desc, du.get(), desc, dv.get(),
                                    desc, &table);
    return {Read(*dst), Read(*du), Read(*dv)};
}

// Unit normals du x dv: they point where the faces face (limitStencilTableFactory.h), as
// `isubd refine --normals` writes them (0 where the tangents are parallel).
std::vector<float> GetNormals(const Limit& limit) {
    std::vector<float> normals(limit.du.size());
    for (std::size_t i = 0; i < normals.size(); i += 3) {
        const float *a = &limit.du[i], *b = &limit.dv[i];
        const float n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                            a[0] * b[1] - a[1] * b[0]};
        const float length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int k = 0; k < 3; ++k) {
            normals[i + k] = length > 0 ? n[k] / length : 0.0f;
        }
    }
    return normals;
}

// The schemes interpolate, so a limit position is the refined vertex itself: limit row i
// equals vertex-table row vertices[i]. Returns the largest difference (float rounding).
float GetLargestLimitOffset(const std::vector<float>& points, const Limit& limit,
                            const std::vector<int>& vertices) {
    float largest = 0;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            const float d = limit.positions[3 * i + k] - points[3 * vertices[i] + k];
            largest = std::max(largest, std::fabs(d));
        }
    }
    return largest;
}

//------------------------------------------------------------------------------
// 4. The faces to draw (quads, holes left out), one list per numbering (see the top).
struct FaceLists {
    std::vector<int> vertex, uv, limit;
};

FaceLists GetFaceLists(const isubd::far::Refiner& refiner, const isubd::far::Refiner& uvRefiner,
                       int levels) {
    return {refiner.GetLevel(levels).GetEmittedFaceVertices(),
            uvRefiner.GetLevel(levels).GetEmittedFaceVertices(),
            refiner.GetLevel(levels).GetEmittedMesh().faceVertices};
}

//------------------------------------------------------------------------------
// 5. OBJ files. The cage carries what the descriptor says beyond its faces as OpenSubdiv's
// tags (0-based), so that `isubd refine` reads the same mesh: `t crease 2k/k/0 a b ... s
// ...` and `t hole k/0/0 f ...`; its UVs are `vt` and `f v/vt`.
void WriteLines(std::FILE* out, const char* tag, const std::vector<float>& data, int width) {
    for (std::size_t i = 0; i < data.size(); i += width) {
        std::fprintf(out, "%s", tag);
        for (int k = 0; k < width; ++k) {
            std::fprintf(out, " %.9g", data[i + k]); // every float exactly
        }
        std::fprintf(out, "\n");
    }
}

// Quads whose corner c is v[c]/vt[c] (and /vn[c] if given), 1-based.
void WriteFaces(std::FILE* out, const std::vector<int>& v, const std::vector<int>& vt,
                const std::vector<int>* vn = nullptr) {
    for (std::size_t c = 0; c < v.size(); ++c) {
        std::fputs(c % 4 == 0 ? "f" : "", out);
        std::fprintf(out, " %d/%d", v[c] + 1, vt[c] + 1);
        if (vn) {
            std::fprintf(out, "/%d", (*vn)[c] + 1);
        }
        std::fputs(c % 4 == 3 ? "\n" : "", out);
    }
}

bool WriteCageObj(const std::string& path, const Far::TopologyDescriptor& desc,
                  const std::vector<float>& positions, const std::vector<float>& uvs) {
    std::FILE* out = std::fopen(path.c_str(), "w");
    if (!out) {
        return false;
    }
    WriteLines(out, "v", positions, 3);
    WriteLines(out, "vt", uvs, 2);
    const int* faceUvs = desc.fvarChannels[0].valueIndices;
    const int corners = 4 * desc.numFaces; // quads
    WriteFaces(out, std::vector<int>(desc.vertIndicesPerFace, desc.vertIndicesPerFace + corners),
               std::vector<int>(faceUvs, faceUvs + corners));
    std::fprintf(out, "t crease %d/%d/0", 2 * desc.numCreases, desc.numCreases);
    for (int i = 0; i < 2 * desc.numCreases; ++i) {
        std::fprintf(out, " %d", desc.creaseVertexIndexPairs[i]);
    }
    for (int i = 0; i < desc.numCreases; ++i) {
        std::fprintf(out, " %.9g", desc.creaseWeights[i]);
    }
    std::fprintf(out, "\nt hole %d/0/0", desc.numHoles);
    for (int i = 0; i < desc.numHoles; ++i) {
        std::fprintf(out, " %d", desc.holeIndices[i]);
    }
    std::fputs("\n", out);
    return std::fclose(out) == 0;
}

// The surface: v = vertex-table rows, vt = UV-table rows, vn = limit-table rows, each
// indexed by its own face list.
bool WriteSurfaceObj(const std::string& path, const std::vector<float>& points,
                     const std::vector<float>& uvs, const std::vector<float>& normals,
                     const FaceLists& faces) {
    std::FILE* out = std::fopen(path.c_str(), "w");
    if (!out) {
        return false;
    }
    WriteLines(out, "v", points, 3);
    WriteLines(out, "vt", uvs, 2);
    WriteLines(out, "vn", normals, 3);
    WriteFaces(out, faces.vertex, faces.uv, &faces.limit);
    return std::fclose(out) == 0;
}

//------------------------------------------------------------------------------
// 6. The cost of a frame: isubd's vertex table against OpenSubdiv's Catmull-Clark table of
// the same descriptor and level, both through Osd::CpuEvaluator.
void CompareTimings(const Far::TopologyDescriptor& desc, int levels,
                    const Far::StencilTable& kobbelt, const std::vector<float>& control) {
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    std::unique_ptr<Far::TopologyRefiner> farRefiner(
        Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK)));
    farRefiner->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));
    Far::StencilTableFactory::Options options;
    options.generateIntermediateLevels = false;
    std::unique_ptr<const Far::StencilTable> catmark(
        Far::StencilTableFactory::Create(*farRefiner, options));
    const int frames = 1000;
    double kobbeltMs = 0, catmarkMs = 0;
    Evaluate(kobbelt, control, 3, frames, &kobbeltMs);
    Evaluate(*catmark, control, 3, frames, &catmarkMs);
    std::printf("level %d, %d frames: isubd kobbelt %d stencils, %.4f ms/frame; OpenSubdiv "
                "catmark %d stencils, %.4f ms/frame\n",
                levels, frames, kobbelt.GetNumStencils(), kobbeltMs, catmark->GetNumStencils(),
                catmarkMs);
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: rendererKobbelt OUTDIR [LEVELS]\n");
        return 2;
    }
    const std::string dir = argv[1];
    const int levels = argc > 2 ? std::atoi(argv[2]) : 3;
    const Far::TopologyDescriptor desc = Describe();

    // 2. Tables. Refiner::Create validates the descriptor and applies its tags and holes
    // (throwing std::invalid_argument naming what it refuses).
    std::vector<std::string> warnings;
    std::unique_ptr<isubd::far::Refiner> refiner =
        isubd::far::Refiner::Create(kKobbelt, desc, &warnings);
    const isubd::far::LimitStencilTableFactory::Result limitTable =
        BuildLimitTable(*refiner, levels);
    const std::unique_ptr<isubd::far::StencilTable> vertexTable = BuildTable(*refiner, levels);
    const std::unique_ptr<isubd::far::Refiner> uvRefiner = CreateUvRefiner(desc, levels);
    const std::unique_ptr<isubd::far::StencilTable> uvTable = BuildTable(*uvRefiner, levels);
    for (const std::string& w : warnings) {
        std::fprintf(stderr, "rendererKobbelt: warning: %s\n", w.c_str());
    }

    // 3. Evaluation: isubd's tables are real Far::StencilTable / Far::LimitStencilTable.
    const std::vector<float> control(&kPositions[0][0], &kPositions[0][0] + 3 * kNumVertices);
    const std::vector<float> uvControl(&kUvs[0][0], &kUvs[0][0] + 2 * kNumUvs);
    const std::vector<float> points = Evaluate(*vertexTable, control, 3);
    const std::vector<float> uvs = Evaluate(*uvTable, uvControl, 2);
    const Limit limit = EvaluateLimit(*limitTable.table, control);

    // 4 and 5. Faces and files.
    const FaceLists faces = GetFaceLists(*refiner, *uvRefiner, levels);
    if (!WriteCageObj(dir + "/cage.obj", desc, control, uvControl) ||
        !WriteSurfaceObj(dir + "/kobbelt.obj", points, uvs, GetNormals(limit), faces)) {
        std::fprintf(stderr, "rendererKobbelt: cannot write into %s\n", dir.c_str());
        return 1;
    }
    std::printf("level %d: %d vertex, %d UV and %d limit stencils (%d with exact tangent "
                "masks), %zu faces; limit positions within %.2g of the vertices'\n",
                levels, vertexTable->GetNumStencils(), uvTable->GetNumStencils(),
                limitTable.table->GetNumStencils(), limitTable.numExact, faces.vertex.size() / 4,
                GetLargestLimitOffset(points, limit, limitTable.vertices));

    // 6.
    CompareTimings(desc, levels, *vertexTable, control);
    return 0;
}
