#ifndef ISUBD_VIEWER_OFFSCREEN_H
#define ISUBD_VIEWER_OFFSCREEN_H

#include "image.h"

#include <memory>
#include <string>

namespace isubd {
namespace viewer {

/// Where a headless context comes from.
enum class HeadlessBackend {
    OSMesa, ///< Mesa's OSMesa (removed in Mesa 25.1; the default on Debian 12)
    Egl,    ///< EGL on Mesa's surfaceless platform: no display, no window system
};
/// "osmesa" or "egl"; throws std::invalid_argument otherwise.
HeadlessBackend ParseHeadlessBackend(const std::string& name);
const char* GetHeadlessBackendName(HeadlessBackend backend);

/// \brief A headless OpenGL context (3.3 core at least; 4.3 core under EGL where the
/// driver has it, for Osd's GL evaluators) with glad loaded through the back end's
/// GetProcAddress, and a 4x multisampled framebuffer: the picture is drawn into
/// framebuffer objects either way, so both back ends give the same pixels.
class OffscreenContext {
public:
    /// Throws std::runtime_error ("no OSMesa context: ..." or "no EGL context: ...") when
    /// the back end cannot give a core context of that size.
    OffscreenContext(int width, int height, HeadlessBackend backend = HeadlessBackend::OSMesa);
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext&) = delete;
    OffscreenContext& operator=(const OffscreenContext&) = delete;

    HeadlessBackend GetBackend() const;
    /// Binds the multisampled framebuffer for drawing.
    void BindFramebuffer();
    /// Resolves the samples and reads the image.
    Image ReadImage();

private:
    struct Impl;
    std::unique_ptr<Impl> _impl;
};

} // namespace viewer
} // namespace isubd

#endif // ISUBD_VIEWER_OFFSCREEN_H
