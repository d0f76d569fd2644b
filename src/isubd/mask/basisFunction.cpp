#include "isubd/mask/basisFunction.h"

#include "isubd/mask/derivativeMask.h"

#include <cmath>
#include <stdexcept>

namespace isubd {
namespace mask {

BasisFunction::BasisFunction(const LagrangeMask& mask, int depth)
    : _arity(mask.GetArity())
    , _depth(depth)
    , _radius(mask.GetLastNode() + 1) {
    if (!mask.IsInterpolatory()) {
        throw std::invalid_argument("a basis function table needs an interpolatory scheme");
    }
    if (depth < 0) {
        throw std::invalid_argument("a basis function table needs a depth >= 0");
    }
    const int n = _arity;
    std::vector<std::vector<double>> rules(static_cast<std::size_t>(n));
    for (int s = 1; s < n; ++s) {
        rules[std::size_t(s)] = mask.GetRuleAs<double>(s);
    }
    const int first = mask.GetFirstNode();
    // Level j holds phi(k / n^j) for |k| <= radius * n^j; outside, phi is 0 at every level,
    // so the truncated sequence refines exactly.
    long long half = _radius;
    std::vector<double> level(std::size_t(2 * half + 1), 0.0);
    level[std::size_t(half)] = 1.0;
    for (int j = 0; j < depth; ++j) {
        const long long childHalf = half * n;
        std::vector<double> child(std::size_t(2 * childHalf + 1), 0.0);
        for (long long i = -half; i <= half; ++i) {
            child[std::size_t(n * i + childHalf)] = level[std::size_t(i + half)];
            if (i == half) {
                break;
            }
            for (int s = 1; s < n; ++s) {
                double sum = 0;
                const std::vector<double>& rule = rules[std::size_t(s)];
                for (std::size_t m = 0; m < rule.size(); ++m) {
                    const long long at = i + first + static_cast<long long>(m);
                    if (at >= -half && at <= half) {
                        sum += rule[m] * level[std::size_t(at + half)];
                    }
                }
                child[std::size_t(n * i + s + childHalf)] = sum;
            }
        }
        level.swap(child);
        half = childHalf;
    }
    _numHalf = half;
    _scale = std::pow(double(n), depth);
    const std::vector<double> d = GetDerivativeMaskOrDifference(mask.GetSymbol(), n).ToDouble();
    const long long h = static_cast<long long>(d.size() / 2);
    _derivatives.assign(level.size(), 0.0);
    for (long long k = -half; k <= half; ++k) {
        double sum = 0;
        for (long long m = -h; m <= h; ++m) {
            const long long at = k + m;
            if (at >= -half && at <= half) {
                sum += d[std::size_t(m + h)] * level[std::size_t(at + half)];
            }
        }
        _derivatives[std::size_t(k + half)] = sum * _scale;
    }
    _values = std::move(level);
}

void BasisFunction::Evaluate(double x, double* value, double* derivative) const {
    const double u = x * _scale;
    const double cell = std::floor(u);
    if (!(cell >= double(-_numHalf) && cell < double(_numHalf))) {
        *value = 0;
        *derivative = 0;
        return;
    }
    const std::size_t k = static_cast<std::size_t>(static_cast<long long>(cell) + _numHalf);
    const double t = u - cell;
    if (t == 0) {
        *value = _values[k];
        *derivative = _derivatives[k];
        return;
    }
    const double h = 1.0 / _scale;
    const double p0 = _values[k], p1 = _values[k + 1];
    const double m0 = _derivatives[k] * h, m1 = _derivatives[k + 1] * h;
    const double t2 = t * t, t3 = t2 * t;
    *value = (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * m0 + (3 * t2 - 2 * t3) * p1 +
             (t3 - t2) * m1;
    *derivative = ((6 * t2 - 6 * t) * p0 + (3 * t2 - 4 * t + 1) * m0 + (6 * t - 6 * t2) * p1 +
                   (3 * t2 - 2 * t) * m1) *
                  _scale;
}

void BasisFunction::EvaluateShifts(double x, int first, int count, double* values,
                                   double* derivatives) const {
    // x - i lies in the same place between nodes for every i: one cell, shifted by
    // n^depth nodes per unit.
    const double u = (x - first) * _scale;
    const double cell = std::floor(u);
    const double t = u - cell;
    const double t2 = t * t, t3 = t2 * t;
    const double h = 1.0 / _scale;
    const double w[4] = {2 * t3 - 3 * t2 + 1, (t3 - 2 * t2 + t) * h, 3 * t2 - 2 * t3,
                         (t3 - t2) * h};
    const double d[4] = {(6 * t2 - 6 * t) * _scale, 3 * t2 - 4 * t + 1, (6 * t - 6 * t2) * _scale,
                         3 * t2 - 2 * t};
    const long long step = static_cast<long long>(_scale);
    long long k = static_cast<long long>(cell) + _numHalf;
    const long long size = static_cast<long long>(_values.size());
    for (int i = 0; i < count; ++i, k -= step) {
        if (k < 0 || k + 1 >= size) {
            values[i] = derivatives[i] = 0;
            continue;
        }
        const std::size_t at = std::size_t(k);
        if (t == 0) {
            values[i] = _values[at];
            derivatives[i] = _derivatives[at];
            continue;
        }
        values[i] = w[0] * _values[at] + w[1] * _derivatives[at] + w[2] * _values[at + 1] +
                    w[3] * _derivatives[at + 1];
        derivatives[i] = d[0] * _values[at] + d[1] * _derivatives[at] + d[2] * _values[at + 1] +
                         d[3] * _derivatives[at + 1];
    }
}

int GetBasisDepth(int arity, long long maxNodesPerUnit) {
    int depth = 1;
    long long nodes = arity;
    while (nodes * arity <= maxNodesPerUnit) {
        nodes *= arity;
        ++depth;
    }
    return depth;
}

} // namespace mask
} // namespace isubd
