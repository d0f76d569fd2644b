#include <glad/gl.h> // before osmesa.h, which would include GL/gl.h

#include "offscreen.h"

#include "renderer.h"

#include "isubd/tools/names.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace isubd {
namespace viewer {

namespace {

const tools::NameTable<HeadlessBackend> kHeadlessBackendNames({{"osmesa", HeadlessBackend::OSMesa},
                                                               {"egl", HeadlessBackend::Egl}});

} // namespace

HeadlessBackend ParseHeadlessBackend(const std::string& name) {
    return kHeadlessBackendNames.Parse("--gl", name);
}

const char* GetHeadlessBackendName(HeadlessBackend backend) {
    return kHeadlessBackendNames.GetName(backend);
}

namespace {

// The context of one back end; throws with a one-line reason, releasing what it made.
struct Context {
    virtual ~Context() = default;
};

struct OSMesaBackend : Context {
    OSMesaContext context = nullptr;
    std::vector<unsigned char> buffer; // OSMesa's own colour buffer; we draw into FBOs

    OSMesaBackend(int width, int height) {
        const int attributes[] = {OSMESA_FORMAT,
                                  OSMESA_RGBA,
                                  OSMESA_DEPTH_BITS,
                                  24,
                                  OSMESA_PROFILE,
                                  OSMESA_CORE_PROFILE,
                                  OSMESA_CONTEXT_MAJOR_VERSION,
                                  3,
                                  OSMESA_CONTEXT_MINOR_VERSION,
                                  3,
                                  0};
        // Mesa 22.3's OSMesaCreateContextAttribs crashes (instead of failing) when
        // GALLIUM_DRIVER names a driver it cannot load; only the software rasterisers work.
        if (const char* driver = std::getenv("GALLIUM_DRIVER")) {
            if (std::strcmp(driver, "llvmpipe") != 0 && std::strcmp(driver, "softpipe") != 0) {
                throw std::runtime_error(std::string("GALLIUM_DRIVER=") + driver +
                                         " is not a driver OSMesa can use (llvmpipe or softpipe)");
            }
        }
        context = OSMesaCreateContextAttribs(attributes, nullptr);
        if (!context) {
            throw std::runtime_error("OSMesaCreateContextAttribs refused an OpenGL 3.3 core "
                                     "profile (is Mesa's libOSMesa installed?)");
        }
        buffer.resize(std::size_t(width) * std::size_t(height) * 4);
        if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
            OSMesaDestroyContext(context);
            throw std::runtime_error("OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
                                     std::to_string(height));
        }
        // glad loads every entry point through OSMesa: linking libGL would route GL calls
        // to glvnd, where they silently do nothing without a GLX context.
        if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(OSMesaGetProcAddress))) {
            OSMesaDestroyContext(context);
            throw std::runtime_error("glad could not load OpenGL 3.3");
        }
    }
    ~OSMesaBackend() override { OSMesaDestroyContext(context); }
};

std::string EglError(const char* what) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", unsigned(eglGetError()));
    return std::string(what) + " failed (EGL error " + code + ")";
}

// EGL on Mesa's surfaceless platform: no display connection, no window system; on a
// machine without a GPU Mesa picks llvmpipe. Rendering goes to our framebuffer objects
// with no EGL surface at all (EGL_KHR_surfaceless_context).
struct EglBackend : Context {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;

    EglBackend() {
        const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        if (!clientExtensions || !std::strstr(clientExtensions, "EGL_MESA_platform_surfaceless")) {
            throw std::runtime_error("EGL has no surfaceless platform "
                                     "(EGL_MESA_platform_surfaceless; is libegl-mesa0 installed?)");
        }
        const auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
            eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (!getPlatformDisplay) {
            throw std::runtime_error("EGL has no eglGetPlatformDisplayEXT");
        }
        display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        EGLint major = 0, minor = 0;
        if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
            throw std::runtime_error(EglError("eglInitialize on the surfaceless platform"));
        }
        try {
            Create();
        } catch (...) {
            Release();
            throw;
        }
    }
    void Create() {
        if (!eglBindAPI(EGL_OPENGL_API)) {
            throw std::runtime_error(EglError("eglBindAPI(EGL_OPENGL_API)"));
        }
        // The surfaceless platform has pbuffer configs only (the default asks for windows).
        const EGLint configAttributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                           EGL_OPENGL_BIT, EGL_NONE};
        EGLConfig config = nullptr;
        EGLint numConfigs = 0;
        if (!eglChooseConfig(display, configAttributes, &config, 1, &numConfigs) ||
            numConfigs < 1) {
            throw std::runtime_error(EglError("eglChooseConfig (desktop OpenGL)"));
        }
        // 4.3 core for Osd's compute evaluator where the driver has it, else 3.3 core.
        for (const EGLint version : {43, 33}) {
            const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         version / 10,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         version % 10,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
            context = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
            if (context != EGL_NO_CONTEXT) {
                break;
            }
        }
        if (context == EGL_NO_CONTEXT) {
            throw std::runtime_error(EglError("eglCreateContext (OpenGL 3.3 core)"));
        }
        if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
            throw std::runtime_error(EglError("eglMakeCurrent with no surface"));
        }
        if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(eglGetProcAddress))) {
            throw std::runtime_error("glad could not load OpenGL 3.3");
        }
    }
    void Release() {
        if (context != EGL_NO_CONTEXT) {
            eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            eglDestroyContext(display, context);
        }
        eglTerminate(display);
        eglReleaseThread();
    }
    ~EglBackend() override { Release(); }
};

} // namespace

struct OffscreenContext::Impl {
    HeadlessBackend backend;
    std::unique_ptr<Context> context;
    std::unique_ptr<RenderTarget> target;
};

OffscreenContext::OffscreenContext(int width, int height, HeadlessBackend backend)
    : _impl(new Impl{backend, nullptr, nullptr}) {
    const std::string prefix =
        backend == HeadlessBackend::Egl ? "no EGL context: " : "no OSMesa context: ";
    try {
        if (backend == HeadlessBackend::Egl) {
            _impl->context = std::make_unique<EglBackend>();
        } else {
            _impl->context = std::make_unique<OSMesaBackend>(width, height);
        }
        _impl->target = std::make_unique<RenderTarget>(width, height);
    } catch (const std::exception& e) {
        throw std::runtime_error(prefix + e.what());
    }
}

OffscreenContext::~OffscreenContext() {
    _impl->target.reset();
}

HeadlessBackend OffscreenContext::GetBackend() const {
    return _impl->backend;
}

void OffscreenContext::BindFramebuffer() {
    _impl->target->Bind();
}

Image OffscreenContext::ReadImage() {
    return _impl->target->ReadImage();
}

} // namespace viewer
} // namespace isubd
