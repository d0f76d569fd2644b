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

/// The rows of one chunk of ComputeRows.
constexpr int kRowChunk = 2048;

/// Rows computed in chunks (ComputeRows), not yet in one table (AssembleRows): a caller can
/// free what the rules read before the table takes the same memory again.
struct RowChunks {
    std::vector<int> offsets; ///< the table's, each row's size until assembled
    std::vector<std::vector<int>> indices;
    std::vector<std::vector<double>> weights;
};

/// Rows 0 .. numRows - 1, compute(r, out) appending row r's terms to an empty `out`, in
/// parallel (OpenMP), in chunks each kept at its exact size (a grown vector holds up to
/// twice its terms).
template <class Compute>
RowChunks ComputeRows(int numRows, const Compute& compute) {
    const int numChunks = (numRows + kRowChunk - 1) / kRowChunk;
    RowChunks out;
    out.indices.resize(static_cast<std::size_t>(numChunks));
    out.weights.resize(static_cast<std::size_t>(numChunks));
    out.offsets.assign(static_cast<std::size_t>(numRows) + 1, 0);
#pragma omp parallel if (numChunks > 1)
    {
        Terms row, chunk;
#pragma omp for schedule(dynamic, 1)
        for (int c = 0; c < numChunks; ++c) {
            chunk.clear();
            for (int r = c * kRowChunk; r < std::min(numRows, (c + 1) * kRowChunk); ++r) {
                row.clear();
                compute(r, row);
                out.offsets[r + 1] = static_cast<int>(row.size());
                chunk.insert(chunk.end(), row.begin(), row.end());
            }
            out.indices[c].resize(chunk.size());
            out.weights[c].resize(chunk.size());
            for (std::size_t k = 0; k < chunk.size(); ++k) {
                out.indices[c][k] = chunk[k].first;
                out.weights[c][k] = chunk[k].second;
            }
        }
    }
    return out;
}

/// The chunks copied into one table, each freed once copied.
topology::CompressedRows AssembleRows(RowChunks chunks);

/// The table of rows 0 .. numRows - 1 (ComputeRows, then AssembleRows).
template <class Compute>
topology::CompressedRows BuildRows(int numRows, const Compute& compute) {
    return AssembleRows(ComputeRows(numRows, compute));
}

} // namespace internal
} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_TERMS_H
