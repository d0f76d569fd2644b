#ifndef ISUBD_STENCILS_RULES_CACHE_H
#define ISUBD_STENCILS_RULES_CACHE_H

// Schemes of the same parameters share their derived rules. Deriving them (exact masks,
// their derivative masks, the stencil-size series) takes about 0.4 ms in exact arithmetic,
// which a program that makes a scheme per mesh pays every time (the mesh fuzzer makes two
// per input). The rules are immutable but for caches of their own that are thread-safe.
// Internal: not part of the API.

#include "isubd/mask/lagrangeMask.h"
#include "isubd/stencils/endMode.h"

#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace isubd {
namespace stencils {
namespace internal {

/// Everything that determines a curve mask: its name, vertex parameter and tensions.
inline std::string GetMaskKey(const mask::LagrangeMask& m) {
    std::string key = m.GetName() + ' ' + mask::ToString(m.GetVertexParameter());
    for (const mask::Rational& t : m.GetTensions()) {
        key += ' ' + mask::ToString(t);
    }
    return key;
}

/// Everything that determines the rules of two curve masks and an end mode.
inline std::string GetRulesKey(const mask::LagrangeMask& u, const mask::LagrangeMask& v,
                               EndMode ends) {
    return std::to_string(static_cast<int>(ends)) + '|' + GetMaskKey(u) + '|' + GetMaskKey(v);
}

/// The rules for `key`, made by make() the first time (outside the lock: it is slow and may
/// throw). The most recent few dozen are kept.
template <class Rules, class Make>
std::shared_ptr<Rules> GetCachedRules(const std::string& key, const Make& make) {
    static std::mutex mutex;
    static std::map<std::string, std::shared_ptr<Rules>> cache;
    {
        const std::lock_guard<std::mutex> lock(mutex);
        const auto it = cache.find(key);
        if (it != cache.end()) {
            return it->second;
        }
    }
    std::shared_ptr<Rules> rules = make();
    const std::lock_guard<std::mutex> lock(mutex);
    if (cache.size() >= 32) {
        cache.clear();
    }
    return cache.emplace(key, std::move(rules)).first->second;
}

} // namespace internal
} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_RULES_CACHE_H
