#ifndef ISUBD_STENCILS_SPARSE_STENCIL_H
#define ISUBD_STENCILS_SPARSE_STENCIL_H

#include <algorithm>
#include <utility>
#include <vector>

namespace isubd {
namespace stencils {

/// \brief A stencil under construction: weights over control vertices.
///
/// It implements the point facade (point.h), so that running the rules on SparseStencils
/// instead of positions composes stencils (the idea of Far::PrimvarRefiner and OpenSubdiv's
/// internal StencilBuilder). REAL may be float, double or an exact rational.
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

    /// this += weight * src, merging by control index so that the entries stay sorted and
    /// unique (composition never holds more entries than the result has).
    void AddWithWeight(const SparseStencil& src, REAL weight) {
        if (_entries.empty()) {
            _entries.reserve(src._entries.size());
            for (const Entry& e : src._entries) {
                _entries.emplace_back(e.first, e.second * weight);
            }
            return;
        }
        if (src._entries.size() == 1) {
            // One source entry (a per-level stencil): insert it in place.
            const Entry& e = src._entries[0];
            auto at = std::lower_bound(_entries.begin(), _entries.end(), e.first,
                                       [](const Entry& x, int index) { return x.first < index; });
            if (at != _entries.end() && at->first == e.first) {
                at->second += e.second * weight;
            } else {
                _entries.insert(at, Entry(e.first, e.second * weight));
            }
            return;
        }
        std::vector<Entry>& merged = Scratch();
        merged.clear();
        merged.reserve(_entries.size() + src._entries.size());
        auto a = _entries.begin(), aEnd = _entries.end();
        auto b = src._entries.begin(), bEnd = src._entries.end();
        while (a != aEnd && b != bEnd) {
            if (a->first < b->first) {
                merged.push_back(*a++);
            } else if (b->first < a->first) {
                merged.emplace_back(b->first, b->second * weight);
                ++b;
            } else {
                merged.emplace_back(a->first, a->second + b->second * weight);
                ++a;
                ++b;
            }
        }
        merged.insert(merged.end(), a, aEnd);
        for (; b != bEnd; ++b) {
            merged.emplace_back(b->first, b->second * weight);
        }
        _entries.assign(merged.begin(), merged.end());
    }

    /// Drops exact zeros (entries are always sorted and unique).
    void Finalize() {
        _entries.erase(std::remove_if(_entries.begin(), _entries.end(),
                                      [](const Entry& e) { return e.second == REAL(0); }),
                       _entries.end());
    }

    /// The entries, sorted by control index and unique.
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
    static std::vector<Entry>& Scratch() {
        thread_local std::vector<Entry> scratch;
        return scratch;
    }

    std::vector<Entry> _entries;
};

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_SPARSE_STENCIL_H
