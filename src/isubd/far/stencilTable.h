#ifndef ISUBD_FAR_STENCIL_TABLE_H
#define ISUBD_FAR_STENCIL_TABLE_H

#include <opensubdiv/far/stencilTable.h>

#include <type_traits>
#include <vector>

namespace isubd {
namespace far {

/// How a table's stencils map onto the refined vertices.
struct StencilLayout {
    int numControlVertices = 0;
    /// The table starts with one identity stencil per control vertex.
    bool controlVertexStencils = false;
    /// Every stencil is over the control vertices (else, per level: level k's stencils are
    /// over the vertex buffer [control | level 1 | ... | level k-1]).
    bool factorized = true;
    /// First level held (1 unless intermediate levels are left out) and the last.
    int firstLevel = 1, lastLevel = 1;
    /// levelBegin[i] .. levelBegin[i+1]: the stencils of level firstLevel + i.
    std::vector<int> levelBegin;
};

namespace internal {
/// Far's class for weights of type REAL: in float its own class (the one Osd's evaluators
/// take), else the template.
template <class REAL, class FLOAT_CLASS, template <class> class REAL_CLASS>
using FarClass = typename std::conditional<std::is_same<REAL, float>::value, FLOAT_CLASS,
                                           REAL_CLASS<REAL>>::type;
template <class REAL>
using StencilTableBase =
    FarClass<REAL, OpenSubdiv::Far::StencilTable, OpenSubdiv::Far::StencilTableReal>;
} // namespace internal

/// \brief A stencil table built by isubd: a real OpenSubdiv Far::StencilTable (for float;
/// Far::StencilTableReal<double> for double), so that Osd's evaluators and Far's
/// UpdateValues apply it unchanged, plus its layout over the refinement levels.
template <class REAL>
class StencilTableReal : public internal::StencilTableBase<REAL> {
public:
    /// Takes the arrays of every stencil (one size and offset per stencil, then the
    /// sources and weights), moving them into the Far table without a copy.
    StencilTableReal(int numControlVerts, std::vector<int> sizes, std::vector<int> offsets,
                     std::vector<int> sources, std::vector<REAL> weights, StencilLayout layout)
        : internal::StencilTableBase<REAL>(numControlVerts)
        , _layout(std::move(layout)) {
        this->_sizes.swap(sizes);
        this->_offsets.swap(offsets);
        this->_indices.swap(sources);
        this->_weights.swap(weights);
    }

    const StencilLayout& GetLayout() const { return _layout; }

    /// The number of weights in use (Far's GetWeights() may hold more).
    std::size_t GetNumWeights() const { return this->GetControlIndices().size(); }

    /// Bytes of the stencil data (sizes, offsets, indices, weights).
    std::size_t GetNumBytes() const {
        return this->GetNumStencils() * 2 * sizeof(int) +
               GetNumWeights() * (sizeof(int) + sizeof(REAL));
    }

private:
    StencilLayout _layout;
};

using StencilTable = StencilTableReal<float>;
using StencilTableDouble = StencilTableReal<double>;

/// The stencils `rows` of a factorized table of one level, in that order: e.g. the
/// vertices a refined mesh emits (topology::QuadTopology::GetEmittedMesh), without the
/// copies that non-manifold input needs.
template <class REAL>
StencilTableReal<REAL> SelectStencils(const StencilTableReal<REAL>& table,
                                      const std::vector<int>& rows) {
    std::vector<int> sizes, offsets, sources;
    std::vector<REAL> weights;
    for (int r : rows) {
        const int begin = table.GetOffsets()[r], size = table.GetSizes()[r];
        sizes.push_back(size);
        offsets.push_back(static_cast<int>(sources.size()));
        sources.insert(sources.end(), table.GetControlIndices().begin() + begin,
                       table.GetControlIndices().begin() + begin + size);
        weights.insert(weights.end(), table.GetWeights().begin() + begin,
                       table.GetWeights().begin() + begin + size);
    }
    StencilLayout layout = table.GetLayout();
    layout.levelBegin = {0, static_cast<int>(rows.size())};
    return StencilTableReal<REAL>(table.GetNumControlVertices(), std::move(sizes),
                                  std::move(offsets), std::move(sources), std::move(weights),
                                  std::move(layout));
}

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_STENCIL_TABLE_H
