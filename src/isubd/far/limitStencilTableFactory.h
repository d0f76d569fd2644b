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

    /// Locations on the limit surface, as Far::LimitStencilTableFactory takes them: a ptex
    /// face (GetNumPtexFaces) and numLocations (s, t) in [0, 1]^2; (0, 0) is the face's
    /// first corner, s runs toward its second, t toward its last.
    template <class REAL>
    struct LocationArrayReal {
        int ptexIdx = -1;
        int numLocations = 0;
        const REAL* s = nullptr;
        const REAL* t = nullptr;
    };
    using LocationArray = LocationArrayReal<float>;
    using LocationArrayVec = std::vector<LocationArray>;

    struct LocationOptions {
        /// The largest position error allowed, in units of the ptex face's size, where the
        /// interpolant of docs/limit.md stands in for the limit (next to irregular vertices,
        /// boundaries and tags); it sets the deepest level the descent goes to.
        double tolerance = 1e-6;
        bool generateDoubleTable = false; ///< also LocationResult::tableDouble
    };
    struct LocationResult {
        std::unique_ptr<LimitStencilTable> table; ///< stencil i: location i, in order
        std::unique_ptr<LimitStencilTableDouble> tableDouble;
        int deepestLevel = 0;    ///< the level the descent stops at, if not before
        int numRegular = 0;      ///< locations evaluated from the regular basis functions
        int numAtVertices = 0;   ///< exactly at a vertex, from its exact tangent masks
        int numInterpolated = 0; ///< the others: the interpolant at deepestLevel
    };
    /// Limit stencils (position, du, dv per ptex unit) at arbitrary locations (docs/limit.md,
    /// "Any (face, u, v)"): each location is found by descending through the refinement of
    /// its face's neighbourhood alone, never the whole mesh's, for schemes whose rules are
    /// a tensor product on regular regions (Scheme::GetRegularCurveMask) and the same in
    /// both directions. The refiner needs only level 0.
    /// \throw std::invalid_argument naming the location array and location for a ptex face
    /// out of range or on a hole, or (s, t) outside [0, 1] or not finite; for a scheme it
    /// cannot evaluate.
    template <class REAL>
    static LocationResult Create(const Refiner& refiner,
                                 const std::vector<LocationArrayReal<REAL>>& locations,
                                 const LocationOptions& options);

    /// The number of ptex faces: one per quad, one per corner of any other face (as
    /// Far::PtexIndices numbers them, in face order).
    static int GetNumPtexFaces(const Refiner& refiner);
    /// Per ptex face, whether it lies on a hole (locations there are refused).
    static std::vector<char> GetPtexFaceHoles(const Refiner& refiner);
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
