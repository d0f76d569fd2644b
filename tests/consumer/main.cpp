// Uses the installed headers and library: the exact 4-point mask and one curve step.
#include <isubd/mask/lagrangeMask.h>
#include <isubd/stencils/lagrangeCurve.h>
#include <isubd/stencils/point.h>

#include <cstdio>

int main() {
    isubd::mask::LagrangeMask mask(2, 4);
    if (mask.GetRule(1)[1] != isubd::mask::Rational(9, 16)) {
        std::printf("unexpected weight %s\n", isubd::mask::ToString(mask.GetRule(1)[1]).c_str());
        return 1;
    }
    isubd::stencils::LagrangeCurve<double> curve(mask);
    isubd::stencils::Point<double, 1> in[3] = {{{0.0}}, {{1.0}}, {{2.0}}}, out[5];
    curve.Refine(in, 3, false, out);
    std::printf("consumer: %s, f_1 = %g\n", mask.GetName().c_str(), out[1][0]);
    return out[1][0] == 0.5 ? 0 : 1;
}
