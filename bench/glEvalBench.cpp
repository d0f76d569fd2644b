// Per-frame evaluation of one stencil table: Osd::GLComputeEvaluator under EGL (the
// control points uploaded, the table applied, glFinish) against isubd's CPU evaluator and
// Osd::CpuEvaluator, in the same run. On a machine without a GPU, EGL's surfaceless
// platform runs llvmpipe, a CPU rasteriser: the GL figures are not a GPU's
// (docs/performance.md).

#include "gpuEvaluation.h"
#include "offscreen.h"
#include "viewerModel.h"

#include "isubd/osd/evaluator.h"

#include <benchmark/benchmark.h>

#include <memory>
#include <string>

namespace {

using namespace isubd;

// The viewer's model of closed-valences-1k (1,056 faces) at `level`: the vertex table with
// face normals, the limit table (positions, du, dv) with limit normals.
viewer::ViewerModel& GetModel(int level, bool limit) {
    static std::unique_ptr<viewer::ViewerModel> models[2][5];
    std::unique_ptr<viewer::ViewerModel>& m = models[limit][level];
    if (!m) {
        viewer::ViewerSettings s;
        s.job.input = std::string(ISUBD_ASSETS) + "/closed-valences-1k.obj";
        s.job.scheme.scheme = "kobbelt";
        s.job.levels = level;
        s.normals = limit ? viewer::NormalSource::Limit : viewer::NormalSource::Faces;
        m = std::make_unique<viewer::ViewerModel>();
        m->Build(s);
        m->Deform(0.3);
    }
    return *m;
}

viewer::OffscreenContext& GetContext() {
    static viewer::OffscreenContext context(64, 64, viewer::HeadlessBackend::Egl);
    context.BindFramebuffer(); // Osd::GLXFBEvaluator draws: no default framebuffer here
    return context;
}

void SetCounters(benchmark::State& state, const viewer::ViewerModel& m) {
    const std::size_t vertices = m.GetPositions().size() / 3;
    state.counters["vertices"] = double(vertices);
    state.SetItemsProcessed(state.iterations() * std::int64_t(vertices));
}

void BM_Cpu(benchmark::State& state, osd::EvaluatorKind kind) {
    const int level = int(state.range(0));
    const bool limit = state.range(1) != 0;
    viewer::ViewerModel& m = GetModel(level, limit);
    const std::vector<float>& control = m.GetCagePositions();
    std::vector<float> out;
    osd::StencilTableEvaluation* evaluation = nullptr;
    std::unique_ptr<osd::StencilTableEvaluation> kept;
    if (!limit) {
        kept = std::make_unique<osd::StencilTableEvaluation>(*m.GetStencilTable());
        evaluation = kept.get();
    }
    for (auto _ : state) {
        if (evaluation) {
            evaluation->Evaluate(kind, control, out);
            benchmark::DoNotOptimize(out.data());
        } else {
            osd::LimitEvaluation e =
                osd::EvaluateLimitStencils(*m.GetLimitStencilTable(), kind, control);
            benchmark::DoNotOptimize(e.positions.data());
        }
    }
    m.Evaluate(kind);
    SetCounters(state, m);
}

void BM_Gpu(benchmark::State& state, viewer::GpuEvaluatorKind kind) {
    GetContext();
    const int level = int(state.range(0));
    const bool limit = state.range(1) != 0;
    viewer::ViewerModel& m = GetModel(level, limit);
    const std::vector<float>& control = m.GetCagePositions();
    viewer::GpuEvaluation gpu(kind, m.GetStencilTable(), m.GetLimitStencilTable(),
                              int(control.size() / 3));
    gpu.Evaluate(control); // compiles and warms up
    viewer::GpuEvaluation::Finish();
    for (auto _ : state) {
        gpu.Evaluate(control);
        viewer::GpuEvaluation::Finish();
    }
    m.Evaluate(osd::EvaluatorKind::Isubd);
    SetCounters(state, m);
}

void Args(benchmark::internal::Benchmark* b) {
    for (int limit : {0, 1}) {
        for (int level : {2, 3}) {
            b->Args({level, limit});
        }
    }
    // Wall time: llvmpipe works in threads of its own, which CPU time would not count.
    b->ArgNames({"level", "limit"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK_CAPTURE(BM_Cpu, isubd, osd::EvaluatorKind::Isubd)->Apply(Args);
BENCHMARK_CAPTURE(BM_Cpu, osd_cpu, osd::EvaluatorKind::OsdCpu)->Apply(Args);
BENCHMARK_CAPTURE(BM_Gpu, osd_glcompute, viewer::GpuEvaluatorKind::GLCompute)->Apply(Args);
BENCHMARK_CAPTURE(BM_Gpu, osd_glxfb, viewer::GpuEvaluatorKind::GLXFB)->Apply(Args);

} // namespace

BENCHMARK_MAIN();
