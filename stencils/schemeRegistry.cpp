// The scheme catalogue: every scheme in stencils/ is registered here, once, by name.

#include "isubd/stencils/schemeRegistry.h"

#include "isubd/mask/lagrangeMask.h"
#include "isubd/stencils/kobbelt.h"
#include "isubd/stencils/lagrangeGrid.h"

#include <stdexcept>

namespace isubd {
namespace stencils {

namespace {

std::unique_ptr<Scheme> CreateLagrange(const SchemeOptions& o) {
    // The second direction takes the first one's tensions when it has the same rule shape
    // and none of its own.
    const bool sameShape = o.arity[0] == o.arity[1] && o.points[0] == o.points[1];
    const std::vector<mask::Rational>& tensionsV =
        o.tensions[1].empty() && sameShape ? o.tensions[0] : o.tensions[1];
    mask::LagrangeMask u(o.arity[0], o.points[0], o.tensions[0]);
    mask::LagrangeMask v(o.arity[1], o.points[1], tensionsV);
    return std::make_unique<LagrangeGrid>(u, v, o.ends);
}

std::unique_ptr<Scheme> CreateKobbelt(const SchemeOptions& o) {
    return std::make_unique<Kobbelt>(mask::RoundTo<double>(o.omega));
}

struct Entry {
    SchemeInfo info;
    bool anyTopology;
    std::unique_ptr<Scheme> (*create)(const SchemeOptions&);
};

const std::vector<Entry>& GetEntries() {
    static const std::vector<Entry> entries = {
        {{"lagrange", "the (2N+4)-point n-ary Lagrange schemes: their n x m tensor product on "
                      "regular quad grids, open or closed; with 4 points on quad meshes of any "
                      "topology too (other polygons are split first)"},
         true,
         CreateLagrange},
        {{"kobbelt", "Kobbelt's interpolatory 4-point rules on quad meshes of any topology "
                     "(other polygons are split first)"},
         true,
         CreateKobbelt},
    };
    return entries;
}

} // namespace

const std::vector<SchemeInfo>& GetSchemes() {
    static const std::vector<SchemeInfo> schemes = [] {
        std::vector<SchemeInfo> out;
        for (const Entry& e : GetEntries()) {
            out.push_back(e.info);
        }
        return out;
    }();
    return schemes;
}

std::vector<std::string> GetSchemeNames() {
    std::vector<std::string> names;
    for (const Entry& e : GetEntries()) {
        names.push_back(e.info.name);
    }
    return names;
}

bool TakesAnyTopology(const std::string& name) {
    for (const Entry& e : GetEntries()) {
        if (e.info.name == name) {
            return e.anyTopology;
        }
    }
    return false;
}

std::unique_ptr<Scheme> CreateScheme(const SchemeOptions& options) {
    for (const Entry& e : GetEntries()) {
        if (e.info.name == options.name) {
            return e.create(options);
        }
    }
    std::string known;
    for (const Entry& e : GetEntries()) {
        known += (known.empty() ? "" : ", ") + e.info.name;
    }
    throw std::invalid_argument("unknown scheme '" + options.name + "' (known: " + known + ")");
}

} // namespace stencils
} // namespace isubd
