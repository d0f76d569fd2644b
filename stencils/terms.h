#ifndef ISUBD_STENCILS_TERMS_H
#define ISUBD_STENCILS_TERMS_H

// One new point's rule as weighted parent vertices, shared by the rules of stencils/, and a
// table of such rows (topology::CompressedRows: a level's hundreds of thousands of rows
// without an allocation each) built in parallel. Internal: not part of the API.

#include "isubd/topology/compressedRows.h"

#include <algorithm>
#include <numeric>
#include <utility>
#include <vector>

namespace isubd {
namespace stencils {
namespace internal {

using Terms = std::vector<std::pair<int, double>>;

/// Sums repeated vertices (sorted by vertex), drops zeros.
inline void Merge(Terms& terms) {
    std::sort(terms.begin(), terms.end(),
              [](const std::pair<int, double>& a, const std::pair<int, double>& b) {
                  return a.first < b.first;
              });
    std::size_t out = 0;
    for (std::size_t i = 0; i < terms.size();) {
        std::pair<int, double> t = terms[i];
        for (++i; i < terms.size() && terms[i].first == t.first; ++i) {
            t.second += terms[i].second;
        }
        if (t.second != 0.0) {
            terms[out++] = t;
        }
    }
    terms.resize(out);
}

/// Appends scale * row to out.
inline void Add(Terms& out, const topology::CompressedRows::Row& row, double scale) {
    for (int k = 0; k < row.size; ++k) {
        out.emplace_back(row.indices[k], scale * row.weights[k]);
    }
}

/// The table of rows 0 .. numRows - 1, compute(r, out) appending row r's terms to an empty
/// `out`; rows are computed in parallel (OpenMP), in chunks each appended to a buffer of its
/// own, then copied into place.
template <class Compute>
topology::CompressedRows BuildRows(int numRows, const Compute& compute) {
    constexpr int kChunk = 2048;
    const int numChunks = (numRows + kChunk - 1) / kChunk;
    std::vector<Terms> chunks(static_cast<std::size_t>(numChunks));
    topology::CompressedRows table;
    table.offsets.assign(static_cast<std::size_t>(numRows) + 1, 0);
#pragma omp parallel if (numChunks > 1)
    {
        Terms row;
#pragma omp for schedule(dynamic, 1)
        for (int c = 0; c < numChunks; ++c) {
            for (int r = c * kChunk; r < std::min(numRows, (c + 1) * kChunk); ++r) {
                row.clear();
                compute(r, row);
                table.offsets[r + 1] = static_cast<int>(row.size());
                chunks[c].insert(chunks[c].end(), row.begin(), row.end());
            }
        }
    }
    std::partial_sum(table.offsets.begin(), table.offsets.end(), table.offsets.begin());
    table.indices.resize(static_cast<std::size_t>(table.offsets.back()));
    table.weights.resize(static_cast<std::size_t>(table.offsets.back()));
#pragma omp parallel for schedule(dynamic, 1) if (numChunks > 1)
    for (int c = 0; c < numChunks; ++c) {
        int k = table.offsets[c * kChunk];
        for (const auto& t : chunks[c]) {
            table.indices[k] = t.first;
            table.weights[k++] = t.second;
        }
        Terms().swap(chunks[c]);
    }
    return table;
}

} // namespace internal
} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_TERMS_H
