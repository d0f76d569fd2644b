// The tools layer's name tables (tools/names.h): every name parses to its value and back, and
// an unknown name is refused in one line naming the option and every name, by Parse and by
// the CLI11 check alike.

#include "isubd/tools/names.h"
#include "isubd/stencils/schemeRegistry.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace isubd;

// `values` are all of the enum's: each has a name that parses back to it, and the table
// names nothing else; `expected` is the list an unknown name's message gives.
template <class T>
void ExpectNames(const tools::NameTable<T>& table, const std::vector<T>& values,
                 const std::string& option, const std::string& expected) {
    std::vector<std::string> names;
    for (T value : values) {
        const std::string name = table.GetName(value);
        EXPECT_NE(name, "?") << option;
        EXPECT_EQ(table.Parse(option, name), value) << option << " " << name;
        names.push_back(name);
    }
    EXPECT_EQ(table.GetNames().size(), values.size()) << option;
    for (const std::string& name : table.GetNames()) {
        EXPECT_EQ(table.GetName(table.Parse(option, name)), name) << option;
    }
    const std::string reason = "unknown value 'bogus' (expected " + expected + ")";
    try {
        table.Parse(option, "bogus");
        ADD_FAILURE() << option << " accepted 'bogus'";
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), option + ": " + reason);
    }
    EXPECT_EQ(table.Find("bogus"), nullptr);
    const CLI::Validator check = table.GetCheck();
    for (std::string name : names) {
        EXPECT_EQ(check(name), "") << option << " " << name;
    }
    EXPECT_EQ(check(std::string("bogus")), reason) << option;
}

} // namespace

TEST(Names, EveryTableRoundTrips) {
    using stencils::EndMode;
    ExpectNames(tools::GetEndModeNames(), {EndMode::Paper, EndMode::Polynomial}, "--ends",
                "paper or polynomial");
    using topology::FVarLinear;
    ExpectNames(
        tools::GetFVarLinearNames(),
        {FVarLinear::None, FVarLinear::CornersOnly, FVarLinear::Boundaries, FVarLinear::All},
        "--fvar-linear", "none, corners-only, boundaries or all");
    ExpectNames(tools::GetSplitRuleNames(), {far::SplitRule::Smooth, far::SplitRule::Linear},
                "--split", "smooth or linear");
    using osd::EvaluatorKind;
    ExpectNames(tools::GetEvaluatorNames(),
                {EvaluatorKind::Isubd, EvaluatorKind::OsdCpu, EvaluatorKind::OsdOmp,
                 EvaluatorKind::FarUpdateValues},
                "--evaluator", "isubd, osd-cpu, osd-omp or far");
    ExpectNames(tools::GetPrecisionNames(), {io::Precision::Float, io::Precision::Double},
                "--precision", "float or double");
    ExpectNames(tools::GetReportFormatNames(),
                {tools::ReportFormat::Text, tools::ReportFormat::Json}, "--format", "text or json");
    ExpectNames(tools::GetTableFormatNames(),
                {tools::TableFormat::Binary, tools::TableFormat::Json}, "--format",
                "binary or json");
}

TEST(Names, LowerLayersKeepTheirNames) {
    // The tables read the names osd and stencils give their values, for output.
    EXPECT_STREQ(tools::GetEvaluatorNames().GetName(osd::EvaluatorKind::OsdCpu),
                 osd::GetEvaluatorName(osd::EvaluatorKind::OsdCpu));
    EXPECT_STREQ(tools::GetEndModeNames().GetName(stencils::EndMode::Polynomial),
                 stencils::GetEndModeName(stencils::EndMode::Polynomial));
}

TEST(Names, SchemeCheckListsTheRegisteredSchemes) {
    const std::vector<std::string> schemes = stencils::GetSchemeNames();
    ASSERT_GE(schemes.size(), 2u);
    const CLI::Validator check = tools::GetNameCheck(schemes);
    EXPECT_EQ(check(std::string(schemes[0])), "");
    EXPECT_EQ(check(std::string("loop")), tools::GetUnknownNameMessage("loop", schemes));
    EXPECT_NE(tools::GetUnknownNameMessage("loop", schemes).find(schemes.back()),
              std::string::npos);
}
