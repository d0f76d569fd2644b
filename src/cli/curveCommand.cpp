// isubd curve: refine an OBJ polyline with a (2N+4)-point n-ary scheme.

#include "commands.h"

#include "isubd/io/polylineObj.h"
#include "isubd/stencils/lagrangeCurve.h"
#include "isubd/stencils/point.h"
#include "isubd/tools/names.h"

#include <iostream>
#include <memory>

namespace isubd {
namespace cli {

namespace {

struct CurveCommandOptions {
    MaskOptions mask;
    std::string input;
    std::string output;
    std::string ends = "paper";
    int levels = 1;
};

// Refuse refinements whose output would not be a sensible file.
constexpr double kMaxOutputPoints = 5.0e7;

int RunCurve(const CurveCommandOptions& o) {
    mask::LagrangeMask m = o.mask.CreateMask();
    stencils::LagrangeCurve<double> curve(m, tools::GetEndModeNames().Parse("--ends", o.ends));
    if (o.levels < 0) {
        throw std::invalid_argument("--levels " + std::to_string(o.levels) + " is negative");
    }
    io::Polyline polyline = io::ReadPolylineObj(o.input);
    curve.CheckNumPoints(static_cast<int>(polyline.points.size()), polyline.closed);
    double estimate = static_cast<double>(polyline.points.size());
    for (int level = 0; level < o.levels; ++level) {
        estimate *= m.GetArity();
    }
    if (estimate > kMaxOutputPoints) {
        throw std::invalid_argument(std::to_string(o.levels) + " levels would write about " +
                                    std::to_string(static_cast<long long>(estimate)) +
                                    " points (limit " +
                                    std::to_string(static_cast<long long>(kMaxOutputPoints)) + ")");
    }
    for (int level = 0; level < o.levels; ++level) {
        int count = static_cast<int>(polyline.points.size());
        std::vector<stencils::Point3d> refined(curve.GetNumRefinedPoints(count, polyline.closed));
        curve.Refine(polyline.points.data(), count, polyline.closed, refined.data());
        polyline.points.swap(refined);
    }
    io::WritePolylineObj(o.output, polyline);
    std::cerr << "isubd curve: " << m.GetName() << ", ends " << o.ends << ", " << o.levels
              << " level(s): wrote " << polyline.points.size() << " points ("
              << (polyline.closed ? "closed" : "open") << ") to " << o.output << "\n";
    return 0;
}

} // namespace

Command AddCurveCommand(CLI::App& app) {
    auto options = std::make_shared<CurveCommandOptions>();
    CLI::App* sub = app.add_subcommand(
        "curve", "Refine a polyline (OBJ v/l lines) with a (2N+4)-point n-ary scheme");
    sub->add_option("IN", options->input, "input OBJ polyline")->required();
    options->mask.AddTo(*sub);
    sub->add_option("--ends", options->ends, "open-polygon end mode: paper or polynomial")
        ->check(tools::GetEndModeNames().GetCheck())
        ->capture_default_str();
    sub->add_option("--levels", options->levels, "number of refinement levels")
        ->capture_default_str();
    sub->add_option("-o,--output", options->output, "output OBJ polyline")->required();
    return {sub, [options]() { return RunCurve(*options); }};
}

} // namespace cli
} // namespace isubd
