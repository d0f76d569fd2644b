#include "isubd/stencils/lagrangeCurve.h"

#include "isubd/stencils/sparseStencil.h"

#include <algorithm>
#include <cmath>
#include <mutex>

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

struct StencilSizeSeries::State {
    explicit State(const LagrangeCurve<double>& c)
        : curve(c) {}

    const LagrangeCurve<double>& curve;
    std::mutex mutex;
    std::vector<SparseStencil<double>> stencils; // the deepest level refined so far
    std::vector<double> sizes{1.0};              // sizes[level]
    bool settled = false;                        // no deeper level stays small
};

StencilSizeSeries::StencilSizeSeries(const LagrangeCurve<double>& curve)
    : _state(std::make_unique<State>(curve)) {
    // Long enough not to wrap: the support radius of the basis is (n(N+2) - 1)/(n - 1).
    const double n = curve.GetArity(), halfWidth = curve.GetNumAuxiliary() - 1;
    const int numPoints = 2 * static_cast<int>(std::ceil((n * (halfWidth + 2) - 1) / (n - 1))) + 3;
    for (int i = 0; i < numPoints; ++i) {
        _state->stencils.push_back(SparseStencil<double>::Control(i));
    }
}

StencilSizeSeries::~StencilSizeSeries() = default;

double StencilSizeSeries::Get(int level) {
    State& s = *_state;
    const std::lock_guard<std::mutex> lock(s.mutex);
    while (static_cast<int>(s.sizes.size()) <= level && !s.settled) {
        if (s.stencils.size() * s.curve.GetArity() > 200000) {
            s.settled = true;
            s.stencils = {};
            break;
        }
        const int count = static_cast<int>(s.stencils.size());
        std::vector<SparseStencil<double>> next(s.curve.GetNumRefinedPoints(count, true));
        s.curve.Refine(s.stencils.data(), count, true, next.data());
        double total = 0;
        for (SparseStencil<double>& stencil : next) {
            stencil.Finalize();
            total += static_cast<double>(stencil.GetEntries().size());
        }
        s.stencils.swap(next);
        s.sizes.push_back(total / static_cast<double>(s.stencils.size()));
    }
    return s.sizes[std::min<std::size_t>(static_cast<std::size_t>(std::max(level, 0)),
                                         s.sizes.size() - 1)];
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
