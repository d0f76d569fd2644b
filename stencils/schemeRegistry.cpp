// The scheme catalogue: every scheme in stencils/ is registered here by name.

#include "isubd/stencils/kobbelt.h"
#include "isubd/stencils/lagrangeSurface.h"
#include "isubd/stencils/scheme.h"

#include <stdexcept>

namespace isubd {
namespace stencils {

namespace {

std::unique_ptr<Scheme> CreateLagrange(const SchemeOptions& o) {
    std::vector<mask::Rational> tensionsU = mask::ParseTensions(o.arity[0], o.tensions[0]);
    // The second direction takes the first one's tensions when it has the same rule shape
    // and none of its own.
    const bool sameShape = o.arity[0] == o.arity[1] && o.points[0] == o.points[1];
    std::vector<mask::Rational> tensionsV = o.tensions[1].empty() && sameShape
                                                ? tensionsU
                                                : mask::ParseTensions(o.arity[1], o.tensions[1]);
    mask::LagrangeMask u(o.arity[0], o.points[0], tensionsU);
    mask::LagrangeMask v(o.arity[1], o.points[1], tensionsV);
    return std::make_unique<LagrangeSurface>(u, v, ParseEndMode(o.ends));
}

} // namespace

std::vector<std::string> GetSchemeNames() {
    return {"lagrange", "kobbelt"};
}

std::unique_ptr<Scheme> CreateScheme(const SchemeOptions& options) {
    if (options.name == "lagrange") {
        return CreateLagrange(options);
    }
    if (options.name == "kobbelt") {
        double omega = 0;
        try {
            omega = mask::RoundTo<double>(mask::ParseRational(options.omega));
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(std::string("--omega: ") + e.what());
        }
        return std::make_unique<Kobbelt>(omega);
    }
    throw std::invalid_argument("unknown scheme '" + options.name + "' (known: lagrange, kobbelt)");
}

} // namespace stencils
} // namespace isubd
