// isubd-viewer: shows a mesh refined by an isubd scheme, in a GLFW window or headless
// through OSMesa or EGL (--offscreen, --gl). Every failure is one line on stderr and a non-zero
// exit.

#include "camera.h"
#include "gpuEvaluation.h"
#include "isubd/tools/commandLine.h"
#include "isubd/tools/names.h"
#include "isubd/tools/schemeOptions.h"
#include "offscreen.h"
#include "renderer.h"
#include "viewerModel.h"
#include "window.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace isubd;

struct ViewerCliOptions {
    viewer::ViewerSettings settings;
    std::string evaluator = "isubd", offscreen, size = "800x600", camera, up = "y",
                shading = "smooth", screenshot, normals = "limit", gl = "osmesa";
    double tensionScale = 1;
    bool cage = false, wireframe = false, animate = false;
    int stripes = 16, frames = 0;
};

// "WxH", each 16..8192 (no square shorthand: a size is always written in full).
void ParseSize(const std::string& text, int& width, int& height) {
    int size[2] = {0, 0};
    if (text.find('x') != std::string::npos) {
        tools::ParsePair("--size", text, size);
    }
    if (size[0] < 16 || size[0] > 8192 || size[1] < 16 || size[1] > 8192) {
        throw std::invalid_argument("--size '" + text + "': expected WxH, each 16..8192");
    }
    width = size[0];
    height = size[1];
}

int Run(ViewerCliOptions& o) {
    viewer::ViewerSettings& settings = o.settings;
    if (settings.job.levels < 0 || settings.job.levels > 12) {
        throw std::invalid_argument("--levels " + std::to_string(settings.job.levels) +
                                    " out of range (0..12)");
    }
    if (!(o.tensionScale > 0) || !std::isfinite(o.tensionScale)) {
        throw std::invalid_argument("--tension-scale must be positive");
    }
    if (o.stripes < 1 || o.stripes > 256) {
        throw std::invalid_argument("--stripes " + std::to_string(o.stripes) +
                                    " out of range (1..256)");
    }
    settings.tensionPercent = int(std::lround(o.tensionScale * 100));
    viewer::GpuEvaluatorKind gpu = viewer::GpuEvaluatorKind::GLCompute;
    const bool onGpu = viewer::ParseGpuEvaluator(o.evaluator, gpu);
    if (!onGpu) {
        const osd::EvaluatorKind* cpu = tools::GetEvaluatorNames().Find(o.evaluator);
        if (!cpu) { // the message lists both tables' names
            std::vector<std::string> names = tools::GetEvaluatorNames().GetNames();
            for (const std::string& name : viewer::GetGpuEvaluatorNames()) {
                names.push_back(name);
            }
            throw std::invalid_argument("--evaluator: " +
                                        tools::GetUnknownNameMessage(o.evaluator, names));
        }
        settings.evaluator = *cpu;
    }
    const viewer::HeadlessBackend backend = viewer::ParseHeadlessBackend(o.gl);
    settings.normals = viewer::ParseNormalSource(o.normals);
    viewer::RenderSettings render;
    render.shading = viewer::ParseShading(o.shading);
    render.cage = o.cage;
    render.wireframe = o.wireframe;
    render.stripes = o.stripes;
    int width = 0, height = 0;
    ParseSize(o.size, width, height);
    viewer::Camera camera;
    camera.up = viewer::ParseUpAxis(o.up);
    if (!o.camera.empty()) {
        viewer::ParseCamera(o.camera, camera);
    }

    if (onGpu && (o.offscreen.empty() || backend != viewer::HeadlessBackend::Egl)) {
        // Osd's GL evaluators load OpenGL through dlopen("libGL.so.1") (glvnd), which
        // dispatches to EGL contexts, never to OSMesa's.
        throw std::invalid_argument(
            std::string("--evaluator ") + o.evaluator +
            " needs --offscreen OUT.png --gl egl (libosdGPU cannot "
            "see an OSMesa context" +
            (o.offscreen.empty() ? "; the window evaluates on the CPU)" : ")"));
    }
    if (o.offscreen.empty()) {
        viewer::WindowOptions window;
        window.width = width;
        window.height = height;
        window.frames = o.frames;
        window.screenshot = o.screenshot;
        window.animate = o.animate;
        return viewer::RunWindow(settings, render, camera, window);
    }

    viewer::ViewerModel model;
    model.Build(settings); // before the context: a bad mesh needs no OpenGL to be refused
    if (o.animate) {
        model.Deform(0.25);
    }
    const bool gpuTable = onGpu && (model.GetStencilTable() || model.GetLimitStencilTable());
    double ms = gpuTable ? 0 : model.Evaluate(settings.evaluator);
    Eigen::Vector3d lo, hi;
    model.GetBounds(lo, hi);
    camera.Frame(lo, hi);

    viewer::OffscreenContext context(width, height, backend);
    viewer::Renderer renderer;
    renderer.UploadTopology(model);
    std::unique_ptr<viewer::GpuEvaluation> evaluation;
    if (gpuTable) {
        evaluation = std::make_unique<viewer::GpuEvaluation>(
            gpu, model.GetStencilTable(), model.GetLimitStencilTable(),
            int(model.GetCagePositions().size() / 3));
        context.BindFramebuffer(); // Osd::GLXFBEvaluator draws
        const auto start = std::chrono::steady_clock::now();
        evaluation->Evaluate(model.GetCagePositions());
        viewer::GpuEvaluation::Finish();
        ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                 .count();
        renderer.UseGpuBuffers(model, evaluation->GetPositionBuffer(), evaluation->GetDuBuffer(),
                               evaluation->GetDvBuffer());
    } else {
        renderer.UploadPositions(model);
    }
    context.BindFramebuffer();
    renderer.Draw(camera, width, height, render);
    viewer::WritePng(o.offscreen, context.ReadImage());
    std::cerr << "isubd-viewer: " << viewer::DescribeScheme(settings) << ", level "
              << model.GetLevel() << ", " << model.GetNumFaces() << " faces, evaluated in " << ms
              << " ms ("
              << (onGpu ? viewer::GetGpuEvaluatorName(gpu)
                        : osd::GetEvaluatorName(settings.evaluator))
              << "); wrote " << o.offscreen << " (" << width << "x" << height << ", "
              << viewer::GetHeadlessBackendName(backend) << ", "
              << viewer::GetShadingName(render.shading) << ", normals "
              << viewer::GetNormalSourceName(model.GetNormalSource()) << ")\n";
    return 0;
}

int RunViewer(int argc, char** argv) {
    std::string names;
    for (const std::string& name : stencils::GetSchemeNames()) {
        names += (names.empty() ? "" : ", ") + name;
    }
    CLI::App app{"isubd-viewer: a mesh refined by an isubd scheme (" + names +
                 "), in a window or headless (--offscreen, OSMesa or EGL, no display needed)"};
    ViewerCliOptions o;
    o.settings.job.levels = 3;
    o.settings.job.scheme.scheme = "kobbelt"; // the viewer shows any mesh by default
    o.settings.job.AddTo(app);
    app.add_option("--evaluator", o.evaluator,
                   "isubd, osd-cpu, osd-omp or far; headless with --gl egl also osd-glcompute "
                   "or osd-glxfb (Osd's GL evaluators, drawn from without read-back)")
        ->capture_default_str();
    app.add_option("--tension-scale", o.tensionScale,
                   "multiply the scheme's tensions (lagrange A_s, kobbelt omega); keys T/shift-T")
        ->capture_default_str();
    app.add_option("--offscreen", o.offscreen, "render one image to this PNG and exit (headless)");
    app.add_option("--gl", o.gl,
                   "headless back end: osmesa or egl (Mesa's surfaceless platform, no display)")
        ->capture_default_str();
    app.add_option("--size", o.size, "image or window size WxH")->capture_default_str();
    app.add_option("--camera", o.camera,
                   "azimuth,elevation,distance (degrees about the --up axis, bounding-box "
                   "radii); default 30,25,3.3");
    app.add_option("--up", o.up, "the mesh's up axis, y (most OBJ files) or z")
        ->capture_default_str();
    app.add_option("--shading", o.shading, "smooth, isophote or none")->capture_default_str();
    app.add_option("--normals", o.normals,
                   "limit (the limit surface's, from a limit stencil table) or faces (the "
                   "refined mesh's); the control mesh always takes its faces'")
        ->capture_default_str();
    app.add_option("--stripes", o.stripes, "isophote stripes over 180 degrees")
        ->capture_default_str();
    app.add_flag("--cage", o.cage, "draw the control cage");
    app.add_option("--scatter", o.settings.scatter,
                   "draw this many points scattered at random on the limit surface (limit "
                   "stencils at ptex locations, as OpenSubdiv's glEvalLimit)")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--scatter-seed", o.settings.scatterSeed, "the scattered points' seed")
        ->capture_default_str();
    app.add_flag("--wireframe", o.wireframe, "draw the refined mesh's edges");
    app.add_flag("--animate", o.animate, "move the control points (window: until key A)");
    app.add_option("--frames", o.frames, "window: render this many frames, then exit");
    app.add_option("--screenshot", o.screenshot, "window: where key P or --frames saves a PNG");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) {
            return app.exit(e);
        }
        std::cerr << "isubd-viewer: error: " << e.what() << " (see isubd-viewer --help)\n";
        return 2;
    }
    try {
        o.settings.job.scheme.CheckGiven(app);
        return Run(o);
    } catch (const std::exception& e) {
        std::cerr << "isubd-viewer: error: " << e.what() << "\n";
        // A usage error exits as a parse error does.
        return dynamic_cast<const tools::UsageError*>(&e) ? 2 : 1;
    }
}

} // namespace

int main(int argc, char** argv) {
    return isubd::tools::RunMain("isubd-viewer", RunViewer, argc, argv);
}
