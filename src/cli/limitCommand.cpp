// isubd limit: limit positions and tangents at (ptex face, s, t) locations, read from a file
// or drawn at random, through a location limit table (docs/limit.md, "Any (face, u, v)").

#include "commands.h"

#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/tools/commandLine.h"
#include "isubd/tools/limitJob.h"
#include "isubd/tools/names.h"

#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <sstream>

namespace isubd {
namespace cli {

namespace {

struct LimitOptions {
    TableJobOptions job; // the input, the scheme and --split
    std::string locations, output, writeLocations;
    int random = 0;
    std::uint64_t seed = 1;
    double tolerance = 1e-6;
};

int RunLimit(const LimitOptions& o, bool random) {
    // The flags' values are refused before the mesh is read.
    if (random && o.random < 1) {
        throw tools::UsageError("--random " + std::to_string(o.random) +
                                ": need at least 1 location");
    }
    if (!(o.tolerance > 0) || !std::isfinite(o.tolerance)) {
        std::ostringstream text;
        text << "--tolerance " << o.tolerance << ": need a positive finite number";
        throw tools::UsageError(text.str());
    }
    TableJob job = tools::PrepareTableJob(o.job, "limit");
    const std::vector<char> holes = far::LimitStencilTableFactory::GetPtexFaceHoles(*job.refiner);
    const tools::LimitLocations locations = random
                                                ? tools::GetRandomLocations(o.random, o.seed, holes)
                                                : tools::ReadLimitLocations(o.locations, holes);
    const tools::LimitValues values = tools::EvaluateLimit(job, locations, o.tolerance);
    tools::WriteLimitValues(o.output, values);
    if (!o.writeLocations.empty()) {
        tools::WriteLimitLocations(o.writeLocations, locations,
                                   "face s t: isubd limit --random " + std::to_string(o.random) +
                                       " --seed " + std::to_string(o.seed) + " on " + o.job.input);
    }
    const std::size_t n = locations.GetNumLocations();
    std::cerr << "isubd limit: " << job.scheme->GetName() << ", " << n << " location(s)"
              << (random ? " at random" : "") << ", tolerance " << o.tolerance << ": "
              << n - std::size_t(values.numInterpolated + values.numAtVertices)
              << " from the regular basis functions, " << values.numAtVertices
              << " at vertices from their exact tangent masks, " << values.numInterpolated
              << " interpolated at level " << values.deepestLevel << "; wrote " << o.output
              << (o.writeLocations.empty() ? "" : " and " + o.writeLocations) << "\n";
    return 0;
}

} // namespace

Command AddLimitCommand(CLI::App& app) {
    auto options = std::make_shared<LimitOptions>();
    CLI::App* sub = app.add_subcommand(
        "limit", "Limit positions and tangents at (ptex face, s, t) locations of a mesh's surface");
    sub->add_option("IN", options->job.input, "input mesh file or generator spec (grid:NxM)")
        ->required();
    options->job.scheme.AddTo(*sub);
    sub->add_option("--split", options->job.split,
                    "non-quad faces: smooth (default) or linear, as for isubd refine; ptex "
                    "faces are numbered as Far::PtexIndices numbers them either way")
        ->capture_default_str()
        ->check(tools::GetSplitRuleNames().GetCheck());
    CLI::Option* locations = sub->add_option(
        "--locations", options->locations,
        "the locations: one 'face s t' line each (ptex face; s, t in [0, 1]), blank lines and "
        "# comments allowed");
    CLI::Option* random =
        sub->add_option("--random", options->random,
                        "instead of --locations, N locations drawn uniformly over the ptex "
                        "faces that are not holes");
    locations->excludes(random);
    sub->add_option("--seed", options->seed, "the seed of --random (the same on every platform)")
        ->capture_default_str()
        ->needs(random);
    sub->add_option("--write-locations", options->writeLocations,
                    "also write the --random locations, as --locations reads them")
        ->needs(random);
    sub->add_option("--tolerance", options->tolerance,
                    "the largest position error allowed, in units of the ptex face's size "
                    "(docs/limit.md)")
        ->capture_default_str();
    sub->add_option("-o,--output", options->output,
                    "output text: one line per location, 'px py pz dux duy duz dvx dvy dvz' "
                    "(derivatives per ptex unit; shortest round-trip numbers)")
        ->required();
    return {sub, [options, sub, locations, random]() {
                options->job.scheme.CheckGiven(*sub);
                if (locations->count() == 0 && random->count() == 0) {
                    throw tools::UsageError("give the locations: --locations FILE or --random N");
                }
                return RunLimit(*options, random->count() > 0);
            }};
}

} // namespace cli
} // namespace isubd
