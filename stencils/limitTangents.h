#ifndef ISUBD_STENCILS_LIMIT_TANGENTS_H
#define ISUBD_STENCILS_LIMIT_TANGENTS_H

#include "isubd/topology/quadTopology.h"

#include <functional>
#include <utility>
#include <vector>

namespace isubd {
namespace stencils {

class Scheme;

/// \file
/// The building blocks of the schemes' limit tangents (Scheme::GetLimitTangents,
/// docs/limit.md): exact masks where the neighbourhood is one the mask was derived for,
/// consistent one-ring differences elsewhere.

/// Weighted vertices of one level.
using TangentTerms = std::vector<std::pair<int, double>>;

/// Two tangents of the limit surface at a vertex, as weights over the vertices of its
/// level, in units of that level's vertex spacing: du toward the vertex's first ring edge
/// (QuadTopology::GetVertexEdge(v, 0)), dv so that du x dv points to the side the faces
/// face (counter-clockwise). The weights of each sum to 0. duClass and dvClass are the
/// direction classes whose arity scales them to the control mesh's parameter.
struct LimitTangents {
    TangentTerms du, dv;
    int duClass = 0, dvClass = 1;
    /// How they were made: exact for the neighbourhood (a mask of docs/limit.md applied
    /// where its derivation holds) or a consistent approximation.
    bool exact = false;
    /// Where both are one closed fan's exact eigenvectors: their eigenvalue, the factor by
    /// which they shrink from one level to the next at the same vertex; 0 elsewhere.
    double lambda = 0;
};

/// The left eigenvectors of a scheme's local subdivision matrix at the centre of a model
/// neighbourhood (StarPatch), as weights per vertex label (wedge, a, b), for the two
/// tangent directions.
///  - closed fans of `wedges` faces: the subdominant pair's cosine and sine modes
///    (du toward spoke 0, dv a quarter turn on);
///  - open fans (a boundary or one side of a crease): only dv, the mode across the curve
///    (symmetric under the mirror that swaps the two boundary spokes); the curve's own
///    tangent is the curve scheme's derivative mask.
/// Normalised so that the derivatives are in the parameter of the characteristic map
/// scaled to put the first ring at distance 1: on a regular grid, the level's spacing.
/// Found by power iteration of the mode's difference functional (the mode is invariant,
/// so no other eigenvalue of its size enters); `converged` is false if 1000 steps did not
/// settle to 1e-13 (then the masks are the last iterate, still consistent differences).
struct FanMasks {
    int wedges = 0;
    bool closed = true;
    int rings = 0;     ///< the largest a or b with a non-zero weight
    double lambda = 0; ///< the mode's eigenvalue
    bool converged = false;
    struct Weight {
        int s, a, b;
        double weight;
    };
    std::vector<Weight> du, dv; ///< du empty for open fans
};

/// Computes them from the scheme's own rules on a model neighbourhood of `rings` + 4
/// rings (so that the model's boundary cannot reach the labels), `rings` >= 2.
/// \throw std::invalid_argument if the scheme's stencils reach beyond it.
FanMasks ComputeFanMasks(const Scheme& scheme, int wedges, bool closed, int rings = 3);

/// Adds a fan's masks at vertex v (du to out.du, dv to out.dv, times scale): wedge s is
/// the face GetVertexFace(v, firstWedge + s) (cyclically), its grid walked across faces once.
/// Returns false, adding nothing, if the walk leaves the mesh.
bool AddFanMasks(const topology::QuadTopology& mesh, int v, int firstWedge, const FanMasks& fan,
                 double scale, LimitTangents& out);

/// The vertices after v along a line that leaves v by ring edge `ringEdge`: next(w,
/// arrivalEdge) gives the edge to continue by at w (or -1 to stop there, w included).
std::vector<int> WalkLine(const topology::QuadTopology& mesh, int v, int ringEdge, int count,
                          const std::function<int(int, int)>& next);

/// The edge of interior valence-4 vertex w opposite `edge` (a grid line going straight
/// on), or -1 at any other vertex.
int GetOppositeEdge(const topology::QuadTopology& mesh, int w, int edge);

/// Adds a centred derivative mask (weights on -h .. h, h = (size - 1) / 2) on the line
/// backward[h-1] .. backward[0], v, forward[0] .. forward[h-1]; returns false, adding
/// nothing, if either side is shorter than h.
bool AddLineMask(const std::vector<double>& mask, const std::vector<int>& backward, int v,
                 const std::vector<int>& forward, double scale, TangentTerms& out);

/// One-ring differences (q_j - v) with cosine and sine weights: a closed fan spreads its
/// spokes over a full turn, an open one over `openAngle` (pi on a smooth boundary, pi/2
/// at a corner). Consistent (first order) everywhere; the fallback.
LimitTangents GetRingTangents(const topology::QuadTopology& mesh, int v, double openAngle);

/// Tangents on a tensor-product grid: at an interior vertex of valence 4 whose grid lines
/// reach far enough, the curve schemes' derivative masks along its two lines (masks[c]
/// for edges of direction class c; exact); elsewhere GetRingTangents (pi/2 on a corner).
LimitTangents GetGridTangents(const topology::QuadTopology& mesh, int v,
                              const std::vector<double> (&masks)[2]);

/// Merges repeated vertices and drops weights below 1e-14 of the largest.
void Compact(TangentTerms& terms);

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_LIMIT_TANGENTS_H
