#ifndef ISUBD_STENCILS_STAR_PATCH_H
#define ISUBD_STENCILS_STAR_PATCH_H

// Internal (not installed): the model neighbourhood of one vertex that the local
// subdivision matrix is built on, shared by the tangent masks (limitTangents.cpp) and the
// spectrum analysis (analysis/subdivisionMatrix.cpp).

#include "isubd/topology/meshTopology.h"

#include <map>
#include <tuple>

namespace isubd {
namespace stencils {

/// The vertices of `wedges` quad sectors around one vertex, wedge s spanning the spokes s
/// and s + 1 (closed: spoke `wedges` is spoke 0; open: it is a boundary spoke of its own);
/// a vertex is labelled by (wedge, a, b) on the wedge's grid, a along spoke s.
class StarPatch {
public:
    StarPatch(int wedges, int rings, bool closed = true)
        : _n(wedges)
        , _rings(rings)
        , _closed(closed) {}

    /// The canonical label of grid point (a, b) of wedge s: the centre, a spoke, or inside.
    std::tuple<int, int, int> Label(int s, int a, int b) const {
        if (a == 0 && b == 0) {
            return {0, 0, 0};
        }
        if (a == 0) {
            return {_closed ? (s + 1) % _n : s + 1, b, 0};
        }
        return {s, a, b};
    }

    int Id(int s, int a, int b) {
        auto key = Label(s, a, b);
        auto it = _ids.find(key);
        if (it != _ids.end()) {
            return it->second;
        }
        const int id = static_cast<int>(_ids.size());
        _ids.emplace(key, id);
        return id;
    }

    /// The patch's topology (its stencils do not depend on positions): face
    /// (s * rings + a) * rings + b is cell (a, b) of wedge s.
    topology::MeshTopology Build() {
        topology::MeshTopology mesh;
        for (int s = 0; s < _n; ++s) {
            for (int a = 0; a < _rings; ++a) {
                for (int b = 0; b < _rings; ++b) {
                    mesh.faceSizes.push_back(4);
                    mesh.faceVertices.insert(
                        mesh.faceVertices.end(),
                        {Id(s, a, b), Id(s, a + 1, b), Id(s, a + 1, b + 1), Id(s, a, b + 1)});
                }
            }
        }
        mesh.numVertices = static_cast<int>(_ids.size());
        return mesh;
    }

    int GetWedges() const { return _n; }
    int GetRings() const { return _rings; }
    bool IsClosed() const { return _closed; }

private:
    int _n, _rings;
    bool _closed;
    std::map<std::tuple<int, int, int>, int> _ids;
};

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_STAR_PATCH_H
