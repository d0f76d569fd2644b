#ifndef ISUBD_VIEWER_RENDERER_H
#define ISUBD_VIEWER_RENDERER_H

#include "camera.h"
#include "image.h"
#include "viewerModel.h"

#include <memory>

namespace isubd {
namespace viewer {

enum class Shading {
    Smooth,   ///< lit, per-vertex normals of the refined mesh
    Isophote, ///< stripes of constant angle to a fixed direction: kinks show as broken stripes
    None,     ///< surface hidden (cage and wireframe only)
};

/// "smooth", "isophote" or "none"; throws std::invalid_argument otherwise.
Shading ParseShading(const std::string& name);
const char* GetShadingName(Shading shading);

struct RenderSettings {
    Shading shading = Shading::Smooth;
    bool wireframe = false;
    bool cage = false;
    int stripes = 16; ///< isophote stripes over 180 degrees
};

/// \brief Where both modes draw: a 4x multisampled colour and depth framebuffer, resolved
/// into a plain one to read or to show. The window shows the same pixels as a headless
/// render of the same size, whatever multisampling the display offers.
class RenderTarget {
public:
    /// Needs a current context; throws std::runtime_error if the framebuffer is incomplete.
    RenderTarget(int width, int height);
    ~RenderTarget();
    RenderTarget(const RenderTarget&) = delete;
    RenderTarget& operator=(const RenderTarget&) = delete;

    int GetWidth() const { return _width; }
    int GetHeight() const { return _height; }
    void Bind();
    /// Resolves the samples and reads the picture, rows top-down.
    Image ReadImage();
    /// Resolves the samples into the default framebuffer (the window).
    void BlitToScreen();

private:
    struct Framebuffer;
    void Resolve();
    int _width, _height;
    std::unique_ptr<Framebuffer> _multisampled, _resolved;
};

/// \brief The one renderer of isubd-viewer: OpenGL 3.3 core, the same for the GLFW window
/// and the OSMesa context. Needs a current context whose functions glad has loaded.
class Renderer {
public:
    /// Compiles the shaders; throws std::runtime_error with the GL log on failure.
    Renderer();
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// Sends the model's index buffers (after a Build) and its positions and normals
    /// (after every Evaluate) to the GPU.
    void UploadTopology(const ViewerModel& model);
    void UploadPositions(const ViewerModel& model);
    /// The GPU path: draws the refined mesh from buffers an Osd GL evaluator writes
    /// (GpuEvaluation), with nothing read back: positions, and du and dv of a limit table
    /// (normal du x dv in the shader), or with du = dv = 0 the faces' normals computed in
    /// the shader from the positions and the model's quads. Also uploads the cage.
    void UseGpuBuffers(const ViewerModel& model, unsigned positions, unsigned du, unsigned dv);

    /// Draws into the bound framebuffer.
    void Draw(const Camera& camera, int width, int height, const RenderSettings& settings);

    /// The bound framebuffer's colour, rows top-down.
    static Image ReadPixels(int width, int height);

private:
    void UploadCage(const ViewerModel& model);
    void BindPositions(unsigned positions, unsigned du, unsigned dv);
    struct Impl;
    std::unique_ptr<Impl> _impl;
};

} // namespace viewer
} // namespace isubd

#endif // ISUBD_VIEWER_RENDERER_H
