#ifndef ISUBD_IO_POLYLINE_OBJ_H
#define ISUBD_IO_POLYLINE_OBJ_H

#include "isubd/stencils/point.h"

#include <string>
#include <vector>

namespace isubd {
namespace io {

/// A polyline: its points in order, and whether the last joins the first.
struct Polyline {
    std::vector<stencils::Point3d> points;
    bool closed = false;
};

/// Reads a polyline from OBJ `v` and `l` lines. The one `l` line lists the polyline's
/// vertices (1-based, negative = relative, `v/vt` accepted); it is closed when its last
/// index repeats its first. Without an `l` line the `v` lines in order form an open
/// polyline. Other OBJ statements are ignored. Throws std::runtime_error with
/// "file:line: reason" for a missing file, a malformed line, non-finite coordinates, an
/// index out of range, or more than one `l` line.
Polyline ReadPolylineObj(const std::string& path);

/// Writes `v` lines and one `l` line (ending with the first index when closed), through
/// a temporary file. Throws std::runtime_error naming the path on failure.
void WritePolylineObj(const std::string& path, const Polyline& polyline);

} // namespace io
} // namespace isubd

#endif // ISUBD_IO_POLYLINE_OBJ_H
