#ifndef ISUBD_FAR_ONE_SHOT_REFINEMENT_H
#define ISUBD_FAR_ONE_SHOT_REFINEMENT_H

#include "isubd/far/refiner.h"
#include "isubd/stencils/point.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace isubd {
namespace far {

/// Options of RefineOneShot().
struct OneShotOptions {
    int maxLevel = 1;
    /// Refuse (std::length_error, before any work) a request estimated to need more.
    std::uint64_t memoryLimit = std::uint64_t(4) << 30;
    /// Called before each level is refined, with the level and maxLevel; may be empty.
    std::function<void(int level, int maxLevel)> progress;
    /// Keep the last level's full topology (edges, rings), e.g. for its limit tangents
    /// (far::EvaluateLimitTangents); else it gets only its faces.
    bool fullTopologyInLastLevel = false;
};

/// The peak memory RefineOneShot() is estimated to need, in bytes (saturating): two
/// levels of topology and of positions at a time, the last level's faces.
/// It reads the refiner's scheme and level 0 only.
std::uint64_t EstimateOneShotMemory(const Refiner& refiner, int maxLevel);

/// \throw std::length_error if maxLevel is more than any mesh can hold
/// (GetDeepestLevelAllowed) or the estimate exceeds options.memoryLimit.
void CheckOneShotMemory(const Refiner& refiner, const OneShotOptions& options);

/// \brief Refines positions to options.maxLevel with the scheme's rules directly, level by
/// level (no stencil table), and returns those of the last level.
///
/// For a user who wants the refined mesh and not a table: it keeps two levels at a time,
/// releasing a level's topology (internal::RefinerAccess::ReleaseLevel) once the next level's
/// positions exist, and the last level gets only the faces and edges its output needs. Afterwards
/// the refiner holds the last level's faces (GetLevel(maxLevel)) and nothing else usable.
/// The result equals a factorized table of the last level applied to `control`, up to
/// rounding (tested).
/// \pre refiner has not been refined yet; control holds GetNumControlVertices() points.
/// \throw what CheckOneShotMemory() throws, before any work.
std::vector<stencils::Point3d> RefineOneShot(Refiner& refiner,
                                             const std::vector<stencils::Point3d>& control,
                                             const OneShotOptions& options);

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_ONE_SHOT_REFINEMENT_H
