#include <glad/gl.h> // before GLFW, which must not include a GL header itself

#include "window.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace isubd {
namespace viewer {

namespace {

std::string glfwErrorText;

void OnGlfwError(int, const char* description) {
    glfwErrorText = description;
}

struct SchemePreset {
    const char* scheme;
    const char* arity;
    const char* points;
};

// What key S cycles through. Lagrange presets need a regular quad grid; on other meshes
// they fail with the refiner's message and the viewer keeps the current scheme.
const SchemePreset kPresets[] = {
    {"kobbelt", "2", "4"},    {"lagrange", "2", "4"}, {"lagrange", "3", "4"},
    {"lagrange", "2", "6"},   {"lagrange", "3", "6"}, {"lagrange", "4", "4"},
    {"lagrange", "2x3", "4"},
};
constexpr int kNumPresets = int(sizeof kPresets / sizeof kPresets[0]);

const osd::EvaluatorKind kEvaluators[] = {osd::EvaluatorKind::Isubd, osd::EvaluatorKind::OsdCpu,
                                          osd::EvaluatorKind::OsdOmp,
                                          osd::EvaluatorKind::FarUpdateValues};

const char* const kHelp =
    "isubd-viewer keys: Up/Down level, S/shift-S scheme, T/shift-T tension +-10%, C cage, "
    "W wireframe, H shading (smooth, isophote, none), N normals (limit, faces), E evaluator, "
    "A animate control points, "
    "R reset camera, P screenshot, Esc quit. Mouse: left orbit, right or middle pan, wheel "
    "zoom.\n";

struct WindowState {
    ViewerSettings settings;
    RenderSettings render;
    Camera camera, initialCamera;
    WindowOptions options;
    ViewerModel model;
    Renderer* renderer = nullptr;
    bool animate = false, rebuild = false, saveScreenshot = false;
    int screenshotCount = 0;
    double animationStart = 0;
    std::string error;
    double lastX = 0, lastY = 0;
    int dragButton = -1;
};

int FindPreset(const ViewerSettings& s) {
    for (int i = 0; i < kNumPresets; ++i) {
        if (s.job.scheme.scheme == kPresets[i].scheme &&
            (s.job.scheme.scheme == "kobbelt" || (s.job.scheme.arity == kPresets[i].arity &&
                                                  s.job.scheme.points == kPresets[i].points))) {
            return i;
        }
    }
    return -1;
}

// Applies a change of settings; on failure keeps the shown model and reports why.
void Rebuild(WindowState& state, const ViewerSettings& next) {
    try {
        state.model.Build(next);
        state.settings = next;
        state.error.clear();
        state.renderer->UploadTopology(state.model);
    } catch (const std::exception& e) {
        state.error = e.what();
        std::cerr << "isubd-viewer: " << e.what() << "\n";
    }
}

void OnKey(GLFWwindow* window, int key, int, int action, int mods) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT) {
        return;
    }
    auto& state = *static_cast<WindowState*>(glfwGetWindowUserPointer(window));
    ViewerSettings next = state.settings;
    const bool shift = (mods & GLFW_MOD_SHIFT) != 0;
    switch (key) {
    case GLFW_KEY_ESCAPE:
    case GLFW_KEY_Q:
        glfwSetWindowShouldClose(window, GLFW_TRUE);
        return;
    case GLFW_KEY_UP:
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
        next.job.levels += 1;
        break;
    case GLFW_KEY_DOWN:
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
        if (next.job.levels == 0) {
            return;
        }
        next.job.levels -= 1;
        break;
    case GLFW_KEY_S: {
        const int current = FindPreset(next);
        const int i = ((current < 0 ? 0 : current + (shift ? -1 : 1)) + kNumPresets) % kNumPresets;
        next.job.scheme.scheme = kPresets[i].scheme;
        next.job.scheme.arity = kPresets[i].arity;
        next.job.scheme.points = kPresets[i].points;
        next.job.scheme.tensions.clear();
        next.job.scheme.tensionsV.clear();
        break;
    }
    case GLFW_KEY_T:
        next.tensionPercent += shift ? -10 : 10;
        if (next.tensionPercent < 10) {
            return;
        }
        break;
    case GLFW_KEY_E: {
        int i = 0;
        while (kEvaluators[i] != next.evaluator) {
            ++i;
        }
        state.settings.evaluator = kEvaluators[(i + 1) % 4];
        return;
    }
    case GLFW_KEY_C:
        state.render.cage = !state.render.cage;
        return;
    case GLFW_KEY_W:
        state.render.wireframe = !state.render.wireframe;
        return;
    case GLFW_KEY_N:
        next.normals =
            next.normals == NormalSource::Limit ? NormalSource::Faces : NormalSource::Limit;
        break;
    case GLFW_KEY_H:
        state.render.shading = state.render.shading == Shading::Smooth     ? Shading::Isophote
                               : state.render.shading == Shading::Isophote ? Shading::None
                                                                           : Shading::Smooth;
        return;
    case GLFW_KEY_A:
        state.animate = !state.animate;
        state.animationStart = glfwGetTime();
        if (!state.animate) {
            state.model.Deform(0);
        }
        return;
    case GLFW_KEY_R:
        state.camera = state.initialCamera;
        return;
    case GLFW_KEY_P:
        state.saveScreenshot = true;
        return;
    default:
        return;
    }
    Rebuild(state, next);
    if (state.animate) {
        state.animationStart = glfwGetTime();
    }
}

void OnMouseButton(GLFWwindow* window, int button, int action, int) {
    auto& state = *static_cast<WindowState*>(glfwGetWindowUserPointer(window));
    if (action == GLFW_PRESS) {
        state.dragButton = button;
        glfwGetCursorPos(window, &state.lastX, &state.lastY);
    } else if (button == state.dragButton) {
        state.dragButton = -1;
    }
}

void OnCursor(GLFWwindow* window, double x, double y) {
    auto& state = *static_cast<WindowState*>(glfwGetWindowUserPointer(window));
    const double dx = x - state.lastX, dy = y - state.lastY;
    state.lastX = x;
    state.lastY = y;
    int width = 1, height = 1;
    glfwGetWindowSize(window, &width, &height);
    if (state.dragButton == GLFW_MOUSE_BUTTON_LEFT) {
        state.camera.Orbit(-0.4 * dx, 0.4 * dy);
    } else if (state.dragButton == GLFW_MOUSE_BUTTON_RIGHT ||
               state.dragButton == GLFW_MOUSE_BUTTON_MIDDLE) {
        state.camera.Pan(dx / height, dy / height);
    }
}

void OnScroll(GLFWwindow* window, double, double dy) {
    auto& state = *static_cast<WindowState*>(glfwGetWindowUserPointer(window));
    state.camera.Zoom(dy > 0 ? 1 / 1.1 : 1.1);
}

std::string GetTitle(const WindowState& state, double evalMs) {
    char eval[64];
    std::snprintf(eval, sizeof eval, "eval %.2f ms (%s)", evalMs,
                  osd::GetEvaluatorName(state.settings.evaluator));
    std::string title = "isubd-viewer | " + DescribeScheme(state.settings) + " | level " +
                        std::to_string(state.model.GetLevel()) + " | " +
                        std::to_string(state.model.GetNumFaces()) + " faces | " + eval + " | " +
                        GetShadingName(state.render.shading) + " | " +
                        GetNormalSourceName(state.model.GetNormalSource()) + " normals";
    if (state.render.cage) {
        title += " +cage";
    }
    if (state.render.wireframe) {
        title += " +wire";
    }
    if (state.animate) {
        title += " +animate";
    }
    if (!state.error.empty()) {
        title += " | error: " + state.error;
    }
    return title;
}

std::string NextScreenshotPath(WindowState& state) {
    if (!state.options.screenshot.empty()) {
        return state.options.screenshot;
    }
    return "isubd-viewer-" + std::to_string(++state.screenshotCount) + ".png";
}

} // namespace

int RunWindow(const ViewerSettings& settings, const RenderSettings& render, Camera camera,
              const WindowOptions& options) {
    WindowState state;
    state.settings = settings;
    state.render = render;
    state.options = options;
    state.animate = options.animate;
    state.model.Build(settings); // fail before opening a window

    glfwSetErrorCallback(OnGlfwError);
    if (!glfwInit()) {
        throw std::runtime_error("cannot open a window (" + glfwErrorText +
                                 "); use --offscreen OUT.png to render without a display");
    }
    struct Terminator {
        ~Terminator() { glfwTerminate(); }
    } terminator;
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    GLFWwindow* window =
        glfwCreateWindow(options.width, options.height, "isubd-viewer", nullptr, nullptr);
    if (!window) {
        throw std::runtime_error("cannot create an OpenGL 3.3 core window (" + glfwErrorText + ")");
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(options.frames > 0 ? 0 : 1);
    if (!gladLoadGL(glfwGetProcAddress)) {
        throw std::runtime_error("glad could not load OpenGL 3.3 in the window's context");
    }

    Eigen::Vector3d lo, hi;
    state.model.GetBounds(lo, hi);
    camera.Frame(lo, hi);
    state.camera = state.initialCamera = camera;

    Renderer renderer;
    std::unique_ptr<RenderTarget> target; // follows the framebuffer size
    state.renderer = &renderer;
    renderer.UploadTopology(state.model);
    glfwSetWindowUserPointer(window, &state);
    glfwSetKeyCallback(window, OnKey);
    glfwSetMouseButtonCallback(window, OnMouseButton);
    glfwSetCursorPosCallback(window, OnCursor);
    glfwSetScrollCallback(window, OnScroll);
    std::cerr << kHelp;

    double evalMs = 0, lastTitle = -1;
    int frame = 0;
    while (!glfwWindowShouldClose(window)) {
        if (state.animate) {
            state.model.Deform(glfwGetTime() - state.animationStart);
        }
        // Every frame goes through the stencil table, as a renderer animating the cage would.
        const double ms = state.model.Evaluate(state.settings.evaluator);
        evalMs = evalMs == 0 ? ms : 0.9 * evalMs + 0.1 * ms;
        renderer.UploadPositions(state.model);
        int width = 0, height = 0;
        glfwGetFramebufferSize(window, &width, &height);
        if (width > 0 && height > 0 &&
            (!target || target->GetWidth() != width || target->GetHeight() != height)) {
            target = std::make_unique<RenderTarget>(width, height);
        }
        if (width > 0 && height > 0) {
            target->Bind();
            renderer.Draw(state.camera, width, height, state.render);
        }
        ++frame;
        const bool last = options.frames > 0 && frame >= options.frames;
        if ((state.saveScreenshot || (last && !options.screenshot.empty())) && target) {
            const std::string path = NextScreenshotPath(state);
            WritePng(path, target->ReadImage());
            std::cerr << "isubd-viewer: saved " << path << " (" << width << "x" << height << ")\n";
            state.saveScreenshot = false;
        }
        if (target) {
            target->BlitToScreen();
        }
        glfwSwapBuffers(window);
        if (glfwGetTime() - lastTitle > 0.25 || last) {
            glfwSetWindowTitle(window, GetTitle(state, evalMs).c_str());
            lastTitle = glfwGetTime();
        }
        if (last) {
            std::cerr << GetTitle(state, evalMs) << "\n";
            break;
        }
        if (options.frames > 0) {
            glfwPollEvents();
        } else {
            glfwWaitEventsTimeout(state.animate ? 0.0 : 0.1);
        }
    }
    state.renderer = nullptr;
    return 0;
}

} // namespace viewer
} // namespace isubd
