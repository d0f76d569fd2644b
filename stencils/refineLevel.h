#ifndef ISUBD_STENCILS_REFINE_LEVEL_H
#define ISUBD_STENCILS_REFINE_LEVEL_H

#include "isubd/stencils/point.h"
#include "isubd/stencils/scheme.h"
#include "isubd/stencils/sparseStencil.h"

namespace isubd {
namespace stencils {

/// \file
/// \brief The one driver of every scheme's rules: one refinement step, dst[c] for every
/// child vertex c of `refinement` from src over the parent's vertices, by the scheme's
/// masks (Scheme::CreateLevelMasks). It owns the loops: the phases in order, each one's
/// groups in parallel (OpenMP), an exception thrown by a mask carried out of the parallel
/// region once, and the blend of levels with fractional sharpness. Direct refinement (on
/// positions), the stencil factories (on sparse stencils) and far::PrimvarRefiner all come
/// here.

void RefineLevel(const Scheme& scheme, const topology::QuadRefinement& refinement,
                 const Point3d* src, Point3d* dst);
void RefineLevel(const Scheme& scheme, const topology::QuadRefinement& refinement,
                 const SparseStencil<double>* src, SparseStencil<double>* dst);

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_REFINE_LEVEL_H
