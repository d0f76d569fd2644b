#ifndef ISUBD_STENCILS_KOBBELT_H
#define ISUBD_STENCILS_KOBBELT_H

#include "isubd/stencils/lagrangeFourPoint.h"

#include <memory>

namespace isubd {
namespace stencils {

/// \brief Kobbelt's interpolatory subdivision for quad meshes of arbitrary topology.
///
/// L. Kobbelt, "Interpolatory Subdivision on Open Quadrilateral Nets with Arbitrary
/// Topology", Computer Graphics Forum 15(3), 1996, as docs/kobbelt.md specifies it (the
/// project's specification; details the sources leave open are fixed there by derivation).
/// It is LagrangeFourPoint with n = 2 and the binary 4-point rule of tension -omega/16 (the
/// rules are written once, there). One step splits every quad into four:
///  - vertex points are the old vertices;
///  - edge points are the 4-point rule a0 (p + q) + a1 (P + Q), a0 = (8 + omega)/16,
///    a1 = -omega/16, where P is the point behind p: the opposite neighbour at a regular
///    interior vertex, a virtual point at an irregular one, 2p - m (m the mean of the
///    neighbours across interior edges of the sector) on boundaries and creases, and along
///    boundary and crease curves the next curve vertex (or 2p - q where the curve ends);
///  - face points are the mean of the 4-point rule applied to the new edge points across
///    the face in each of its two directions.
/// Crease and corner sharpness s (QuadTopology) selects the sharp rules while s >= 1; a
/// level with elements of 0 < s < 1 blends each point that reads them, (1 - s) smooth +
/// s sharp, with the largest such s its rule reads (an edge point: the edges and corners
/// at its two ends; a face point: its four edges), as docs/schemes.md details. Levels
/// without fractional sharpness take a single pass.
/// Preconditions: a manifold, consistently oriented mesh; non-quad input is split into quads
/// first, by this scheme's rules where they apply (stencils::SplitPolygons, Refiner::Create). On a
/// regular grid it equals the tensor-product binary 4-point scheme with tension omega/16.
/// Smoothness (C^1) is proven for 0 < omega < 2(sqrt5 - 1) on regular meshes; GetWarnings() reports
/// parameters outside that range, and omega > 1.66 on meshes with an interior vertex of valence 3
/// (docs/kobbelt.md).
class Kobbelt : public LagrangeFourPoint {
public:
    /// \pre omega is finite and omega > -8 (else the edge rule's weights change sign).
    /// \throw std::invalid_argument naming omega and its value otherwise.
    explicit Kobbelt(double omega = 1.0);

    std::unique_ptr<Scheme> Clone() const override { return std::make_unique<Kobbelt>(*this); }
    std::string GetName() const override { return "kobbelt"; }
    std::vector<std::string> GetWarnings(const topology::QuadTopology& mesh) const override;

    double GetOmega() const { return _omega; }
    double GetSplitOmega() const override { return _omega; }

private:
    double _omega;
};

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_KOBBELT_H
