#include "isubd/mask/derivativeMask.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace isubd {
namespace mask {

namespace {

// Gauss-Jordan elimination of an exact augmented system (rows x (unknowns + 1)); returns
// the unique solution or throws.
std::vector<Rational> SolveExactly(std::vector<std::vector<Rational>> rows, int unknowns) {
    int rank = 0;
    for (int column = 0; column < unknowns; ++column) {
        int pivot = -1;
        for (int r = rank; r < static_cast<int>(rows.size()); ++r) {
            if (rows[r][column] != 0) {
                pivot = r;
                break;
            }
        }
        if (pivot < 0) {
            throw std::invalid_argument(
                "the derivative of the limit curve is not determined by the mask (the "
                "eigenvalue 1/n is not simple)");
        }
        std::swap(rows[rank], rows[pivot]);
        const Rational inverse = 1 / rows[rank][column];
        for (Rational& x : rows[rank]) {
            x *= inverse;
        }
        for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
            if (r != rank && rows[r][column] != 0) {
                const Rational factor = rows[r][column];
                for (int c = column; c <= unknowns; ++c) {
                    rows[r][c] -= factor * rows[rank][c];
                }
            }
        }
        ++rank;
    }
    for (int r = rank; r < static_cast<int>(rows.size()); ++r) {
        if (rows[r][unknowns] != 0) {
            throw std::invalid_argument("the mask does not reproduce the derivative of linear "
                                        "functions (no limit derivative mask)");
        }
    }
    std::vector<Rational> solution(static_cast<std::size_t>(unknowns));
    for (int i = 0; i < unknowns; ++i) {
        solution[i] = rows[i][unknowns];
    }
    return solution;
}

} // namespace

std::vector<double> DerivativeMask::ToDouble() const {
    std::vector<double> out;
    for (const Rational& w : weights) {
        out.push_back(RoundTo<double>(w));
    }
    return out;
}

DerivativeMask GetDerivativeMask(const LaurentPolynomial& symbol, int arity) {
    if (arity < 2) {
        throw std::invalid_argument("the arity must be at least 2");
    }
    // phi is supported in [-S, S] with S = reach / (n - 1).
    const int reach = std::max(std::abs(symbol.GetLowPower()), std::abs(symbol.GetHighPower()));
    const int K = (reach + arity - 2) / (arity - 1);
    const int unknowns = 2 * K + 1; // d_{-K} .. d_K
    std::vector<std::vector<Rational>> rows;
    for (int k = -K; k <= K; ++k) {
        std::vector<Rational> row(static_cast<std::size_t>(unknowns) + 1, Rational(0));
        row[k + K] += 1;
        for (int m = -K; m <= K; ++m) {
            row[m + K] -= arity * symbol.GetCoefficient(arity * k - m);
        }
        rows.push_back(std::move(row));
    }
    // sum_m m phi'(-m) = 1, i.e. -sum_k k d_k = 1.
    std::vector<Rational> normalisation(static_cast<std::size_t>(unknowns) + 1, Rational(0));
    for (int k = -K; k <= K; ++k) {
        normalisation[k + K] = -k;
    }
    normalisation[unknowns] = 1;
    rows.push_back(std::move(normalisation));
    const std::vector<Rational> d = SolveExactly(std::move(rows), unknowns);

    DerivativeMask out;
    out.halfWidth = K;
    for (int m = -K; m <= K; ++m) {
        out.weights.push_back(d[-m + K]);
    }
    // Trim zero ends (phi' vanishes at the ends of its support).
    while (out.halfWidth > 0 && out.weights.front() == 0 && out.weights.back() == 0) {
        out.weights.erase(out.weights.begin());
        out.weights.pop_back();
        --out.halfWidth;
    }
    return out;
}

DerivativeMask GetDerivativeMaskOrDifference(const LaurentPolynomial& symbol, int arity) {
    try {
        return GetDerivativeMask(symbol, arity);
    } catch (const std::invalid_argument&) {
        DerivativeMask difference;
        difference.halfWidth = 1;
        difference.weights = {Rational(-1, 2), Rational(0), Rational(1, 2)};
        return difference;
    }
}

} // namespace mask
} // namespace isubd
