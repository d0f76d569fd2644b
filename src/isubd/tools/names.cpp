#include "isubd/tools/names.h"

namespace isubd {
namespace tools {

std::string GetUnknownNameMessage(const std::string& text, const std::vector<std::string>& names) {
    std::string expected;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) {
            expected += i + 1 == names.size() ? " or " : ", ";
        }
        expected += names[i];
    }
    return "unknown value '" + text + "' (expected " + expected + ")";
}

CLI::Validator GetNameCheck(const std::vector<std::string>& names) {
    std::string description;
    for (const std::string& n : names) {
        description += (description.empty() ? "{" : ",") + n;
    }
    return CLI::Validator(
        [names](std::string& text) {
            for (const std::string& n : names) {
                if (text == n) {
                    return std::string();
                }
            }
            return GetUnknownNameMessage(text, names);
        },
        description + "}");
}

// Function-local statics: the tables are built on first use, whatever the order in which
// other translation units' statics start.

const NameTable<stencils::EndMode>& GetEndModeNames() {
    static const NameTable<stencils::EndMode> table(
        {stencils::EndMode::Paper, stencils::EndMode::Polynomial}, stencils::GetEndModeName);
    return table;
}

const NameTable<topology::FVarLinear>& GetFVarLinearNames() {
    using topology::FVarLinear;
    static const NameTable<FVarLinear> table({{"none", FVarLinear::None},
                                              {"corners-only", FVarLinear::CornersOnly},
                                              {"boundaries", FVarLinear::Boundaries},
                                              {"all", FVarLinear::All}});
    return table;
}

const NameTable<far::SplitRule>& GetSplitRuleNames() {
    static const NameTable<far::SplitRule> table(
        {{"smooth", far::SplitRule::Smooth}, {"linear", far::SplitRule::Linear}});
    return table;
}

const NameTable<osd::EvaluatorKind>& GetEvaluatorNames() {
    using osd::EvaluatorKind;
    // isubd's own first: the one the help recommends.
    static const NameTable<EvaluatorKind> table({EvaluatorKind::Isubd, EvaluatorKind::OsdCpu,
                                                 EvaluatorKind::OsdOmp,
                                                 EvaluatorKind::FarUpdateValues},
                                                osd::GetEvaluatorName);
    return table;
}

const NameTable<io::Precision>& GetPrecisionNames() {
    static const NameTable<io::Precision> table(
        {{"float", io::Precision::Float}, {"double", io::Precision::Double}});
    return table;
}

const NameTable<ReportFormat>& GetReportFormatNames() {
    static const NameTable<ReportFormat> table(
        {{"text", ReportFormat::Text}, {"json", ReportFormat::Json}});
    return table;
}

const NameTable<TableFormat>& GetTableFormatNames() {
    static const NameTable<TableFormat> table(
        {{"binary", TableFormat::Binary}, {"json", TableFormat::Json}});
    return table;
}

} // namespace tools
} // namespace isubd
