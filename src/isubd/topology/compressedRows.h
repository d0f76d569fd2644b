#ifndef ISUBD_TOPOLOGY_COMPRESSED_ROWS_H
#define ISUBD_TOPOLOGY_COMPRESSED_ROWS_H

#include <vector>

namespace isubd {
namespace topology {

/// \brief Rows of weighted indices in one table, the layout of Far::StencilTable: row r is
/// indices and weights [offsets[r], offsets[r + 1]). Every table-shaped thing of isubd has
/// it: a split's vertices over the input's (SplitMesh), level 0 over the control vertices
/// (far::ControlMap), a level's stencils over the level before it
/// (far::PrimvarRefiner::GetLevelStencils) and the tables being composed. A level's
/// hundreds of thousands of rows take three allocations, not one each.
struct CompressedRows {
    std::vector<int> offsets{0}; ///< GetNumRows() + 1 entries, the first 0
    std::vector<int> indices;
    std::vector<double> weights;

    /// One row's entries, into the table's arrays.
    struct Row {
        const int* indices;
        const double* weights;
        int size;
    };

    int GetNumRows() const { return static_cast<int>(offsets.size()) - 1; }
    Row GetRow(int r) const {
        return {indices.data() + offsets[r], weights.data() + offsets[r],
                offsets[r + 1] - offsets[r]};
    }

    /// Appends an entry to the row being written (the one after the last).
    void Add(int index, double weight) {
        indices.push_back(index);
        weights.push_back(weight);
    }
    /// Ends the row being written: the entries added since the last EndRow() are its own.
    void EndRow() { offsets.push_back(static_cast<int>(indices.size())); }
};

/// `count` rows, row v the single entry (v, 1.0).
inline CompressedRows IdentityRows(int count) {
    CompressedRows rows;
    for (int v = 0; v < count; ++v) {
        rows.Add(v, 1.0);
        rows.EndRow();
    }
    return rows;
}

} // namespace topology
} // namespace isubd

#endif // ISUBD_TOPOLOGY_COMPRESSED_ROWS_H
