#include "isubd/stencils/lagrangeCurve.h"

#include "isubd/stencils/sparseStencil.h"

#include <algorithm>
#include <cmath>

namespace isubd {
namespace stencils {

const char* GetEndModeName(EndMode mode) {
    return mode == EndMode::Paper ? "paper" : "polynomial";
}

std::vector<std::vector<mask::Rational>> GetAuxiliaryWeights(int halfWidth, EndMode mode) {
    std::vector<std::vector<mask::Rational>> aux;
    for (int m = 1; m <= halfWidth + 1; ++m) {
        if (mode == EndMode::Paper) {
            // f_{-m} = 2 f_0 - f_m: odd reflection about the end point.
            std::vector<mask::Rational> w(halfWidth + 2);
            w[0] += 2;
            w[m] -= 1;
            aux.push_back(w);
        } else {
            aux.push_back(mask::LagrangeWeights(0, 2 * halfWidth + 1, mask::Rational(-m)));
        }
    }
    return aux;
}

std::vector<double> GetAverageStencilSizes(const LagrangeCurve<double>& curve) {
    // Long enough not to wrap: the support radius of the basis is (n(N+2) - 1)/(n - 1).
    const double n = curve.GetArity(), halfWidth = curve.GetNumAuxiliary() - 1;
    const int numPoints = 2 * static_cast<int>(std::ceil((n * (halfWidth + 2) - 1) / (n - 1))) + 3;
    using Stencil = stencils::SparseStencil<double>;
    std::vector<Stencil> stencils(numPoints);
    for (int i = 0; i < numPoints; ++i) {
        stencils[i] = Stencil::Control(i);
    }
    std::vector<double> sizes{1.0};
    while (stencils.size() * curve.GetArity() <= 200000) {
        const int count = static_cast<int>(stencils.size());
        std::vector<Stencil> next(curve.GetNumRefinedPoints(count, true));
        curve.Refine(stencils.data(), count, true, next.data());
        double total = 0;
        for (Stencil& s : next) {
            s.Finalize();
            total += static_cast<double>(s.GetEntries().size());
        }
        stencils.swap(next);
        sizes.push_back(total / static_cast<double>(stencils.size()));
    }
    return sizes;
}

double GetAverageStencilSize(const std::vector<double>& sizes, int level) {
    return sizes[std::min<std::size_t>(static_cast<std::size_t>(std::max(level, 0)),
                                       sizes.size() - 1)];
}

template <class REAL>
std::vector<REAL> ConvertWeights(const std::vector<mask::Rational>& weights) {
    std::vector<REAL> out;
    out.reserve(weights.size());
    for (const mask::Rational& w : weights) {
        out.push_back(mask::RoundTo<REAL>(w));
    }
    return out;
}

template <>
std::vector<mask::Rational>
ConvertWeights<mask::Rational>(const std::vector<mask::Rational>& weights) {
    return weights;
}

template std::vector<float> ConvertWeights<float>(const std::vector<mask::Rational>&);
template std::vector<double> ConvertWeights<double>(const std::vector<mask::Rational>&);

} // namespace stencils
} // namespace isubd
