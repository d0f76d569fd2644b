#ifndef ISUBD_FAR_LIMIT_STENCIL_TABLE_FACTORY_H
#define ISUBD_FAR_LIMIT_STENCIL_TABLE_FACTORY_H

#include "isubd/far/limitStencilTable.h"
#include "isubd/far/refiner.h"
#include "isubd/stencils/point.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace isubd {
namespace far {

/// \brief Limit positions and tangents of every emitted vertex of a refined level: the
/// counterpart of Far::LimitStencilTableFactory for isubd's schemes (docs/limit.md).
///
/// The tangents are the scheme's masks (Scheme::GetLimitTangents) over the level's
/// vertices, composed with the level's factorized stencils, and scaled by arity^level so
/// that they are derivatives in the control mesh's parameter (one unit per control edge,
/// as a Far limit stencil's are per ptex face). du x dv points to the side the faces face.
class LimitStencilTableFactory {
public:
    struct Options {
        int maxLevel = 1;                 ///< the level whose vertices get stencils
        bool generateDoubleTable = false; ///< also Result::tableDouble
        /// Refuse (std::length_error) a vertex table estimated to need more.
        std::uint64_t memoryLimit = std::uint64_t(4) << 30;
    };
    struct Result {
        std::unique_ptr<LimitStencilTable> table;
        std::unique_ptr<LimitStencilTableDouble> tableDouble;
        /// Stencil i is emitted vertex i of the level (QuadTopology::GetEmittedMesh).
        std::vector<int> vertices;
        /// How many got tangents from exact masks (the rest: one-ring differences).
        int numExact = 0;
    };
    /// Refines `refiner` to options.maxLevel with the last level's topology complete.
    /// \throw std::invalid_argument if maxLevel < refiner.GetFirstRefinedLevel(); std::length_error
    /// as StencilTableFactory for a table that would not fit.
    static Result Create(Refiner& refiner, const Options& options);
};

/// \brief The same tangents applied directly to the points of the last level (one-shot
/// refinement, no table): du[i], dv[i] at vertex rows[i] (all vertices if rows is empty).
/// \pre the refiner's last level is complete and `points` holds all its vertices.
void EvaluateLimitTangents(const Refiner& refiner, const std::vector<stencils::Point3d>& points,
                           const std::vector<int>& rows, std::vector<stencils::Point3d>& du,
                           std::vector<stencils::Point3d>& dv);

/// Unit normals du x dv (0 where the tangents are parallel or vanish).
std::vector<stencils::Point3d> GetNormals(const std::vector<stencils::Point3d>& du,
                                          const std::vector<stencils::Point3d>& dv);

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_LIMIT_STENCIL_TABLE_FACTORY_H
