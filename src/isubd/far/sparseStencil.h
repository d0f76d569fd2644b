#ifndef ISUBD_FAR_SPARSE_STENCIL_H
#define ISUBD_FAR_SPARSE_STENCIL_H

#include <algorithm>
#include <utility>
#include <vector>

namespace isubd {
namespace far {
namespace internal {

/// \brief A stencil under construction: weights over control vertices.
///
/// It implements the point facade (Clear, AddWithWeight) that every scheme's rules are
/// written against, so that running the rules on SparseStencils instead of positions
/// composes stencils (the idea of Far::PrimvarRefiner and OpenSubdiv's internal
/// StencilBuilder). REAL may be float, double or an exact rational.
template <class REAL>
class SparseStencil {
public:
    using Entry = std::pair<int, REAL>;

    SparseStencil() = default;

    /// The stencil of control vertex `index`: weight 1 on itself.
    static SparseStencil Control(int index) {
        SparseStencil s;
        s._entries.emplace_back(index, REAL(1));
        return s;
    }

    void Clear() { _entries.clear(); }

    /// this += weight * src. Entries are merged by Finalize(); callers that compose
    /// levels finalize each level before it is used as a source.
    void AddWithWeight(const SparseStencil& src, REAL weight) {
        for (const Entry& e : src._entries) {
            _entries.emplace_back(e.first, e.second * weight);
        }
    }

    /// Sorts by control index, merges duplicates and drops exact zeros.
    void Finalize() {
        std::sort(_entries.begin(), _entries.end(),
                  [](const Entry& a, const Entry& b) { return a.first < b.first; });
        std::size_t out = 0;
        for (std::size_t i = 0; i < _entries.size();) {
            Entry merged = _entries[i];
            for (++i; i < _entries.size() && _entries[i].first == merged.first; ++i) {
                merged.second += _entries[i].second;
            }
            if (merged.second != REAL(0)) {
                _entries[out++] = merged;
            }
        }
        _entries.resize(out);
    }

    /// The entries; sorted and unique after Finalize().
    const std::vector<Entry>& GetEntries() const { return _entries; }

    /// The weight of control vertex `index` (linear search; for tests and tools).
    REAL GetWeight(int index) const {
        REAL w(0);
        for (const Entry& e : _entries) {
            if (e.first == index) {
                w += e.second;
            }
        }
        return w;
    }

private:
    std::vector<Entry> _entries;
};

} // namespace internal
} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_SPARSE_STENCIL_H
