// One-shot refinement, whole programs (read, refine, write), each in a process of its own so
// that its peak memory can be taken (wait4's ru_maxrss): `isubd refine` (direct, no table)
// on one and on two threads, against bench/osdRefine.cpp, the same with OpenSubdiv's
// Far::PrimvarRefiner on Catmull-Clark at the same level (same output vertex count for a
// binary scheme). The ratios in docs/performance.md are the printed times divided.
// scan72k is the scan-like triangle mesh of scanMesh.h, written to /tmp for the run: there
// isubd's level 1 is the smooth split, and `--split linear` at one level less (the old path,
// the same faces) runs beside it. car1k6 is scanMesh.h's quad mesh of the size of
// OpenSubdiv's catmark_car shape (1,562 quads, 100 k vertices at level 3), written the same
// way.

#include "scanMesh.h"

#include <benchmark/benchmark.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct ChildResult {
    double seconds;
    double peakBytes;
};

// Runs argv in a child with OMP_NUM_THREADS = threads and GLIBC_TUNABLES = tunables (if
// given), output to /dev/null.
ChildResult RunChild(const std::vector<std::string>& argv, int threads,
                     const std::string& tunables) {
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid < 0) {
        throw std::runtime_error("fork failed");
    }
    if (pid == 0) {
        const std::string omp = std::to_string(threads);
        setenv("OMP_NUM_THREADS", omp.c_str(), 1);
        if (!tunables.empty()) {
            setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
        }
        const int null = open("/dev/null", O_WRONLY);
        dup2(null, 1);
        dup2(null, 2);
        std::vector<char*> args;
        args.reserve(argv.size() + 1);
        for (const std::string& a : argv) {
            args.push_back(const_cast<char*>(a.c_str()));
        }
        args.push_back(nullptr);
        execv(args[0], args.data());
        _exit(127);
    }
    int status = 0;
    rusage usage{};
    wait4(pid, &status, 0, &usage);
    const auto stop = std::chrono::steady_clock::now();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        throw std::runtime_error(argv[0] + " failed");
    }
    return {std::chrono::duration<double>(stop - start).count(),
            static_cast<double>(usage.ru_maxrss) * 1024.0};
}

void Measure(benchmark::State& state, const std::vector<std::string>& argv, int threads,
             const std::string& output, const std::string& tunables = "") {
    double peak = 0;
    for (auto _ : state) {
        try {
            const ChildResult r = RunChild(argv, threads, tunables);
            state.SetIterationTime(r.seconds);
            peak = std::max(peak, r.peakBytes);
        } catch (const std::exception& e) {
            state.SkipWithError(e.what());
            break;
        }
        std::remove(output.c_str());
    }
    state.counters["peak_MiB"] = peak / (1 << 20);
    state.counters["threads"] = threads;
}

// BM_Refine/<name>/<mesh>/<level>/threads:<threads>: 3 runs of argv.
void RegisterRun(const std::string& name, const std::vector<std::string>& argv, int threads,
                 const std::string& output, const std::string& tunables = "") {
    benchmark::RegisterBenchmark((name + "/threads:" + std::to_string(threads)).c_str(),
                                 [argv, threads, output, tunables](benchmark::State& s) {
                                     Measure(s, argv, threads, output, tunables);
                                 })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3)
        // The spread of this machine's repetitions is part of every figure reported.
        ->ComputeStatistics(
            "min",
            [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); })
        ->ComputeStatistics("max", [](const std::vector<double>& v) {
            return *std::max_element(v.begin(), v.end());
        });
}

struct Mesh {
    const char* name;
    std::string spec;
};

std::string Output() {
    return "/tmp/isubd-refine-bench-" + std::to_string(getpid()) + ".obj";
}

std::string ScanPath() {
    return "/tmp/isubd-refine-bench-scan-" + std::to_string(getpid()) + ".obj";
}

std::string CarPath() {
    return "/tmp/isubd-refine-bench-car-" + std::to_string(getpid()) + ".obj";
}

void Register() {
    const std::vector<Mesh> meshes = {
        {"grid512", "grid:512x512"}, // 262,144 quads
        {"valences1k", std::string(ISUBD_ASSETS) + "/closed-valences-1k.obj"},
        {"scan72k", ScanPath()}, // 72,200 triangles
        {"car1k6", CarPath()},   // 1,562 quads
    };
    struct Level {
        const char* mesh;
        int level;
    };
    const Level levels[] = {{"grid512", 1}, {"grid512", 2}, {"valences1k", 3}, {"valences1k", 4},
                            {"car1k6", 3},  {"scan72k", 2}, {"scan72k", 3}};
    for (const Level& l : levels) {
        std::string spec;
        for (const Mesh& m : meshes) {
            if (std::string(m.name) == l.mesh) {
                spec = m.spec;
            }
        }
        const std::string level = std::to_string(l.level);
        const std::string out = Output();
        const std::string suffix = std::string(l.mesh) + "/" + level;
        const std::vector<std::string> isubd = {ISUBD_CLI,  "refine", spec, "--scheme", "kobbelt",
                                                "--levels", level,    "-o", out};
        for (int threads : {1, 2}) {
            RegisterRun("BM_Refine/kobbelt/" + suffix, isubd, threads, out);
        }
        if (std::string(l.mesh) == "scan72k") {
            const std::vector<std::string> linear = {ISUBD_CLI,
                                                     "refine",
                                                     spec,
                                                     "--scheme",
                                                     "kobbelt",
                                                     "--levels",
                                                     std::to_string(l.level - 1),
                                                     "--split",
                                                     "linear",
                                                     "-o",
                                                     out};
            for (int threads : {1, 2}) {
                RegisterRun("BM_Refine/kobbelt-linear-split/" + suffix, linear, threads, out);
            }
        }
        // OpenSubdiv's program: its refinement is serial, its writing (isubd's io) runs on
        // the threads given, as isubd's does.
        struct Variant {
            const char* name;
            const char* program;
            const char* tunables;
        };
        const Variant variants[] = {
            {"catmark-far", ISUBD_OSD_REFINE, ""},
            // glibc's malloc advising huge pages for its large blocks: what a user gets
            // from the environment alone.
            {"catmark-far-hugepages", ISUBD_OSD_REFINE, "glibc.malloc.hugetlb=1"},
            // The isubd executable's heap policy linked in (src/cli/heap.cpp): equal terms.
            {"catmark-far-isubd-heap", ISUBD_OSD_REFINE_HEAP, ""},
        };
        for (const Variant& variant : variants) {
            for (int threads : {1, 2}) {
                RegisterRun("BM_Refine/" + std::string(variant.name) + "/" + suffix,
                            {variant.program, spec, level, out}, threads, out, variant.tunables);
            }
        }
    }
}

} // namespace

int main(int argc, char** argv) {
    isubd::io::WriteMesh(ScanPath(), isubd_bench::ScanMesh());
    isubd::io::WriteMesh(CarPath(), isubd_bench::CarSizedMesh());
    Register();
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    std::remove(ScanPath().c_str());
    std::remove(CarPath().c_str());
    return 0;
}
