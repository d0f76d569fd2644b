// The OpenSubdiv program isubd's one-shot refinement is measured against (bench/refineBench.cpp):
// reads a mesh, refines it with Catmull-Clark through Far::TopologyRefiner::RefineUniform and
// Far::PrimvarRefiner::Interpolate level by level, as OpenSubdiv's tutorials do, and writes
// the last level as OBJ. It reads and writes with isubd's io (the same code as `isubd
// refine`), so that the two programs differ in the refinement alone.
// Usage: isubd_osd_refine MESH LEVELS OUT.obj

#include "isubd/far/farTopology.h"
#include "isubd/io/meshIO.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyRefiner.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

namespace {

// Far's primvar type: a position with Clear/AddWithWeight.
struct Vertex {
    double p[3];
    void Clear() { p[0] = p[1] = p[2] = 0; }
    void AddWithWeight(const Vertex& src, float w) {
        p[0] += w * src.p[0];
        p[1] += w * src.p[1];
        p[2] += w * src.p[2];
    }
};

int Run(const char* input, int levels, const char* output) {
    using namespace OpenSubdiv;
    isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(input);
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    std::unique_ptr<Far::TopologyRefiner> refiner =
        isubd::far::CreateFarTopologyRefiner(mesh.topology, Sdc::SCHEME_CATMARK, sdc);
    if (!refiner) {
        std::fprintf(stderr, "isubd_osd_refine: Far refuses %s\n", input);
        return 1;
    }
    Far::TopologyRefiner::UniformOptions options(levels);
    options.fullTopologyInLastLevel = false;
    refiner->RefineUniform(options);
    std::vector<Vertex> src(mesh.points.size()), dst;
    for (std::size_t v = 0; v < mesh.points.size(); ++v) {
        src[v] = {{mesh.points[v][0], mesh.points[v][1], mesh.points[v][2]}};
    }
    mesh = isubd::io::PolygonMesh();
    const Far::PrimvarRefiner primvar(*refiner);
    for (int level = 1; level <= levels; ++level) {
        dst.resize(refiner->GetLevel(level).GetNumVertices());
        const Vertex* from = src.data();
        Vertex* to = dst.data();
        primvar.Interpolate(level, from, to);
        src.swap(dst);
    }
    const Far::TopologyLevel& last = refiner->GetLevel(levels);
    isubd::io::PolygonMesh out;
    out.points.resize(src.size());
    for (std::size_t v = 0; v < src.size(); ++v) {
        out.points[v] = {{src[v].p[0], src[v].p[1], src[v].p[2]}};
    }
    src = std::vector<Vertex>();
    out.topology.numVertices = static_cast<int>(out.points.size());
    for (int f = 0; f < last.GetNumFaces(); ++f) {
        const Far::ConstIndexArray fv = last.GetFaceVertices(f);
        out.topology.faceSizes.push_back(fv.size());
        out.topology.faceVertices.insert(out.topology.faceVertices.end(), fv.begin(), fv.end());
    }
    refiner.reset();
    isubd::io::WriteMesh(output, out);
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: isubd_osd_refine MESH LEVELS OUT.obj\n");
        return 2;
    }
    try {
        return Run(argv[1], std::atoi(argv[2]), argv[3]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isubd_osd_refine: %s\n", e.what());
        return 1;
    }
}
