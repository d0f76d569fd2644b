#ifndef ISUBD_STENCILS_POLYGON_SPLIT_H
#define ISUBD_STENCILS_POLYGON_SPLIT_H

#include "isubd/topology/meshTopology.h"
#include "isubd/topology/nonManifold.h"

namespace isubd {
namespace stencils {

/// \brief The first level of a mesh with faces other than quads: every k-gon split into k
/// quads, its new points placed by interpolatory rules (docs/schemes.md, "Triangles and
/// n-gons").
///
/// The topology and numbering are topology::SplitLinear's; the rows place
///  - vertex points at the old vertices (the scheme interpolates them and nothing else);
///  - edge points by the 4-point rule along boundary and crease curves; by the butterfly
///    (Dyn, Levin and Gregory 1990) between two regular interior triangle vertices, by the
///    modified butterfly's one-sided rules (Zorin, Schroeder and Sweldens 1996) where an
///    interior all-triangle end is irregular; elsewhere by Kobbelt's rule
///    a0 (p + q) + a1 (P + Q), whose points behind p and q are Kobbelt's where their faces
///    are quads and otherwise a least-squares quadratic of the end's faces laid out as
///    regular polygons (a real vertex where one lies there);
///  - face points of quads whose edge neighbours are quads by Kobbelt's face rule, of
///    other faces by a rule exact for quadratics on regular polygons (cubics on regular
///    triangle neighbourhoods).
/// The split is a level: tags of sharpness s >= 1 are sharp in it and the halves of an edge
/// get s - 1 (or OpenSubdiv's Chaikin rule under `t creasemethod chaikin`); 0 < s < 1
/// blends the rules that read the element, (1 - s) smooth + s sharp. Non-manifold parts are
/// cut first (topology::CutNonManifold): their copies are corners and their seams sharp.
/// omega is Kobbelt's tension; omega = 0 gives the linear split.
/// \pre mesh passed topology::ValidateTopology(mesh, NonManifold::Allow).
topology::SplitMesh SplitPolygons(const topology::MeshTopology& mesh, double omega);
/// The same with the mesh's cut already made (cut = topology::CutNonManifold(mesh)).
topology::SplitMesh SplitPolygons(const topology::MeshTopology& mesh,
                                  const topology::ManifoldCut& cut, double omega);

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_POLYGON_SPLIT_H
