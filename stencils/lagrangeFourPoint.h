#ifndef ISUBD_STENCILS_LAGRANGE_FOUR_POINT_H
#define ISUBD_STENCILS_LAGRANGE_FOUR_POINT_H

#include "isubd/stencils/endMode.h"
#include "isubd/stencils/scheme.h"

#include <memory>
#include <string>

namespace isubd {
namespace mask {
class LagrangeMask;
}
namespace stencils {

/// \brief The n x m 4-point interpolatory Lagrange schemes on quad meshes of arbitrary
/// topology: Kobbelt's construction carried to every arity (docs/schemes.md, "n-ary
/// schemes on any topology"; docs/kobbelt.md for n = 2).
///
/// One step splits every quad into n x m; the old vertices stay. Along an edge of arity k
/// the k - 1 new points are the curve rule of shift s = 1 .. k-1 on (P, p, q, Q): P behind
/// p is the opposite neighbour at a regular interior vertex, a virtual point built from the
/// rings of an irregular one (weight c_s, derived per shift), 2p - m on boundaries and
/// creases, and along boundary and crease curves the next curve vertex (2p - q where the
/// curve ends). The (n-1)(m-1) face points are the mean of the curve rule applied to the
/// new edge points in each of the face's two directions, along the refined net's lines
/// (they follow quad strips, so they exist whatever the valences). Sharpness, holes and
/// non-manifold input are treated as Kobbelt's scheme treats them.
///
/// With n = 2 and the binary 4-point mask of tension w this is Kobbelt's scheme with
/// omega = -16 w (Kobbelt derives from it). On a regular grid without tags it equals the
/// tensor product of the two curve schemes (LagrangeGrid). Different rules per
/// direction need a direction class on every edge (the quad strips 2-coloured; Prepare).
class LagrangeFourPoint : public Scheme {
public:
    /// \pre both masks have 4 points (N = 0), the points behind an irregular vertex being
    /// derived for those.
    /// \throw std::invalid_argument otherwise.
    LagrangeFourPoint(const mask::LagrangeMask& maskU, const mask::LagrangeMask& maskV,
                      EndMode ends = EndMode::Paper);
    /// The 4-point rules of arities n (u) and m (v) with their default (Lagrange) tension,
    /// for callers that include no exact arithmetic (the renderer headers).
    /// \throw std::invalid_argument for an arity outside 2 .. mask::LagrangeMask::kMaxArity.
    LagrangeFourPoint(int arityU, int arityV, EndMode ends = EndMode::Paper);

    std::unique_ptr<Scheme> Clone() const override {
        return std::make_unique<LagrangeFourPoint>(*this);
    }
    std::string GetName() const override;
    /// Labels the direction classes when the two directions' rules differ; refuses, naming
    /// an edge of a quad strip that would need both classes, when that is impossible.
    void Prepare(topology::QuadTopology& level0) const override;
    bool AcceptsAnyPolygons() const override { return true; }
    bool ModelsTags() const override { return true; }
    /// The binary scheme's own tension (-16 times its far weight) when both directions are
    /// binary with one rule, else 1 (the plain binary 4-point rule).
    double GetSplitOmega() const override;
    int GetArity(int directionClass) const override { return _arity[directionClass]; }
    int GetLevelStencilSizeBound() const override { return 64; }
    double GetFactorizedStencilSize(int level) const override;

    std::unique_ptr<LevelMasks>
    CreateLevelMasks(const topology::QuadRefinement& refinement) const override;
    /// Inside: the left eigenvectors of the subdominant pair of the local subdivision
    /// matrix of the vertex's fan (n = m); on boundary and crease curves: the curve's exact
    /// derivative along, each side's eigenvector across; one-ring differences at curve ends
    /// and where the neighbourhood is not a fan's (docs/limit.md).
    LimitTangents GetLimitTangents(const topology::QuadTopology& level, int vertex) const override;

    /// Its curve masks: on a regular region without tags the rules are their tensor product.
    const mask::LagrangeMask* GetRegularCurveMask(int directionClass) const override;

    /// The weight c of the virtual point behind an irregular interior vertex in the rule of
    /// shift s (1 .. arity-1, counted from that vertex) of direction class d.
    double GetVirtualWeight(int directionClass, int shift) const;
    /// Whether both directions have the same curve scheme.
    bool HasSameRules() const;

    /// The curve rules, the virtual-point weights and the derived tangent masks
    /// (lagrangeFourPointRules.h; made in lagrangeFourPoint.cpp, the fan cache in
    /// lagrangeFourPointTangents.cpp).
    struct Rules;

private:
    // Shared by copies, and held by pointer so that this header needs no exact arithmetic.
    std::shared_ptr<Rules> _rules;
    int _arity[2];
};

/// The name of the tensor product of two curve masks: "lagrange-3ary-4pt" when both are
/// the same, else "lagrange-2x3ary-4x4pt".
std::string GetSurfaceSchemeName(const mask::LagrangeMask& maskU, const mask::LagrangeMask& maskV);

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_LAGRANGE_FOUR_POINT_H
