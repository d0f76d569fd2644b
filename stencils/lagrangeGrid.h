#ifndef ISUBD_STENCILS_LAGRANGE_GRID_H
#define ISUBD_STENCILS_LAGRANGE_GRID_H

#include "isubd/stencils/endMode.h"
#include "isubd/stencils/scheme.h"

#include <memory>
#include <string>

namespace isubd {
namespace mask {
class LagrangeMask;
}
namespace stencils {

/// \brief The n x m tensor product of two (2N+4)-point interpolatory curve schemes on
/// regular quad meshes (Khan, Batool and Mukhtar 2014, (3.1)-(3.8), corrected as in
/// docs/errata.md).
///
/// The new point at parameter (i + s1/n, j + s2/m) is
///   sum_mu sum_nu w_mu(s1) w'_nu(s2) f_{i+mu, j+nu}.
/// That is the rule on plain grids, closed or open in each direction (interior vertices
/// of valence 4, boundary vertices of valence 3, corners of valence 2, no tags). With 4
/// points (N = 0) every other mesh, of any topology and with tags, is refined by
/// LagrangeFourPoint with the same curve schemes, which equals the tensor product on plain
/// grids; with more points other meshes are refused. Preconditions, checked by Prepare():
/// for two different curve schemes, a consistent labelling of the two directions, the first
/// along edge 0 of face 0. On an open side, the points beyond the boundary are the
/// auxiliary points of the curve scheme's end mode, taken along each axis, and at a corner
/// their tensor product (docs/math.md section 5). An open axis needs the curve scheme's
/// minimum number of points.
class LagrangeGrid : public Scheme {
public:
    /// The n x m tensor product of two exact masks (mask/lagrangeMask.h).
    LagrangeGrid(const mask::LagrangeMask& maskU, const mask::LagrangeMask& maskV, EndMode ends);
    /// The same with the default (Lagrange) tensions: n x m arity, 2N+4 x 2M+4 points.
    /// \pre 2 <= n, m and points even and at least 4 (mask::LagrangeMask's limits).
    /// \throw std::invalid_argument naming the parameter otherwise.
    LagrangeGrid(int arityU, int arityV, int pointsU, int pointsV, EndMode ends = EndMode::Paper);

    std::unique_ptr<Scheme> Clone() const override { return std::make_unique<LagrangeGrid>(*this); }
    std::string GetName() const override;
    /// Plain grids (regular, without tags): the tensor product. Any other mesh takes
    /// LagrangeFourPoint's rules with the same curve schemes (4 points only; refused otherwise,
    /// naming the first irregular vertex).
    void Prepare(topology::QuadTopology& level0) const override;
    /// With 4 points: any polygons, split first, and tags, as LagrangeFourPoint.
    bool AcceptsAnyPolygons() const override;
    double GetSplitOmega() const override;
    bool ModelsTags() const override;
    int GetArity(int directionClass) const override { return _arity[directionClass]; }
    int GetLevelStencilSizeBound() const override;
    /// Twice the support radius (n(N+2) - 1)/(n - 1) of the basis functions along a
    /// direction, in coarse edge lengths.
    double GetFactorizedReach(int directionClass) const;
    double GetFactorizedStencilSize(int level) const override;

    std::unique_ptr<LevelMasks>
    CreateLevelMasks(const topology::QuadRefinement& refinement) const override;
    /// The curve schemes' exact derivative masks along both grid lines (mask/
    /// derivativeMask.h) where the lines reach far enough, one-ring differences near the
    /// sides of an open grid.
    LimitTangents GetLimitTangents(const topology::QuadTopology& level, int vertex) const override;
    /// With 4 points, the 4-point rules it takes beyond grids (their curve masks); else none.
    const mask::LagrangeMask* GetRegularCurveMask(int directionClass) const override;

private:
    // The masks and their curve rules (lagrangeGrid.cpp), shared by copies and held by
    // pointer so that this header needs no exact arithmetic (GMP).
    struct Rules;
    std::shared_ptr<Rules> _rules;
    int _arity[2];
};

/// Whether a level is a regular grid (valence 4 inside, 3 on a boundary, 2 at a corner)
/// without sharp edges, corners, holes or non-manifold twins: where the tensor product
/// applies.
bool IsPlainGrid(const topology::QuadTopology& mesh);

/// Refuses a mesh that is not a regular grid: names the first vertex whose valence is
/// not 4 (interior), 3 (boundary) or 2 (corner), and says that `why` (a scheme's name)
/// needs a grid.
void CheckRegularGrid(const topology::QuadTopology& mesh, const std::string& why);

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_LAGRANGE_GRID_H
