#include "isubd/stencils/kobbelt.h"

#include "isubd/mask/lagrangeMask.h"
#include "isubd/topology/quadTopology.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace isubd {
namespace stencils {

namespace {

std::string Format(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", x);
    return text;
}

// Checked before anything else touches omega: GMP dies (SIGFPE) on a NaN or infinity.
double CheckOmega(double omega) {
    if (!std::isfinite(omega) || omega <= -8) {
        throw std::invalid_argument("Kobbelt's omega = " + Format(omega) +
                                    " is not usable (need a finite omega > -8)");
    }
    return omega;
}

mask::LagrangeMask FourPoint(double omega) {
    return mask::LagrangeMask(2, 4, {mask::Rational(-CheckOmega(omega) / 16)});
}

// An interior vertex of valence 3 off every boundary and sharp edge, or -1.
int FindSmoothValenceThree(const topology::QuadTopology& mesh) {
    for (int v = 0; v < mesh.GetNumVertices(); ++v) {
        if (mesh.GetNumVertexFaces(v) != 3 || mesh.IsVertexBoundary(v)) {
            continue;
        }
        bool smooth = true;
        for (int i = 0; i < mesh.GetNumVertexEdges(v); ++i) {
            smooth = smooth && !(mesh.GetEdgeSharpness(mesh.GetVertexEdge(v, i)) >= 1.0f);
        }
        if (smooth) {
            return v;
        }
    }
    return -1;
}

} // namespace

Kobbelt::Kobbelt(double omega)
    : LagrangeFourPoint(FourPoint(omega), FourPoint(omega))
    , _omega(omega) {}

std::vector<std::string> Kobbelt::GetWarnings(const topology::QuadTopology& mesh) const {
    std::vector<std::string> warnings;
    const double limit = 2 * (std::sqrt(5.0) - 1);
    if (!(_omega > 0 && _omega < limit)) {
        warnings.push_back("omega " + Format(_omega) +
                           " is outside (0, 2(sqrt5 - 1)) = (0, 2.472), where the scheme is "
                           "proven C^1 on regular meshes");
    }
    if (_omega > 1.66) {
        const int v = FindSmoothValenceThree(mesh);
        if (v >= 0) {
            warnings.push_back("omega " + Format(_omega) + " > 1.66 with vertex " +
                               std::to_string(v) +
                               " of valence 3: the necessary C^1 condition fails there");
        }
    }
    return warnings;
}

} // namespace stencils
} // namespace isubd
