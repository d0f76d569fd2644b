// Thread safety: reading meshes and building stencil tables for several meshes at once,
// and evaluating one table from several threads at once, give bitwise the results of the
// same work done sequentially. Built and run under ThreadSanitizer by run_tests.sh (with
// OMP_NUM_THREADS=1: libgomp is not instrumented, so the concurrency there comes from
// these std::threads alone; docs/reliability.md says why and what that leaves out).

#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/far/refiner.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/polygonMesh.h"
#include "isubd/io/shapes.h"
#include "isubd/osd/stencilEvaluator.h"
#include "isubd/stencils/kobbelt.h"
#include "isubd/stencils/scheme.h"

#include "testHelpers.h"

#include <opensubdiv/osd/cpuEvaluator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

using isubd::far::StencilTable;
using isubd::test::Asset;
using isubd::test::BuildTables;
using isubd::test::CreateScheme;
using OpenSubdiv::Osd::BufferDescriptor;

namespace {

#if defined(__SANITIZE_THREAD__)
constexpr bool kUnderTsan = true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
constexpr bool kUnderTsan = true;
#else
constexpr bool kUnderTsan = false;
#endif
#else
constexpr bool kUnderTsan = false;
#endif

// One job: a mesh (file or generator spec), a scheme and a number of levels.
struct Job {
    std::string input;
    std::string scheme;
    int arity;
    int levels;
};

// Reads, validates, refines and builds: the whole path a tool takes.
std::unique_ptr<StencilTable> Build(const Job& job) {
    std::unique_ptr<isubd::stencils::Scheme> scheme = CreateScheme(job.scheme, job.arity);
    std::unique_ptr<isubd::far::Refiner> refiner =
        isubd::far::Refiner::Create(*scheme, isubd::io::ReadMesh(job.input).topology);
    isubd::far::StencilTableFactory::Options options;
    options.maxLevel = job.levels;
    options.generateIntermediateLevels = false;
    return std::move(BuildTables(*refiner, options).table);
}

template <class T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void ExpectSameTable(const StencilTable& a, const StencilTable& b, const std::string& what) {
    EXPECT_EQ(a.GetNumStencils(), b.GetNumStencils()) << what;
    EXPECT_TRUE(SameBits(a.GetSizes(), b.GetSizes())) << what;
    EXPECT_TRUE(SameBits(a.GetOffsets(), b.GetOffsets())) << what;
    EXPECT_TRUE(SameBits(a.GetControlIndices(), b.GetControlIndices())) << what;
    // Only the weights in use: Far's weight array may hold more.
    const std::size_t n = a.GetNumWeights();
    ASSERT_EQ(n, b.GetNumWeights()) << what;
    EXPECT_EQ(std::memcmp(a.GetWeights().data(), b.GetWeights().data(), n * sizeof(float)), 0)
        << what;
}

// Runs every task on a thread of its own, all at once.
void RunConcurrently(const std::vector<std::function<void()>>& tasks) {
    std::vector<std::thread> threads;
    threads.reserve(tasks.size());
    for (const auto& task : tasks) {
        threads.emplace_back(task);
    }
    for (std::thread& t : threads) {
        t.join();
    }
}

// Meshes in every reader (OBJ with tags, PLY and OFF through OpenMesh, generators), both
// schemes, quads and split polygons.
std::vector<Job> Jobs(const std::string& dir) {
    return {
        {"grid:16x12", "lagrange", 2, 3},
        {"torus:9x6", "lagrange", 3, 2},
        {Asset("closed-valences.obj"), "kobbelt", 2, 2},
        {Asset("creased-grid.obj"), "kobbelt", 2, 2},
        {Asset("prism-mixed.obj"), "kobbelt", 2, 2},
        {dir + "/torus.ply", "kobbelt", 2, 2},
        {dir + "/grid.off", "lagrange", 2, 2},
    };
}

class ThreadSafety : public ::testing::Test {
protected:
    void SetUp() override {
        _dir = ::testing::TempDir() + "isubd-threads-" + std::to_string(getpid());
        std::filesystem::create_directories(_dir);
        isubd::io::WriteMesh(_dir + "/torus.ply", isubd::io::CreateTorus(8, 6));
        isubd::io::WriteMesh(_dir + "/grid.off", isubd::io::CreateGrid(9, 7));
    }
    void TearDown() override { std::filesystem::remove_all(_dir); }
    std::string _dir;
};

} // namespace

TEST_F(ThreadSafety, ConcurrentBuildsMatchSequentialBuilds) {
    const std::vector<Job> jobs = Jobs(_dir);
    std::vector<std::unique_ptr<StencilTable>> sequential;
    sequential.reserve(jobs.size());
    for (const Job& job : jobs) {
        sequential.push_back(Build(job));
    }
    // Every job twice at once, so that equal work also overlaps.
    constexpr int kCopies = 2;
    std::vector<std::unique_ptr<StencilTable>> concurrent(kCopies * jobs.size());
    std::vector<std::function<void()>> tasks;
    for (std::size_t i = 0; i < concurrent.size(); ++i) {
        tasks.emplace_back([&, i] { concurrent[i] = Build(jobs[i % jobs.size()]); });
    }
    RunConcurrently(tasks);
    for (std::size_t i = 0; i < concurrent.size(); ++i) {
        const Job& job = jobs[i % jobs.size()];
        ASSERT_NE(concurrent[i], nullptr);
        ExpectSameTable(*sequential[i % jobs.size()], *concurrent[i], job.input + " " + job.scheme);
    }
    // Not trivially equal: the tables are real refinements.
    EXPECT_EQ(sequential[0]->GetNumStencils(), (8 * 16 + 1) * (8 * 12 + 1));
    EXPECT_EQ(sequential[0]->GetNumControlVertices(), 17 * 13);
}

TEST_F(ThreadSafety, ConcurrentEvaluationsOfOneTableMatchSequential) {
    const std::unique_ptr<StencilTable> table =
        Build({Asset("closed-valences.obj"), "kobbelt", 2, 3});
    const int numControl = table->GetNumControlVertices();
    const int numStencils = table->GetNumStencils();
    ASSERT_GT(numStencils, 4096); // large enough for the evaluator's threaded path
    std::vector<float> src(4 * static_cast<std::size_t>(numControl));
    for (std::size_t i = 0; i < src.size(); ++i) {
        src[i] = static_cast<float>(std::sin(0.37 * static_cast<double>(i)));
    }
    // Each evaluator on xyz (stride 4, so that both the 3- and 4-float kernels run) and
    // xyzw. Under TSan the evaluator stays on one OpenMP thread (libgomp is opaque to it).
    const int innerThreads = kUnderTsan ? 1 : 2;
    struct Eval {
        std::string name;
        std::function<void(std::vector<float>&)> run;
    };
    std::vector<Eval> evals;
    for (int length : {3, 4}) {
        const BufferDescriptor desc(0, length, 4);
        evals.push_back({"isubd/" + std::to_string(length), [&, desc](std::vector<float>& dst) {
                             ASSERT_TRUE(isubd::osd::StencilEvaluator::EvalStencils(
                                 src.data(), desc, dst.data(), desc, &table->GetSizes()[0],
                                 &table->GetOffsets()[0], &table->GetControlIndices()[0],
                                 &table->GetWeights()[0], 0, numStencils, innerThreads));
                         }});
        evals.push_back({"osd-cpu/" + std::to_string(length), [&, desc](std::vector<float>& dst) {
                             ASSERT_TRUE(OpenSubdiv::Osd::CpuEvaluator::EvalStencils(
                                 src.data(), desc, dst.data(), desc, &table->GetSizes()[0],
                                 &table->GetOffsets()[0], &table->GetControlIndices()[0],
                                 &table->GetWeights()[0], 0, numStencils));
                         }});
    }
    const std::size_t outSize = 4 * static_cast<std::size_t>(numStencils);
    std::vector<std::vector<float>> sequential(evals.size(), std::vector<float>(outSize, 0.0f));
    for (std::size_t e = 0; e < evals.size(); ++e) {
        evals[e].run(sequential[e]);
    }
    // Three threads per evaluator, all at once, each into its own buffer.
    constexpr int kThreadsPerEval = 3;
    std::vector<std::vector<float>> concurrent(kThreadsPerEval * evals.size(),
                                               std::vector<float>(outSize, 0.0f));
    std::vector<std::function<void()>> tasks;
    for (std::size_t i = 0; i < concurrent.size(); ++i) {
        tasks.emplace_back([&, i] { evals[i % evals.size()].run(concurrent[i]); });
    }
    RunConcurrently(tasks);
    for (std::size_t i = 0; i < concurrent.size(); ++i) {
        EXPECT_TRUE(SameBits(sequential[i % evals.size()], concurrent[i]))
            << evals[i % evals.size()].name;
    }
    // isubd's and Osd's results agree up to the order of the sums; Kobbelt interpolates,
    // so the first stencil (control vertex 0's child) gives back control vertex 0.
    for (std::size_t k = 0; k < outSize; ++k) {
        ASSERT_NEAR(sequential[0][k], sequential[1][k], 1e-5) << k;
        ASSERT_NEAR(sequential[2][k], sequential[3][k], 1e-5) << k;
    }
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(sequential[2][i], src[i], 1e-6) << i;
    }
}

// Copies of one Kobbelt scheme share the fan masks they derive on first use (behind a
// mutex): limit tables built at once from copies of a fresh scheme equal a sequential one.
TEST_F(ThreadSafety, ConcurrentLimitTablesShareTheFanMasks) {
    const isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset("closed-valences.obj"));
    auto build = [&](const isubd::stencils::Scheme& scheme) {
        auto refiner = isubd::far::Refiner::Create(scheme, mesh.topology);
        isubd::far::LimitStencilTableFactory::Options options;
        options.maxLevel = 2;
        return isubd::far::LimitStencilTableFactory::Create(*refiner, options);
    };
    const auto sequential = build(isubd::stencils::Kobbelt(1.0));
    const isubd::stencils::Kobbelt shared(1.0); // its fan masks not derived yet
    std::vector<isubd::far::LimitStencilTableFactory::Result> results(4);
    std::vector<std::function<void()>> tasks;
    tasks.reserve(results.size());
    for (auto& result : results) {
        tasks.emplace_back([&build, &shared, &result] { result = build(shared); });
    }
    RunConcurrently(tasks);
    for (const auto& r : results) {
        ASSERT_NE(r.table, nullptr);
        EXPECT_EQ(r.table->GetControlIndices(), sequential.table->GetControlIndices());
        EXPECT_EQ(r.table->GetDuWeights(), sequential.table->GetDuWeights());
        EXPECT_EQ(r.table->GetDvWeights(), sequential.table->GetDvWeights());
        EXPECT_EQ(r.numExact, sequential.numExact);
    }
}
