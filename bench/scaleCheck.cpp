// Scale check (a benchmark-style program, not a unit test): builds the stencil tables of
// large generated grids and checks that the factory's memory estimate holds.
//
//   - a 1000 x 1000 quad grid (1,000,000 faces) refined one level, and a 100 x 100 grid
//     (10,000 faces) to level 4, by lagrange (binary 4-point) and kobbelt, each within the
//     default memory limit (4 GiB);
//   - the process's peak resident set (getrusage ru_maxrss) stays within 1.5 x the
//     estimate of StencilTableFactory::EstimateMemory;
//   - Kobbelt on two meshes with irregular vertices (assets/closed-valences*.obj) to level 5;
//   - a request over the limit (a 1,000,000-face grid to level 3; the 10,000-face level-4
//     case with a limit just below its estimate) is refused up front: at once, with a
//     clear message, without the memory growing.
//
// Each case runs in a forked child, so that the peaks of earlier cases do not mask later
// ones. Prints a table (docs/reliability.md has one); exits 1 if any check fails.
// Usage: isubd_scale_check [--quick]   (--quick: without the 1,000,000-face cases)

#include "isubd/far/oneShotRefinement.h"
#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/shapes.h"
#include "isubd/stencils/schemeRegistry.h"
#include "isubd/tools/tableJob.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr double kMaxRatio = 1.5;

struct Case {
    const char* scheme;
    int size; // grid of size x size quads
    int levels;
    bool refuse; // must be refused: over the default limit, or else run with a limit just
                 // below the estimate
    const char* mesh = nullptr; // an asset instead of the grid (irregular vertices)
    bool oneShot = false;       // refined directly (far::RefineOneShot), no table
};

isubd::io::PolygonMesh GetMesh(const Case& c) {
    return c.mesh ? isubd::io::ReadMesh(std::string(ISUBD_ASSETS) + "/" + c.mesh)
                  : isubd::io::CreateGrid(c.size, c.size);
}

// What a child reports back through its pipe.
struct Report {
    bool ok;
    double seconds;
    std::uint64_t estimate, peak, stencils, weights, faces;
    char message[240];
};

std::uint64_t PeakRssBytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024; // Linux: kilobytes
}

// Times `work` (which fills r's counts and returns its message), expecting a refusal
// (std::length_error, before any work) exactly when the case says so; then the peak memory.
template <class WORK>
void Measure(const Case& c, Report& r, WORK work) {
    const auto start = std::chrono::steady_clock::now();
    try {
        const std::string message = work();
        r.ok = !c.refuse;
        std::snprintf(r.message, sizeof r.message, "%s",
                      c.refuse ? "not refused" : message.c_str());
    } catch (const std::length_error& e) {
        r.ok = c.refuse;
        std::snprintf(r.message, sizeof r.message, "%s", e.what());
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.peak = PeakRssBytes();
}

// One-shot refinement: the positions level by level, two levels at a time.
void RunOneShot(const Case& c, const isubd::io::PolygonMesh& mesh, isubd::far::Refiner& refiner,
                Report& r) {
    isubd::far::OneShotOptions options; // the CLI's default: 3/4 of the physical memory
    options.maxLevel = c.levels;
    options.memoryLimit = isubd::tools::GetDefaultMemoryLimit();
    r.estimate = isubd::far::EstimateOneShotMemory(refiner, c.levels);
    if (c.refuse && r.estimate <= options.memoryLimit) {
        options.memoryLimit = r.estimate - 1;
    }
    Measure(c, r, [&] {
        const std::vector<isubd::stencils::Point3d> points =
            isubd::far::RefineOneShot(refiner, mesh.points, options);
        const std::vector<int> faces =
            isubd::far::internal::RefinerAccess::TakeLastLevelMesh(refiner)
                .faceVertices;      // what a writer gets
        r.stencils = points.size(); // vertices, in the stencils column
        return "refined, one shot (" + std::to_string(faces.size() / 4) + " faces)";
    });
}

// A factorized table of the last level: refinement and the factory, timed (a refusal must
// come before any work).
void RunTable(const Case& c, isubd::far::Refiner& refiner, Report& r) {
    isubd::far::StencilTableFactory::Options options; // the CLI's: last level, 4 GiB
    options.maxLevel = c.levels;
    options.generateIntermediateLevels = false;
    r.estimate = isubd::far::StencilTableFactory::EstimateMemory(refiner, options);
    if (c.refuse && r.estimate <= options.memoryLimit) {
        options.memoryLimit = r.estimate - 1;
    }
    Measure(c, r, [&] {
        isubd::far::StencilTableFactory::CheckMemory(refiner, options);
        refiner.RefineUniform(options.maxLevel);
        const auto result = isubd::far::StencilTableFactory::Create(refiner, options);
        r.stencils = static_cast<std::uint64_t>(result.table->GetNumStencils());
        r.weights = result.table->GetNumWeights();
        return std::string("built");
    });
}

Report Run(const Case& c) {
    Report r{};
    isubd::stencils::SchemeOptions o;
    o.name = c.scheme;
    const std::unique_ptr<isubd::stencils::Scheme> scheme = isubd::stencils::CreateScheme(o);
    const isubd::io::PolygonMesh mesh = GetMesh(c);
    r.faces = mesh.GetNumFaces();
    const std::unique_ptr<isubd::far::Refiner> refiner =
        isubd::far::Refiner::Create(*scheme, mesh.topology);
    if (c.oneShot) {
        RunOneShot(c, mesh, *refiner, r);
    } else {
        RunTable(c, *refiner, r);
    }
    return r;
}

// Runs the case in a child process and reads its report.
bool RunInChild(const Case& c, Report& r) {
    int fds[2];
    if (pipe(fds) != 0) {
        return false;
    }
    const pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        Report report{};
        try {
            report = Run(c);
        } catch (const std::exception& e) {
            std::snprintf(report.message, sizeof report.message, "error: %s", e.what());
        }
        const bool written = write(fds[1], &report, sizeof report) == sizeof report;
        _exit(written ? 0 : 1);
    }
    close(fds[1]);
    const bool read = pid > 0 && ::read(fds[0], &r, sizeof r) == sizeof r;
    close(fds[0]);
    int status = 0;
    return pid > 0 && waitpid(pid, &status, 0) == pid && WIFEXITED(status) &&
           WEXITSTATUS(status) == 0 && read;
}

double MiB(std::uint64_t bytes) {
    return static_cast<double>(bytes) / (1 << 20);
}

} // namespace

int main(int argc, char** argv) {
    const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
    std::vector<Case> cases = {
        {"lagrange", 100, 4, false},
        {"kobbelt", 100, 4, false},
        {"lagrange", 1000, 1, false},
        {"kobbelt", 1000, 1, false},
        {"lagrange", 1000, 3, true},
        {"kobbelt", 100, 4, true},
        // Irregular vertices (valences 3 to 8) make larger Kobbelt stencils than a grid's.
        {"kobbelt", 0, 5, false, "closed-valences-1k.obj"},
        {"kobbelt", 0, 5, false, "closed-valences.obj"},
        // One shot (isubd refine's default): 1M quads to level 3 is 64M faces; level 5 is
        // over the limit.
        {"kobbelt", 1000, 3, false, nullptr, true},
        {"kobbelt", 1000, 5, true, nullptr, true},
        {"kobbelt", 0, 5, false, "closed-valences-1k.obj", true},
    };
    if (quick) {
        cases.erase(cases.begin() + 8, cases.begin() + 10); // no 1M-face cases
        cases.erase(cases.begin() + 2, cases.begin() + 5);
    }
    std::printf("%-9s %-22s %9s %6s %11s %12s %9s %12s %12s %6s  %s\n", "scheme", "mesh", "faces",
                "levels", "stencils", "weights", "seconds", "estimate MiB", "peak MiB", "ratio",
                "result");
    int failures = 0;
    for (const Case& c : cases) {
        Report r{};
        if (!RunInChild(c, r)) {
            std::printf("%-9s %-22s %6d: the child process failed\n", c.scheme,
                        c.mesh ? c.mesh : "grid", c.levels);
            ++failures;
            continue;
        }
        const double ratio = static_cast<double>(r.peak) / static_cast<double>(r.estimate);
        // A refusal must be quick and must not have allocated the table.
        const bool withinEstimate = c.refuse ? r.peak < r.estimate / 2 : ratio <= kMaxRatio;
        const bool ok = r.ok && withinEstimate && (!c.refuse || r.seconds < 0.1);
        failures += ok ? 0 : 1;
        std::printf("%-9s %-22s %9llu %6d %11llu %12llu %9.2f %12.1f %12.1f %6.2f  %s%s\n",
                    c.oneShot ? "kob-1shot" : c.scheme, c.mesh ? c.mesh : "grid",
                    static_cast<unsigned long long>(r.faces), c.levels,
                    static_cast<unsigned long long>(r.stencils),
                    static_cast<unsigned long long>(r.weights), r.seconds, MiB(r.estimate),
                    MiB(r.peak), ratio, ok ? "" : "FAILED: ", r.message);
    }
    std::printf("scale check: %zu case(s), %d failed (peak RSS limit %.1f x the estimate)\n",
                cases.size(), failures, kMaxRatio);
    return failures == 0 ? 0 : 1;
}
