#include "isubd/stencils/lagrangeFourPointBehind.h"

#include "isubd/stencils/virtualPoint.h"
#include "isubd/topology/quadTopology.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace isubd {
namespace stencils {
namespace internal {
namespace quad {

namespace {

using topology::QuadTopology;

// The virtual point behind interior vertex p of valence n != 4, opposite q_k (its ring in
// the order of p's edges and faces).
void AddVirtualPoint(const QuadTopology& mesh, int p, int k, double c, double scale, Terms& out) {
    const int n = mesh.GetNumVertexFaces(p);
    auto wrap = [n](int i) {
        const int j = i % n;
        return j < 0 ? j + n : j;
    };
    auto q = [&](int i) { return Other(mesh, mesh.GetVertexEdge(p, wrap(i)), p); };
    auto r = [&](int i) {
        const int j = wrap(i);
        return mesh.GetFaceVertices(
            mesh.GetVertexFace(p, j))[(mesh.GetVertexFaceCorner(p, j) + 2) & 3];
    };
    internal::AddVirtualPoint(n, k, c, scale, q, r, out);
}

// P = 2p - m, m the mean of p's neighbours across the interior edges of the sector (the
// fan between two curve edges) that holds interior edge `k` of p's ring.
void AddSectorReflection(const TagView& tags, int p, int k, double scale, Terms& out) {
    const QuadTopology& mesh = tags.mesh;
    const int m = mesh.GetNumVertexEdges(p);
    const bool cyclic = !mesh.IsVertexBoundary(p);
    std::vector<int> sector = {mesh.GetVertexEdge(p, k)};
    for (int step : {1, -1}) {
        for (int i = k + step, count = 1; count < m; i += step, ++count) {
            if (!cyclic && (i < 0 || i >= m)) {
                break;
            }
            const int e = mesh.GetVertexEdge(p, ((i % m) + m) % m);
            if (IsCurveEdge(tags, e)) {
                break;
            }
            sector.push_back(e);
        }
    }
    // On a cyclic ring without curve edges on one side both walks meet: keep each once.
    std::sort(sector.begin(), sector.end());
    sector.erase(std::unique(sector.begin(), sector.end()), sector.end());
    std::vector<int> neighbours;
    neighbours.reserve(sector.size());
    for (int e : sector) {
        neighbours.push_back(Other(mesh, e, p));
    }
    internal::AddSectorReflection(p, neighbours, scale, out);
}

} // namespace

void AddBehind(const TagView& tags, int p, int edge, double c, double scale, Terms& out) {
    const QuadTopology& mesh = tags.mesh;
    const int q = Other(mesh, edge, p);
    if (IsCurveEdge(tags, edge)) {
        if (EndsCurve(tags, p)) {
            out.emplace_back(p, 2 * scale); // f_-1 = 2 f_0 - f_1
            out.emplace_back(q, -scale);
            return;
        }
        for (int i = 0; i < mesh.GetNumVertexEdges(p); ++i) {
            const int e = mesh.GetVertexEdge(p, i);
            if (e != edge && IsCurveEdge(tags, e)) {
                out.emplace_back(Other(mesh, e, p), scale); // the curve goes on
                return;
            }
        }
    }
    int k = 0;
    while (k < mesh.GetNumVertexEdges(p) && mesh.GetVertexEdge(p, k) != edge) {
        ++k;
    }
    if (k == mesh.GetNumVertexEdges(p)) {
        throw std::logic_error("edge not at vertex");
    }
    if (CountCurveEdges(tags, p) > 0) {
        AddSectorReflection(tags, p, k, scale, out);
    } else if (mesh.GetNumVertexEdges(p) == 4) {
        out.emplace_back(Other(mesh, mesh.GetVertexEdge(p, (k + 2) % 4), p), scale);
    } else {
        AddVirtualPoint(mesh, p, k, c, scale, out);
    }
}

} // namespace quad
} // namespace internal
} // namespace stencils
} // namespace isubd
