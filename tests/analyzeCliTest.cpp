// `isubd analyze` as a user runs it: the documented JSON keys, the text of the three
// modes (curve, tensor product, Kobbelt), the tension scan, and one-line errors.

#include "testHelpers.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <utility>

using isubd::test::Contains;
using isubd::test::CountLines;
using isubd::test::ExitCode;

namespace {

struct Output {
    int exitCode = 0;
    std::string text; // stdout, or stderr when the run fails
};

// Runs the tool; stderr is folded into the text only for failures (2>&1 after stdout).
Output Analyze(const std::string& args, bool wantErrors = false) {
    const std::string cmd = std::string(ISUBD_CLI) + " analyze " + args +
                            (wantErrors ? " 2>&1 >/dev/null" : " 2>/dev/null");
    Output out;
    FILE* pipe = popen(cmd.c_str(), "r");
    char buffer[4096];
    for (std::size_t got; (got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) {
        out.text.append(buffer, got);
    }
    const int status = pclose(pipe);
    out.exitCode = ExitCode(status);
    return out;
}

} // namespace

TEST(AnalyzeCli, JsonHasTheIssueKeys) {
    const Output r = Analyze("--arity 2 --points 6 --format json");
    ASSERT_EQ(r.exitCode, 0) << r.text;
    const nlohmann::json j = nlohmann::json::parse(r.text);
    EXPECT_EQ(j["arity"], 2);
    EXPECT_EQ(j["points"], 6);
    EXPECT_EQ(j["reproduction_degree"], 5);
    EXPECT_EQ(j["sum_rules"], 6);
    EXPECT_EQ(j["support"], nlohmann::json({-5, 5}));
    EXPECT_EQ(j["continuity"]["proved_Ck"], 2);
    EXPECT_EQ(j["continuity"]["L"], 2);
    EXPECT_EQ(j["continuity"]["norm"], "91/128");
    EXPECT_NEAR(j["holder"]["upper"].get<double>(), 2.830, 5e-4);
    EXPECT_LT(j["holder"]["lower"].get<double>(), j["holder"]["upper"].get<double>());
}

TEST(AnalyzeCli, TextOfTheFourPointScheme) {
    const Output r = Analyze("--arity 2 --points 4");
    ASSERT_EQ(r.exitCode, 0) << r.text;
    EXPECT_TRUE(Contains(r.text, "sum rules K = 4; generation degree 3, reproduction degree 3"))
        << r.text;
    EXPECT_TRUE(Contains(r.text, "c(z) = (-1/2) z^-3 + 2 z^-2 + (-1/2) z^-1")) << r.text;
    EXPECT_TRUE(Contains(r.text, "C^1 proved: ||S_b^2||_inf = 3/4 < 1")) << r.text;
    EXPECT_TRUE(Contains(r.text, "2.000000 <= alpha <= 2.000000")) << r.text;
}

TEST(AnalyzeCli, TensorProductTakesTheLowerContinuity) {
    // Binary 4-point (C^1) by ternary 6-point (C^2): C^1 by Lemma 3.2.
    const Output r = Analyze("--scheme lagrange --arity 2x3 --points 4x6 --format json");
    ASSERT_EQ(r.exitCode, 0) << r.text;
    const nlohmann::json j = nlohmann::json::parse(r.text);
    EXPECT_EQ(j["continuity"]["proved_Ck"], 1);
    EXPECT_TRUE(Contains(j["continuity"]["reason"].get<std::string>(), "Lemma 3.2"));
    EXPECT_EQ(j["directions"][1]["continuity"]["proved_Ck"], 2);
}

TEST(AnalyzeCli, KobbeltSpectrumAtValences3To12) {
    // kobbelt.md: at valence 3 the necessary condition fails for omega > 1.665, valences
    // 4..12 pass at every omega of the regular range. One run (the spectra are the slow part).
    const Output r = Analyze("--scheme kobbelt --omega 1.8 --format json");
    ASSERT_EQ(r.exitCode, 0) << r.text;
    const nlohmann::json j = nlohmann::json::parse(r.text);
    ASSERT_EQ(j["valences"].size(), 10u);
    EXPECT_FALSE(j["c1_condition_all"].get<bool>());
    EXPECT_FALSE(j["valences"][0]["c1_condition"].get<bool>());
    for (int i = 1; i < 10; ++i) {
        EXPECT_TRUE(j["valences"][i]["c1_condition"].get<bool>()) << "valence " << i + 3;
    }
    // Valence 4 is the regular tensor product: lambda_1 = 1/2 for any omega.
    EXPECT_NEAR(j["valences"][1]["eigenvalues"][1][0].get<double>(), 0.5, 1e-9);
}

TEST(AnalyzeCli, LagrangeValencesGiveTheDerivedSpectra) {
    // The ternary 4-point scheme at valences 3 and 5: lambda and |lambda_3| of the exact
    // Fourier-block model (docs/schemes.md); valence 4 is the tensor product's 1/3, 11/81.
    const Output r = Analyze("--arity 3 --points 4 --valence 3,4,5 --format json");
    ASSERT_EQ(r.exitCode, 0) << r.text;
    const nlohmann::json j = nlohmann::json::parse(r.text);
    EXPECT_EQ(j["name"], "lagrange-3ary-4pt");
    EXPECT_EQ(j["tensions"], nlohmann::json({"-5/81", "-4/81"}));
    ASSERT_EQ(j["valences"].size(), 3u);
    EXPECT_TRUE(j["c1_condition_all"].get<bool>());
    EXPECT_NEAR(j["valences"][0]["lambda"].get<double>(), 0.264419, 5e-7);
    EXPECT_NEAR(j["valences"][0]["abs_lambda3"].get<double>(), 0.135802, 5e-7);
    EXPECT_NEAR(j["valences"][1]["lambda"].get<double>(), 1.0 / 3, 1e-12);
    EXPECT_NEAR(j["valences"][1]["abs_lambda3"].get<double>(), 11.0 / 81, 1e-12);
    EXPECT_NEAR(j["valences"][2]["lambda"].get<double>(), 0.370484, 5e-7);
    // Text: 1.8 times the default tensions fail at valence 3 (-1/9 = 1.8 (-5/81), -4/45).
    const Output t = Analyze("--arity 3 --points 4 --tension -1/9 --tension -4/45 --valence 3");
    ASSERT_EQ(t.exitCode, 0) << t.text;
    EXPECT_NE(t.text.find("  3      "), std::string::npos) << t.text;
    EXPECT_NE(t.text.find("fails: the subdominant eigenvalue is not a real double one"),
              std::string::npos)
        << t.text;
    EXPECT_NE(t.text.find("does NOT hold"), std::string::npos) << t.text;
}

TEST(AnalyzeCli, ScanTensionOfTheBinaryFamily) {
    const Output r = Analyze("--arity 2 --points 4 --scan-tension --max-steps 4 --format json");
    ASSERT_EQ(r.exitCode, 0) << r.text;
    const nlohmann::json j = nlohmann::json::parse(r.text);
    EXPECT_EQ(j["parameter"], "w");
    EXPECT_NEAR(j["two_step"]["interval"][1].get<double>(), 0.154508, 1e-5);
    EXPECT_EQ(j["two_step"]["L"], nlohmann::json({2, 2}));
}

TEST(AnalyzeCli, BadInputGivesOneLine) {
    for (const char* args : {"--arity 2 --points 6 --scan-tension", "--arity 1", "--points 5",
                             "--max-steps 0", "--format xml", "--arity 3 --points 6 --valence 5",
                             "--arity 2x3 --valence 5", "--arity 3 --valence 2"}) {
        const Output r = Analyze(args, true);
        EXPECT_NE(r.exitCode, 0) << args;
        EXPECT_EQ(CountLines(r.text), 1) << args << "\n" << r.text;
    }
}

// An option the chosen analysis does not read is a usage error naming it (exit 2), never
// dropped: each analysis reads only its own, given even at its default value.
TEST(AnalyzeCli, OptionsTheAnalysisDoesNotReadAreRefused) {
    const std::pair<std::string, std::string> refused[] = {
        {"--scheme kobbelt --scan-tension",
         "--scan-tension is not read by the spectra at irregular vertices"},
        {"--scheme kobbelt --vertex-parameter 0",
         "--vertex-parameter is not read by the spectra at irregular vertices"},
        {"--arity 3 --valence 5 --max-steps 24",
         "--max-steps is not read by the spectra at irregular vertices"},
        {"--scheme kobbelt --order 1", "--order is not read by the spectra at irregular vertices"},
        {"--arity 3 --order 2", "--order is not read by the analysis of a curve scheme"},
        {"--arity 2x3 --order 2", "--order is not read by the analysis of a tensor product"},
        {"--scan-tension --tension -1/16", "--tension is not read by the tension scan"},
        {"--scan-tension --vertex-parameter 1/16",
         "--vertex-parameter is not read by the tension scan"},
    };
    for (const auto& [args, message] : refused) {
        const Output out = Analyze(args, true);
        EXPECT_EQ(out.exitCode, 2) << args;
        EXPECT_EQ(CountLines(out.text), 1) << args << "\n" << out.text;
        EXPECT_TRUE(Contains(out.text, message)) << args << "\n" << out.text;
    }
    // What each analysis reads is taken.
    for (const char* args :
         {"--scan-tension --order 2 --max-steps 8", "--arity 3 --vertex-parameter 0 --max-steps 8",
          "--arity 2x3 --vertex-parameter 0", "--scheme kobbelt --valence 5",
          "--arity 3 --valence 5 --tension -5/81 --tension -4/81"}) {
        EXPECT_EQ(Analyze(args).exitCode, 0) << args;
    }
}
