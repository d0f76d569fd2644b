#include "isubd/stencils/terms.h"

namespace isubd {
namespace stencils {
namespace internal {

topology::CompressedRows AssembleRows(RowChunks chunks) {
    const int numChunks = static_cast<int>(chunks.indices.size());
    topology::CompressedRows table;
    table.offsets = std::move(chunks.offsets);
    std::partial_sum(table.offsets.begin(), table.offsets.end(), table.offsets.begin());
    table.indices.resize(static_cast<std::size_t>(table.offsets.back()));
    table.weights.resize(static_cast<std::size_t>(table.offsets.back()));
#pragma omp parallel for schedule(dynamic, 1) if (numChunks > 1)
    for (int c = 0; c < numChunks; ++c) {
        const std::size_t k = static_cast<std::size_t>(table.offsets[c * kRowChunk]);
        std::copy(chunks.indices[c].begin(), chunks.indices[c].end(), table.indices.begin() + k);
        std::copy(chunks.weights[c].begin(), chunks.weights[c].end(), table.weights.begin() + k);
        std::vector<int>().swap(chunks.indices[c]);
        std::vector<double>().swap(chunks.weights[c]);
    }
    return table;
}

} // namespace internal
} // namespace stencils
} // namespace isubd
