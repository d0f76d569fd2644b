#ifndef ISUBD_TOOLS_MASK_JSON_H
#define ISUBD_TOOLS_MASK_JSON_H

// The exact mask of a (2N+4)-point n-ary scheme as JSON: what `isubd mask --format json`
// prints and what the Python package's isubd.mask() returns, from one function.

#include "isubd/mask/lagrangeMask.h"

#include <string>

namespace isubd {
namespace tools {

/// arity, points, name, tensions, default_tension, vertex_parameter, rules (shift, nodes,
/// weights), support, symbol (the Laurent polynomial as text), sum_rule,
/// reproduction_degree; rationals as "p/q" strings, exact.
/// Indented by 2.
std::string GetMaskJson(const mask::LagrangeMask& m);

} // namespace tools
} // namespace isubd

#endif // ISUBD_TOOLS_MASK_JSON_H
