// What a renderer that already feeds OpenSubdiv writes to use isubd instead: it fills a
// Far::TopologyDescriptor (here a cube, one crease loop around its top), builds isubd's
// Kobbelt stencil table from it, and evaluates that table every frame with
// Osd::CpuEvaluator on Osd::CpuVertexBuffers, as it would OpenSubdiv's own table; the same
// frames with OpenSubdiv's Catmull-Clark table follow, for comparison.
//
// Usage: rendererKobbelt OUTDIR [LEVELS]. Writes OUTDIR/cage.obj (the control mesh, its
// crease as OpenSubdiv's `t crease` tag), OUTDIR/kobbelt.obj and OUTDIR/catmark.obj (frame 0
// refined), and prints the time per frame of both.

#include <isubd/far/refiner.h>
#include <isubd/far/stencilTableFactory.h>
#include <isubd/stencils/kobbelt.h>

#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/osd/cpuEvaluator.h>
#include <opensubdiv/osd/cpuVertexBuffer.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

using namespace OpenSubdiv;

namespace {

// The renderer's mesh: a unit cube.
const float kPositions[8][3] = {{-0.5f, -0.5f, 0.5f},  {0.5f, -0.5f, 0.5f},  {-0.5f, 0.5f, 0.5f},
                                {0.5f, 0.5f, 0.5f},    {-0.5f, 0.5f, -0.5f}, {0.5f, 0.5f, -0.5f},
                                {-0.5f, -0.5f, -0.5f}, {0.5f, -0.5f, -0.5f}};
const int kVertsPerFace[6] = {4, 4, 4, 4, 4, 4};
const int kFaceVerts[24] = {0, 1, 3, 2, 2, 3, 5, 4, 4, 5, 7, 6, 6, 7, 1, 0, 1, 7, 5, 3, 6, 0, 2, 4};
// The top face's edges (face 1: 2 3 5 4), infinitely sharp.
const int kCreaseVerts[8] = {2, 3, 3, 5, 5, 4, 4, 2};
const float kCreaseWeights[4] = {10, 10, 10, 10};

Far::TopologyDescriptor Describe() {
    Far::TopologyDescriptor desc;
    desc.numVertices = 8;
    desc.numFaces = 6;
    desc.numVertsPerFace = kVertsPerFace;
    desc.vertIndicesPerFace = kFaceVerts;
    desc.numCreases = 4;
    desc.creaseVertexIndexPairs = kCreaseVerts;
    desc.creaseWeights = kCreaseWeights;
    return desc;
}

// Frame t's control points: the cube breathing.
void Animate(int frame, std::vector<float>& control) {
    const float scale = 1.0f + 0.1f * std::sin(0.2f * static_cast<float>(frame));
    control.assign(&kPositions[0][0], &kPositions[0][0] + 24);
    for (float& c : control) {
        c *= scale;
    }
}

// Evaluates a factorized table (last level only) over `frames` frames with the stock CPU
// evaluator; returns the milliseconds per frame and leaves frame 0's points in `refined`.
double RunFrames(const Far::StencilTable& table, int frames, std::vector<float>& refined) {
    std::unique_ptr<Osd::CpuVertexBuffer> src(Osd::CpuVertexBuffer::Create(3, 8));
    std::unique_ptr<Osd::CpuVertexBuffer> dst(
        Osd::CpuVertexBuffer::Create(3, table.GetNumStencils()));
    const Osd::BufferDescriptor desc(0, 3, 3);
    std::vector<float> control;
    const auto start = std::chrono::steady_clock::now();
    for (int frame = frames - 1; frame >= 0; --frame) {
        Animate(frame, control);
        src->UpdateData(control.data(), 0, 8);
        Osd::CpuEvaluator::EvalStencils(src.get(), desc, dst.get(), desc, &table);
    }
    const auto stop = std::chrono::steady_clock::now();
    const float* p = dst->BindCpuBuffer();
    refined.assign(p, p + 3 * static_cast<std::size_t>(table.GetNumStencils()));
    return std::chrono::duration<double, std::milli>(stop - start).count() / frames;
}

bool WriteObj(const std::string& path, const std::vector<float>& points,
              const std::vector<int>& faceVerts, int faceSize, const std::string& extra = "") {
    std::ofstream out(path);
    char line[96];
    for (std::size_t i = 0; i < points.size(); i += 3) {
        std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", points[i], points[i + 1],
                      points[i + 2]);
        out << line;
    }
    for (std::size_t f = 0; f < faceVerts.size(); f += faceSize) {
        out << 'f';
        for (int k = 0; k < faceSize; ++k) {
            out << ' ' << faceVerts[f + k] + 1;
        }
        out << '\n';
    }
    out << extra;
    return static_cast<bool>(out);
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: rendererKobbelt OUTDIR [LEVELS]\n");
        return 2;
    }
    const std::string dir = argv[1];
    const int levels = argc > 2 ? std::atoi(argv[2]) : 3;
    const int frames = 100;
    const Far::TopologyDescriptor desc = Describe();

    // isubd: the same descriptor, Kobbelt's scheme, a factorized table of the last level.
    const isubd::stencils::Kobbelt kobbelt(1.0);
    std::vector<std::string> warnings;
    std::unique_ptr<isubd::far::Refiner> refiner =
        isubd::far::Refiner::Create(kobbelt, desc, &warnings);
    refiner->RefineUniform(levels);
    isubd::far::StencilTableFactory::Options options;
    options.maxLevel = levels;
    options.generateIntermediateLevels = false;
    const isubd::far::StencilTableFactory::Result isubdTables =
        isubd::far::StencilTableFactory::Create(*refiner, options);
    // A real Far::StencilTable: the stock evaluators take it as it is.
    const Far::StencilTable& kobbeltTable = *isubdTables.table;

    // OpenSubdiv: Catmull-Clark on the same descriptor.
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    std::unique_ptr<Far::TopologyRefiner> farRefiner(
        Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK)));
    farRefiner->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));
    Far::StencilTableFactory::Options farOptions;
    farOptions.generateIntermediateLevels = false;
    std::unique_ptr<const Far::StencilTable> catmarkTable(
        Far::StencilTableFactory::Create(*farRefiner, farOptions));

    std::vector<float> kobbeltPoints, catmarkPoints;
    const double kobbeltMs = RunFrames(kobbeltTable, frames, kobbeltPoints);
    const double catmarkMs = RunFrames(*catmarkTable, frames, catmarkPoints);

    // Frame 0 on disk: the cage (with its crease, for `isubd refine`) and both surfaces.
    std::vector<float> cage;
    Animate(0, cage);
    const std::vector<int> cageFaces(kFaceVerts, kFaceVerts + 24);
    const std::vector<int> kobbeltFaces = refiner->GetLevel(levels).GetEmittedFaceVertices();
    const Far::TopologyLevel& last = farRefiner->GetLevel(levels);
    std::vector<int> catmarkFaces;
    for (int f = 0; f < last.GetNumFaces(); ++f) {
        for (int v : last.GetFaceVertices(f)) {
            catmarkFaces.push_back(v);
        }
    }
    if (!WriteObj(dir + "/cage.obj", cage, cageFaces, 4, "t crease 8/1/0 2 3 3 5 5 4 4 2 10\n") ||
        !WriteObj(dir + "/kobbelt.obj", kobbeltPoints, kobbeltFaces, 4) ||
        !WriteObj(dir + "/catmark.obj", catmarkPoints, catmarkFaces, 4)) {
        std::fprintf(stderr, "rendererKobbelt: cannot write into %s\n", dir.c_str());
        return 1;
    }
    for (const std::string& w : warnings) {
        std::fprintf(stderr, "rendererKobbelt: warning: %s\n", w.c_str());
    }
    std::printf("level %d: isubd kobbelt %d stencils, %.4f ms/frame; OpenSubdiv catmark %d "
                "stencils, %.4f ms/frame (Osd::CpuEvaluator, %d frames)\n",
                levels, kobbeltTable.GetNumStencils(), kobbeltMs, catmarkTable->GetNumStencils(),
                catmarkMs, frames);
    return 0;
}
