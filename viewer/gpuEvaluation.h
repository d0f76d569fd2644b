#ifndef ISUBD_VIEWER_GPU_EVALUATION_H
#define ISUBD_VIEWER_GPU_EVALUATION_H

#include "isubd/far/limitStencilTable.h"
#include "isubd/far/stencilTable.h"

#include <memory>
#include <string>
#include <vector>

namespace isubd {
namespace viewer {

/// Osd's OpenGL stencil evaluators (libosdGPU).
enum class GpuEvaluatorKind {
    GLCompute, ///< Osd::GLComputeEvaluator: a compute shader over shader storage buffers
    GLXFB,     ///< Osd::GLXFBEvaluator: a vertex shader with transform feedback
};
/// True for "osd-glcompute" and "osd-glxfb" (setting kind), false for any other name.
bool ParseGpuEvaluator(const std::string& name, GpuEvaluatorKind& kind);
const char* GetGpuEvaluatorName(GpuEvaluatorKind kind);
/// "osd-glcompute", "osd-glxfb": for messages that list every --evaluator.
std::vector<std::string> GetGpuEvaluatorNames();

/// \brief A stencil table evaluated by Osd on the GPU, into Osd::GLVertexBuffers that the
/// renderer draws from without reading them back.
///
/// Needs a current context that libosdGPU can see: it loads OpenGL through
/// dlopen("libGL.so.1"), i.e. glvnd, which dispatches to an EGL (or GLX) context but never
/// to OSMesa's. The evaluator is created before the table's GL copy (Osd crashes
/// otherwise). Throws std::runtime_error with a one-line reason.
class GpuEvaluation {
public:
    /// One of vertexTable and limitTable is non-null: a limit table also gives du and dv.
    GpuEvaluation(GpuEvaluatorKind kind, const far::StencilTable* vertexTable,
                  const far::LimitStencilTable* limitTable, int numControlPoints);
    ~GpuEvaluation();
    GpuEvaluation(const GpuEvaluation&) = delete;
    GpuEvaluation& operator=(const GpuEvaluation&) = delete;

    /// Uploads the control points (x, y, z each) once and applies the table on the GPU.
    /// GLXFB draws (points, rasteriser discarded): bind a complete framebuffer first, as
    /// EGL's surfaceless platform has no default one (OffscreenContext::BindFramebuffer).
    void Evaluate(const std::vector<float>& controlPoints);
    /// Waits for the GPU (for timing).
    static void Finish();

    int GetNumVertices() const;
    /// GL buffer names of the refined positions and, for a limit table, the tangents (0
    /// otherwise): 3 floats per vertex.
    unsigned GetPositionBuffer() const;
    unsigned GetDuBuffer() const;
    unsigned GetDvBuffer() const;
    /// Read-backs, for tests only.
    std::vector<float> ReadPositions() const;
    std::vector<float> ReadDu() const;
    std::vector<float> ReadDv() const;

    struct Impl;

private:
    std::unique_ptr<Impl> _impl;
};

} // namespace viewer
} // namespace isubd

#endif // ISUBD_VIEWER_GPU_EVALUATION_H
