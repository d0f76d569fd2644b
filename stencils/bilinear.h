#ifndef ISUBD_STENCILS_BILINEAR_H
#define ISUBD_STENCILS_BILINEAR_H

#include "isubd/stencils/scheme.h"

#include <memory>
#include <string>

namespace isubd {
namespace stencils {

/// \brief Bilinear subdivision of quad meshes: the old vertices stay, edge points are the
/// edges' midpoints, face points the faces' centroids (Kobbelt's rules at omega = 0).
///
/// The smallest scheme, and the example of docs/architecture.md: a scheme is its masks
/// (bilinear.cpp is one class of them), and stencils::RefineLevel does the rest. It is not
/// registered under a name (schemeRegistry.cpp), since the smooth schemes subsume it.
class Bilinear : public Scheme {
public:
    std::unique_ptr<Scheme> Clone() const override { return std::make_unique<Bilinear>(*this); }
    std::string GetName() const override { return "bilinear"; }
    void Prepare(topology::QuadTopology&) const override {} // any quad mesh
    int GetArity(int) const override { return 2; }
    int GetLevelStencilSizeBound() const override { return 4; }
    /// A point of a level lies in one control face: at most its four corners.
    double GetFactorizedStencilSize(int level) const override { return level == 0 ? 1 : 4; }
    std::unique_ptr<LevelMasks>
    CreateLevelMasks(const topology::QuadRefinement& refinement) const override;
    /// One-ring differences: the limit surface is only C^0 at the mesh's edges.
    LimitTangents GetLimitTangents(const topology::QuadTopology& level, int vertex) const override;
};

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_BILINEAR_H
