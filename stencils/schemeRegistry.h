#ifndef ISUBD_STENCILS_SCHEME_REGISTRY_H
#define ISUBD_STENCILS_SCHEME_REGISTRY_H

#include "isubd/mask/rational.h"
#include "isubd/stencils/endMode.h"
#include "isubd/stencils/scheme.h"

#include <memory>
#include <string>
#include <vector>

namespace isubd {
namespace stencils {

/// \brief The parameters of every registered scheme, typed. A scheme ignores the parameters
/// it does not use. Text is parsed into these by the tools layer (tools/schemeOptions.h).
struct SchemeOptions {
    std::string name = "lagrange";
    /// lagrange: n and m, 2N+4 and 2M+4, the tensions A_s of each direction (empty: the
    /// default Lagrange tensions; the second direction takes the first's when it has the
    /// same arity and points and none of its own), the end mode of open sides.
    int arity[2] = {2, 2};
    int points[2] = {4, 4};
    std::vector<mask::Rational> tensions[2];
    EndMode ends = EndMode::Paper;
    /// kobbelt: the tension omega of the 4-point rule (-omega, 8+omega, 8+omega, -omega)/16.
    mask::Rational omega = mask::Rational(1);
};

/// One registered scheme: its name and a one-line description (for help texts).
struct SchemeInfo {
    std::string name;
    std::string description;
};

/// Every registered scheme, in the order front ends list them.
const std::vector<SchemeInfo>& GetSchemes();
/// Their names.
std::vector<std::string> GetSchemeNames();
/// Whether a registered scheme of this name takes meshes of any topology with some of its
/// parameters (lagrange: with 4 points), else regular grids only.
bool TakesAnyTopology(const std::string& name);

/// Creates a registered scheme.
/// \throw std::invalid_argument for an unknown name or bad parameters, with a one-line
/// reason naming the parameter.
std::unique_ptr<Scheme> CreateScheme(const SchemeOptions& options);

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_SCHEME_REGISTRY_H
