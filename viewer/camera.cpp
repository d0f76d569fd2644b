#include "camera.h"

#include "isubd/tools/names.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace isubd {
namespace viewer {

namespace {
constexpr double kPi = 3.14159265358979323846;
double Radians(double degrees) {
    return degrees * kPi / 180.0;
}
} // namespace

void Camera::Frame(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    target = 0.5 * (lo + hi);
    radius = std::max(0.5 * (hi - lo).norm(), 1e-9);
}

Eigen::Vector3d Camera::ToWorld(const Eigen::Vector3d& zUp) const {
    return up == UpAxis::Z ? zUp : Eigen::Vector3d(zUp[0], zUp[2], -zUp[1]);
}

Eigen::Vector3d Camera::GetEye() const {
    // As if z were up: at azimuth 0 the eye is on -y looking along +y.
    const double a = Radians(azimuth), e = Radians(elevation);
    const Eigen::Vector3d direction(std::cos(e) * std::sin(a), -std::cos(e) * std::cos(a),
                                    std::sin(e));
    return target + distance * radius * ToWorld(direction);
}

void Camera::GetBasis(Eigen::Vector3d& side, Eigen::Vector3d& screenUp,
                      Eigen::Vector3d& forward) const {
    forward = (target - GetEye()).normalized();
    // The up axis is up on the screen, except when looking straight along it.
    const Eigen::Vector3d upAxis = ToWorld(Eigen::Vector3d(0, 0, 1));
    const Eigen::Vector3d worldUp =
        std::abs(forward.dot(upAxis)) > 0.999 ? ToWorld(Eigen::Vector3d(0, 1, 0)) : upAxis;
    side = forward.cross(worldUp).normalized();
    screenUp = side.cross(forward);
}

Eigen::Matrix4f Camera::GetView() const {
    const Eigen::Vector3d eye = GetEye();
    Eigen::Vector3d s, u, f;
    GetBasis(s, u, f);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<1, 3>(0, 0) = s.transpose();
    m.block<1, 3>(1, 0) = u.transpose();
    m.block<1, 3>(2, 0) = -f.transpose();
    m(0, 3) = -s.dot(eye);
    m(1, 3) = -u.dot(eye);
    m(2, 3) = f.dot(eye);
    return m.cast<float>();
}

Eigen::Matrix4f Camera::GetProjection(double aspect) const {
    // Near and far planes around the framed sphere, so depth precision follows the mesh.
    const double d = distance * radius;
    const double zNear = std::max(d - 1.5 * radius, 1e-3 * d), zFar = d + 1.5 * radius;
    const double t = 1.0 / std::tan(0.5 * Radians(fieldOfView));
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    p(0, 0) = t / aspect;
    p(1, 1) = t;
    p(2, 2) = (zFar + zNear) / (zNear - zFar);
    p(2, 3) = 2 * zFar * zNear / (zNear - zFar);
    p(3, 2) = -1;
    return p.cast<float>();
}

void Camera::Orbit(double dAzimuth, double dElevation) {
    azimuth = std::fmod(azimuth + dAzimuth, 360.0);
    elevation = std::clamp(elevation + dElevation, -89.0, 89.0);
}

void Camera::Pan(double dx, double dy) {
    Eigen::Vector3d s, u, f;
    GetBasis(s, u, f);
    const double height = 2 * distance * radius * std::tan(0.5 * Radians(fieldOfView));
    target += height * (-dx * s + dy * u);
}

void Camera::Zoom(double factor) {
    distance = std::clamp(distance * factor, 0.05, 100.0);
}

void ParseCamera(const std::string& text, Camera& camera) {
    double values[3];
    std::istringstream in(text);
    char comma1 = 0, comma2 = 0;
    in >> values[0] >> comma1 >> values[1] >> comma2 >> values[2];
    if (!in || comma1 != ',' || comma2 != ',' || !(in >> std::ws).eof() ||
        !std::isfinite(values[0]) || !std::isfinite(values[1]) || !(values[2] > 0) ||
        !std::isfinite(values[2]) || std::abs(values[1]) > 89) {
        throw std::invalid_argument("--camera '" + text +
                                    "': expected azimuth,elevation,distance in degrees and "
                                    "bounding-box radii, |elevation| <= 89, distance > 0");
    }
    camera.azimuth = values[0];
    camera.elevation = values[1];
    camera.distance = values[2];
}

UpAxis ParseUpAxis(const std::string& text) {
    static const tools::NameTable<UpAxis> names({{"y", UpAxis::Y}, {"z", UpAxis::Z}});
    return names.Parse("--up", text);
}

} // namespace viewer
} // namespace isubd
