#ifndef ISUBD_FAR_LEVEL_ROWS_H
#define ISUBD_FAR_LEVEL_ROWS_H

// Internal: not installed. The rows that the table factory composes and PrimvarRefiner
// applies to primvars of other types, built one way for both (stencilTableFactory.cpp).

#include "isubd/far/refiner.h"
#include "isubd/topology/compressedRows.h"

namespace isubd {
namespace far {
namespace internal {

/// The stencils of `level` over the vertices of level - 1: the scheme's masks run on
/// identity stencils (the point facade), in parallel.
/// \pre 1 <= level <= refiner.GetMaxLevel()
topology::CompressedRows BuildLevelRows(const Refiner& refiner, int level);

} // namespace internal
} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_LEVEL_ROWS_H
