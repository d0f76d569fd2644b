#include "isubd/io/polylineObj.h"

#include "isubd/io/atomicFile.h"
#include "isubd/io/objReader.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace isubd {
namespace io {

Polyline ReadPolylineObj(const std::string& path) {
    ObjData obj = ReadObj(path);
    if (obj.polylines.size() > 1) {
        throw std::runtime_error(path + ":" + std::to_string(obj.polylineLines[1]) +
                                 ": a second 'l' line (the first is on line " +
                                 std::to_string(obj.polylineLines[0]) +
                                 "); isubd curve reads one polyline");
    }
    Polyline polyline;
    if (obj.polylines.empty()) {
        polyline.points = obj.vertices;
    } else {
        std::vector<int>& indices = obj.polylines[0];
        polyline.closed = indices.size() > 2 && indices.front() == indices.back();
        if (polyline.closed) {
            indices.pop_back();
        }
        for (int i : indices) {
            polyline.points.push_back(obj.vertices[i]);
        }
    }
    if (polyline.points.size() < 2) {
        throw std::runtime_error(path + ": no polyline (need at least two 'v' lines)");
    }
    return polyline;
}

void WritePolylineObj(const std::string& path, const Polyline& polyline) {
    WriteFileAtomically(path, [&](std::ostream& out) {
        out << "# written by isubd: " << polyline.points.size() << " points, "
            << (polyline.closed ? "closed" : "open") << "\n";
        out << std::setprecision(std::numeric_limits<double>::max_digits10);
        for (const stencils::Point3d& p : polyline.points) {
            out << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
        }
        out << 'l';
        for (std::size_t i = 0; i < polyline.points.size(); ++i) {
            out << ' ' << i + 1;
        }
        if (polyline.closed) {
            out << " 1";
        }
        out << '\n';
    });
}

} // namespace io
} // namespace isubd
