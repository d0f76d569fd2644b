#ifndef ISUBD_VIEWER_CAMERA_H
#define ISUBD_VIEWER_CAMERA_H

#include <Eigen/Core>

#include <string>

namespace isubd {
namespace viewer {

/// The world axis that points up on the screen (--up): y, as most OBJ files have it, or z.
enum class UpAxis { Y, Z };

/// An orbit camera around a target. Angles in degrees, about the up axis; distance in units
/// of the framed bounding box's radius, so that the same --camera means the same view of any
/// mesh. With z up, azimuth 0 looks along +y; with y up, along -z: a mesh turned from z up
/// to y up, (x, y, z) -> (x, z, -y), looks the same under the same angles.
struct Camera {
    double azimuth = 30, elevation = 25, distance = 3.3; // 3.3 radii: the sphere fits
    UpAxis up = UpAxis::Y;
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    double radius = 1;       ///< of the framed bounding box
    double fieldOfView = 35; ///< vertical, degrees

    /// Centres on the box and sets the radius; keeps the angles and distance.
    void Frame(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

    Eigen::Vector3d GetEye() const;
    Eigen::Matrix4f GetView() const;
    Eigen::Matrix4f GetProjection(double aspect) const;

    void Orbit(double dAzimuth, double dElevation);
    /// Moves the target in the view plane by a fraction of the visible height.
    void Pan(double dx, double dy);
    void Zoom(double factor);

    /// A direction given as if z were up, in the world of `up`: itself with z up,
    /// (x, z, -y) with y up.
    Eigen::Vector3d ToWorld(const Eigen::Vector3d& zUp) const;

private:
    /// The view's right, up and forward unit vectors.
    void GetBasis(Eigen::Vector3d& side, Eigen::Vector3d& screenUp, Eigen::Vector3d& forward) const;
};

/// Parses "azimuth,elevation,distance"; throws std::invalid_argument with a one-line reason.
void ParseCamera(const std::string& text, Camera& camera);

/// Parses "y" or "z"; throws std::invalid_argument with a one-line reason.
UpAxis ParseUpAxis(const std::string& text);

} // namespace viewer
} // namespace isubd

#endif // ISUBD_VIEWER_CAMERA_H
