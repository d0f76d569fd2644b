#ifndef ISUBD_TOOLS_LIMIT_JOB_H
#define ISUBD_TOOLS_LIMIT_JOB_H

// What `isubd limit` does, for any front end: locations on the limit surface read from a
// file or drawn at random, the location limit table of far::LimitStencilTableFactory built
// for them, and positions and tangents evaluated in double and written as text.

#include "isubd/stencils/point.h"
#include "isubd/tools/tableJob.h"

#include <cstdint>
#include <string>
#include <vector>

namespace isubd {
namespace tools {

/// Locations as Far::LimitStencilTableFactory takes them: a ptex face and (s, t) each.
struct LimitLocations {
    std::vector<int> faces;
    std::vector<double> s, t;

    std::size_t GetNumLocations() const { return faces.size(); }
};

/// Reads `path`: one `face s t` line per location, blank lines and `#` comments allowed.
/// Throws std::invalid_argument "PATH:LINE: reason" for a malformed line, a ptex face out of
/// range or on a hole (`ptexHoles`, one entry per ptex face, as
/// far::LimitStencilTableFactory::GetPtexFaceHoles gives them), s or t outside [0, 1] or not
/// finite; std::runtime_error if it cannot be read or holds no location.
LimitLocations ReadLimitLocations(const std::string& path, const std::vector<char>& ptexHoles);

/// `count` locations drawn uniformly over the ptex faces that are not holes, and uniformly in
/// (s, t) within each; the same for the same seed on every platform. Throws
/// std::invalid_argument if count < 1 or every face is a hole.
LimitLocations GetRandomLocations(int count, std::uint64_t seed,
                                  const std::vector<char>& ptexHoles);

/// Writes locations as ReadLimitLocations reads them (shortest round-trip numbers), after a
/// `#` line holding `comment`, atomically.
void WriteLimitLocations(const std::string& path, const LimitLocations& locations,
                         const std::string& comment);

/// Limit positions and first derivatives (per ptex unit) at each location, in order.
struct LimitValues {
    std::vector<stencils::Point3d> positions, du, dv;
    int deepestLevel = 0;    ///< LocationResult's
    int numAtVertices = 0;   ///< locations at a vertex of some level, from its exact masks
    int numInterpolated = 0; ///< locations the interpolant stood in for the limit at
};

/// Builds the double location table of `job`'s refiner (level 0 only) and applies it to the
/// mesh's control points. Throws what LimitStencilTableFactory::Create throws (a scheme it
/// cannot evaluate, a tolerance that is not positive and finite).
LimitValues EvaluateLimit(const TableJob& job, const LimitLocations& locations, double tolerance);

/// Writes one line per location, `px py pz dux duy duz dvx dvy dvz`, each number the
/// shortest text that reads back as the same double, atomically.
void WriteLimitValues(const std::string& path, const LimitValues& values);

} // namespace tools
} // namespace isubd

#endif // ISUBD_TOOLS_LIMIT_JOB_H
