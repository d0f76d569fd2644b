#ifndef ISUBD_FAR_STENCIL_TABLE_FACTORY_H
#define ISUBD_FAR_STENCIL_TABLE_FACTORY_H

#include "isubd/far/refiner.h"
#include "isubd/far/stencilTable.h"

#include <cstdint>
#include <functional>
#include <memory>

namespace isubd {
namespace far {

/// \brief Builds the stencil tables of a scheme: the counterpart of
/// Far::StencilTableFactory for isubd's schemes.
///
/// Each level's own stencils come from running the scheme's rules on sparse stencils (the
/// point facade); factorized tables compose them level by level, sparsely, in double
/// precision. The float table is rounded from the double weights at the end.
class StencilTableFactory {
public:
    /// Modelled on Far::StencilTableFactory::Options.
    struct Options {
        /// Number of refinement levels.
        int maxLevel = 1;
        /// Stencils for every level 1..maxLevel, or only for the last one.
        bool generateIntermediateLevels = true;
        /// With intermediate levels: every stencil over the control vertices (true), or
        /// each level over the one before it, "cascading" (false). Ignored without
        /// intermediate levels (the last level is then always factorized).
        bool factorizeIntermediateLevels = true;
        /// Start the table with an identity stencil per control vertex.
        bool generateControlVerts = false;
        /// Weights of magnitude below this are dropped, their sum added to the largest
        /// weight of the stencil so that it still sums to 1. 0 keeps every weight.
        double weightTolerance = 0.0;
        /// Also build the table in double precision (Result::tableDouble), e.g. for export.
        bool generateDoubleTable = false;
        /// Refuse (std::length_error, before any work) a request estimated to need more.
        std::uint64_t memoryLimit = std::uint64_t(4) << 30;
        /// Called before each level is composed, with the level and maxLevel (e.g. to show
        /// progress); may be empty.
        std::function<void(int level, int maxLevel)> progress;
    };

    struct Result {
        std::unique_ptr<StencilTable> table;             ///< float, for Osd and Far
        std::unique_ptr<StencilTableDouble> tableDouble; ///< the same in double, if asked
    };

    /// Builds the tables of the levels `refiner` holds, up to options.maxLevel (as
    /// Far::StencilTableFactory does); refine it first (Refiner::RefineUniform, after
    /// CheckMemory to refuse a request that would not fit before any work).
    /// \throw std::invalid_argument if the refiner holds no refined level;
    /// std::length_error if the tables are estimated to need more than options.memoryLimit.
    static Result Create(const Refiner& refiner, const Options& options);

    /// The memory estimate Create() checks against options.memoryLimit, in bytes: topology
    /// of every level, composition, and both tables; it saturates at UINT64_MAX.
    /// CheckMemory() throws std::length_error with the estimate and the limit in the
    /// message when it exceeds the limit, or when options.maxLevel is more levels than any
    /// mesh can hold (far::GetDeepestLevelAllowed).
    /// Both read the refiner's scheme and level 0 only: call them before RefineUniform.
    static std::uint64_t EstimateMemory(const Refiner& refiner, const Options& options);
    static void CheckMemory(const Refiner& refiner, const Options& options);
};

/// Formats a byte count, e.g. "1.5 GiB".
std::string FormatBytes(std::uint64_t bytes);

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_STENCIL_TABLE_FACTORY_H
