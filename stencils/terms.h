#ifndef ISUBD_STENCILS_TERMS_H
#define ISUBD_STENCILS_TERMS_H

// One new point's rule as weighted parent vertices, shared by the rules of stencils/.
// Internal: not part of the API.

#include <algorithm>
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

} // namespace internal
} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_TERMS_H
