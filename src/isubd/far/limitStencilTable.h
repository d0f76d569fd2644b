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
    /// One size and offset per stencil, then per entry its source and three weights.
    LimitStencilTableReal(int numControlVerts, const std::vector<int>& sizes,
                          const std::vector<int>& offsets, const std::vector<int>& sources,
                          const std::vector<REAL>& weights, const std::vector<REAL>& duWeights,
                          const std::vector<REAL>& dvWeights)
        : internal::LimitStencilTableBase<REAL>(numControlVerts, offsets, sizes, sources, weights,
                                                duWeights, dvWeights, {}, {}, {}, false, 0) {}
};

using LimitStencilTable = LimitStencilTableReal<float>;
using LimitStencilTableDouble = LimitStencilTableReal<double>;

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_LIMIT_STENCIL_TABLE_H
