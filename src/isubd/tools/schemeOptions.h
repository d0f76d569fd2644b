#ifndef ISUBD_TOOLS_SCHEME_OPTIONS_H
#define ISUBD_TOOLS_SCHEME_OPTIONS_H

// The command-line options that choose a surface scheme, parsed from text into the library's
// typed parameters. Shared by the isubd tool, isubd-viewer and the Python package, so that all
// spell every option the same way; the library itself never names a flag.

#include "isubd/io/polygonMesh.h"
#include "isubd/mask/rational.h"
#include "isubd/stencils/schemeRegistry.h"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

namespace isubd {
namespace tools {

/// The options that choose a surface scheme: --scheme, --arity NxM, --points PxQ,
/// --tension, --tension-v, --ends, --omega.
struct SchemeCliOptions {
    std::string scheme = "lagrange";
    std::string arity = "2";
    std::string points = "4";
    std::vector<std::string> tensions, tensionsV;
    std::string ends = "paper";
    std::string omega = "1";

    void AddTo(CLI::App& app);
    /// After `app` (where AddTo added the options) parsed: throws UsageError (commandLine.h) if an
    /// option was given (even with its default value) that the chosen scheme does not use, in one
    /// line naming it and the scheme that does: "--omega is Kobbelt's parameter; the lagrange
    /// scheme does not use it (add --scheme kobbelt)". Never a parameter dropped silently.
    void CheckGiven(const CLI::App& app) const;
    /// The typed parameters. Throws std::invalid_argument with a one-line reason naming
    /// the option.
    stencils::SchemeOptions Get() const;
    /// The scheme itself (Get(), then stencils::CreateScheme), with the option named in
    /// any error.
    std::unique_ptr<stencils::Scheme> CreateScheme() const;
    /// The options that set the scheme's parameters, as given: "--scheme kobbelt --omega 2".
    std::string Describe() const;
};

/// Refuses refined positions that are not finite (the rules overflowed), naming the first
/// vertex and the scheme's parameters: std::runtime_error.
void CheckRefinedPositions(const io::PolygonMesh& refined, const SchemeCliOptions& scheme);

/// --tension texts, one per shift s = 1 .. n-1, "A_s" or "A_s:B_s", each value p, p/q or a
/// decimal, resolved by mask::ResolveTensions(). Empty input gives the default (an empty
/// result). Throws std::invalid_argument naming `option` with a one-line reason.
std::vector<mask::Rational> ParseTensions(const std::string& option, int arity,
                                          const std::vector<std::string>& perShift);

/// "3" -> {3, 3}, "2x3" -> {2, 3}: counts of up to 4 digits. Throws std::invalid_argument
/// naming the option otherwise.
void ParsePair(const std::string& option, const std::string& text, int out[2]);

} // namespace tools
} // namespace isubd

#endif // ISUBD_TOOLS_SCHEME_OPTIONS_H
