#include "lagrangeCurve.h"

namespace isubd {
namespace stencils {

const char* GetEndModeName(EndMode mode) {
    return mode == EndMode::Paper ? "paper" : "polynomial";
}

EndMode ParseEndMode(const std::string& name) {
    if (name == "paper") {
        return EndMode::Paper;
    }
    if (name == "polynomial") {
        return EndMode::Polynomial;
    }
    throw std::invalid_argument("unknown end mode '" + name + "' (expected paper or polynomial)");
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

template <class REAL>
std::vector<REAL> ConvertWeights(const std::vector<mask::Rational>& weights) {
    std::vector<REAL> out;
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
