// Reading a large PLY and OFF file: io::ReadMesh (isubd's checks of the file against what
// OpenMesh will read, then OpenMesh's reader) against OpenMesh's reader alone, in the same
// run. The files are a 500 x 500 quad grid (250,000 faces) written once by io::WriteMesh.

#include "isubd/io/meshIO.h"
#include "isubd/io/shapes.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

namespace {

// The grid written as `ext` once per process, removed at exit.
const std::string& GridFile(const std::string& ext) {
    struct File {
        std::string path;
        explicit File(const std::string& e)
            : path("/tmp/isubd-read-bench-" + std::to_string(::getpid()) + "." + e) {
            isubd::io::WriteMesh(path, isubd::io::CreateGrid(500, 500));
        }
        ~File() { std::remove(path.c_str()); }
    };
    static File ply("ply"), off("off");
    return ext == "ply" ? ply.path : off.path;
}

void BM_ReadMesh(benchmark::State& state, const std::string& ext) {
    const std::string& path = GridFile(ext);
    for (auto _ : state) {
        benchmark::DoNotOptimize(isubd::io::ReadMesh(path));
    }
}

void BM_OpenMeshRead(benchmark::State& state, const std::string& ext) {
    const std::string& path = GridFile(ext);
    for (auto _ : state) {
        OpenMesh::PolyMesh_ArrayKernelT<> mesh;
        std::ifstream in(path, std::ios::binary);
        OpenMesh::IO::Options options;
        if (!OpenMesh::IO::read_mesh(mesh, in, ext, options)) {
            state.SkipWithError("OpenMesh could not read the file");
        }
        benchmark::DoNotOptimize(mesh.n_faces());
    }
}

BENCHMARK_CAPTURE(BM_ReadMesh, isubd_ply, std::string("ply"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OpenMeshRead, openmesh_ply, std::string("ply"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadMesh, isubd_off, std::string("off"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OpenMeshRead, openmesh_off, std::string("off"))->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
