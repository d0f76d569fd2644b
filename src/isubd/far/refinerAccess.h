#ifndef ISUBD_FAR_REFINER_ACCESS_H
#define ISUBD_FAR_REFINER_ACCESS_H

#include "isubd/far/refiner.h"
#include "isubd/topology/quadRefinement.h"
#include "isubd/topology/quadTopology.h"

namespace isubd {
namespace far {
namespace internal {

/// \brief isubd's own access to a Refiner's internals, which its public interface keeps
/// out of a renderer's view (as Far's factories are friends of TopologyRefiner): the
/// levels' full topology, the refinements with the rules' data, and the one-shot path
/// that frees each level once the next one's vertex data exists (far::RefineOneShot, the
/// command line's memory path).
struct RefinerAccess {
    /// Level `level`'s topology (0 <= level <= GetMaxLevel()).
    static const topology::QuadTopology& GetLevel(const Refiner& refiner, int level) {
        return refiner.GetQuadLevel(level);
    }
    /// The refinement from level - 1 to level (1 <= level <= GetMaxLevel()).
    static const topology::QuadRefinement& GetRefinement(const Refiner& refiner, int level) {
        return *refiner._refinements.at(level - 1);
    }

    /// Refines to maxLevel with the last level's faces deferred (it has its vertex count,
    /// for PrimvarRefiner, and nothing else until FinishLastLevel()).
    /// \pre refiner.GetMaxLevel() < maxLevel.
    static void RefineUniformDeferringLastFaces(Refiner& refiner, int maxLevel);
    /// Builds the deferred faces of the last level and frees the level before it: its
    /// rings first, so that the faces reuse their memory. Call it once the last level's
    /// vertex data exists; the level before it is then empty, as after ReleaseLevel().
    static void FinishLastLevel(Refiner& refiner);
    /// Frees the terms of level 0's rows over the control vertices (the smooth split's, a
    /// cut's copies), for one-shot refinement once level 0's vertex data exists: the split's
    /// rows are a level's worth of memory. The row count stays (GetNumControlVertices() is
    /// unchanged); neither tables nor PrimvarRefiner::InterpolateControl may use them again.
    static void ReleaseControlRows(Refiner& refiner);
    /// Frees the topology of `level` and the rules' data of the refinement that made it, for
    /// one-shot refinement that keeps two levels at a time: call it once the vertex data
    /// of level + 1 exists. The level is empty afterwards, and neither tables nor
    /// PrimvarRefiner may use levels <= level + 1 again.
    /// \pre level + 1 <= refiner.GetMaxLevel().
    static void ReleaseLevel(Refiner& refiner, int level);
    /// The last level's emitted mesh (holes left out, twins emitted once), moved out of the
    /// refiner, which is then empty: for one-shot output.
    /// \pre refiner.GetMaxLevel() >= refiner.GetFirstRefinedLevel().
    static topology::QuadTopology::EmittedMesh TakeLastLevelMesh(Refiner& refiner);
};

} // namespace internal
} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_REFINER_ACCESS_H
