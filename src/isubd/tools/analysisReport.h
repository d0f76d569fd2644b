#ifndef ISUBD_TOOLS_ANALYSIS_REPORT_H
#define ISUBD_TOOLS_ANALYSIS_REPORT_H

// The report of `isubd analyze`, text or JSON, written to a stream: the CLI writes it to
// stdout, the Python package's isubd.analyze() parses its JSON.

#include "isubd/tools/schemeOptions.h"

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace isubd {
namespace tools {

struct AnalyzeOptions {
    SchemeCliOptions scheme;
    std::string vertexParameter = "0";
    bool scanTension = false;
    int order = 1;
    int maxSteps = 24;
    std::string format = "text"; ///< GetReportFormatNames()
    std::vector<int> valences;   ///< local subdivision matrices at these interior valences
    /// --scheme was given: a surface's analysis (both directions) even with one arity.
    bool schemeGiven = false;
};

/// The analysis the options ask for.
enum class AnalysisKind {
    VertexSpectra, ///< kobbelt, or valences given: local subdivision matrices
    TensionScan,   ///< --scan-tension
    TensorProduct, ///< both directions of a surface scheme
    Curve,         ///< one curve scheme
};
AnalysisKind GetAnalysisKind(const AnalyzeOptions& o);

/// Refuses, as a UsageError, the first option of `given` that the analysis the options ask
/// for does not read, in one line naming it (spelled by `spell`: the CLI's "--order",
/// Python's "order=") and what does: never an option dropped silently. Keys:
/// "vertex-parameter", "scan-tension", "order", "max-steps", "valence", "tension",
/// "tension-v".
void CheckAnalysisOptions(const AnalyzeOptions& o, const std::vector<std::string>& given,
                          const std::function<std::string(const std::string&)>& spell);

/// The analysis GetAnalysisKind() names: the spectra at irregular vertices, a tension scan,
/// a tensor product's directions, or one curve scheme. Returns the exit code (0); throws
/// std::invalid_argument with a one-line reason naming the option.
int WriteAnalysis(const AnalyzeOptions& o, std::ostream& out);

} // namespace tools
} // namespace isubd

#endif // ISUBD_TOOLS_ANALYSIS_REPORT_H
