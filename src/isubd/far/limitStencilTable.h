#ifndef ISUBD_FAR_LIMIT_STENCIL_TABLE_H
#define ISUBD_FAR_LIMIT_STENCIL_TABLE_H

#include "isubd/far/stencilTable.h"

#include <opensubdiv/far/stencilTable.h>

#include <vector>

namespace isubd {
namespace far {

namespace internal {
template <class REAL>
using LimitStencilTableBase =
    FarClass<REAL, OpenSubdiv::Far::LimitStencilTable, OpenSubdiv::Far::LimitStencilTableReal>;
} // namespace internal

/// \brief Limit stencils built by isubd (LimitStencilTableFactory): a real OpenSubdiv
/// Far::LimitStencilTable (Far::LimitStencilTableReal<double> for double), so that
/// Osd::CpuEvaluator / OmpEvaluator::EvalStencils with du and dv outputs, and Far's
/// UpdateValues / UpdateDerivs, apply it unchanged. One stencil per vertex of the refined
/// level: the position (the vertex itself, the schemes interpolate) and two tangents, all
/// over the same control vertices. No second derivatives.
template <class REAL>
class LimitStencilTableReal : public internal::LimitStencilTableBase<REAL> {
public:
    /// One size and offset per stencil, then per entry its source and three weights, all
    /// moved into the Far table without a copy.
    LimitStencilTableReal(int numControlVerts, std::vector<int> sizes, std::vector<int> offsets,
                          std::vector<int> sources, std::vector<REAL> weights,
                          std::vector<REAL> duWeights, std::vector<REAL> dvWeights)
        : internal::LimitStencilTableBase<REAL>(numControlVerts, {}, {}, {}, {}, {}, {}, {}, {}, {},
                                                false, 0) {
        this->_sizes.swap(sizes);
        this->_offsets.swap(offsets);
        this->_indices.swap(sources);
        this->_weights.swap(weights);
        // Far keeps the derivative weights private and its constructor copies them (a table
        // of 10^5 stencils is 10^8 bytes); this object is not const, so the references
        // its getters return may be written through.
        using Weights = std::vector<REAL>;
        const_cast<Weights&>(this->GetDuWeights()).swap(duWeights);
        const_cast<Weights&>(this->GetDvWeights()).swap(dvWeights);
    }
};

using LimitStencilTable = LimitStencilTableReal<float>;
using LimitStencilTableDouble = LimitStencilTableReal<double>;

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_LIMIT_STENCIL_TABLE_H
