#ifndef ISUBD_FAR_REFINER_H
#define ISUBD_FAR_REFINER_H

#include "isubd/stencils/scheme.h"
#include "isubd/topology/polygonMesh.h"
#include "isubd/topology/quadRefinement.h"

#include <memory>
#include <string>
#include <vector>

namespace isubd {
namespace far {

/// Level-0 vertices as combinations of the control vertices, when they differ (e.g. the
/// linear split that turns non-quad input into quads). Row v: indices/weights
/// [offsets[v], offsets[v+1]). Empty offsets: level 0 is the control mesh itself.
struct ControlMap {
    int numControlVertices = 0;
    std::vector<int> offsets, indices;
    std::vector<double> weights;

    bool IsIdentity() const { return offsets.empty(); }
};

/// \brief Uniform refinement of a quad mesh's topology by a scheme, level by level, and
/// interpolation of vertex data through the scheme's rules (the roles of
/// Far::TopologyRefiner and Far::PrimvarRefiner).
class Refiner {
public:
    /// Keeps a copy of the scheme and prepares level 0 for it (Scheme::Prepare); throws
    /// std::invalid_argument naming the offending vertex or face if the scheme cannot
    /// refine it.
    Refiner(const stencils::Scheme& scheme, topology::QuadTopology level0, ControlMap map = {});

    /// From a polygon mesh: validates it (ValidatePolygonMesh), splits it linearly if it is
    /// not all quads and the scheme takes any polygons, applies its tags if the scheme
    /// models them, and prepares level 0. Warnings (isolated vertices, ignored tags,
    /// parameters outside the scheme's proven range) are appended to `warnings`.
    static std::unique_ptr<Refiner> Create(const stencils::Scheme& scheme,
                                           const topology::PolygonMesh& mesh,
                                           std::vector<std::string>* warnings = nullptr);

    /// Refines to maxLevel (adds the missing levels). As in Far, the last level gets only
    /// faces and edges unless fullTopologyInLastLevel; refining further completes it.
    void RefineUniform(int maxLevel, bool fullTopologyInLastLevel = false);

    const stencils::Scheme& GetScheme() const { return *_scheme; }
    int GetMaxLevel() const { return static_cast<int>(_refinements.size()); }
    const topology::QuadTopology& GetLevel(int level) const;
    /// The refinement from level - 1 to level (level >= 1).
    const topology::QuadRefinement& GetRefinement(int level) const {
        return *_refinements.at(level - 1);
    }

    /// The control vertices: those of the input mesh (before any split).
    int GetNumControlVertices() const {
        return _map.IsIdentity() ? GetLevel(0).GetNumVertices() : _map.numControlVertices;
    }
    const ControlMap& GetControlMap() const { return _map; }

    /// Level-0 vertex data from control vertex data (a copy unless the input was split).
    template <class T>
    void InterpolateControl(const T* control, T* level0) const;

    /// One level of the rules: dst holds the vertices of `level`, src those of level - 1.
    template <class T>
    void Interpolate(int level, const T* src, T* dst) const {
        _scheme->Refine(GetRefinement(level), src, dst);
    }

private:
    std::unique_ptr<stencils::Scheme> _scheme;
    std::unique_ptr<topology::QuadTopology> _level0;
    ControlMap _map;
    std::vector<std::unique_ptr<topology::QuadRefinement>> _refinements;
};

template <class T>
void Refiner::InterpolateControl(const T* control, T* level0) const {
    const int n = GetLevel(0).GetNumVertices();
    for (int v = 0; v < n; ++v) {
        level0[v].Clear();
        if (_map.IsIdentity()) {
            level0[v].AddWithWeight(control[v], 1.0);
            continue;
        }
        for (int k = _map.offsets[v]; k < _map.offsets[v + 1]; ++k) {
            level0[v].AddWithWeight(control[_map.indices[k]], _map.weights[k]);
        }
    }
}

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_REFINER_H
