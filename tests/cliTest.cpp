// The isubd command line, run as a user runs it: exit codes, one-line errors, no partial
// output files, and the documented text and JSON output.

#include "testHelpers.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

using isubd::test::Asset;
using isubd::test::Contains;
using isubd::test::CountLines;
using isubd::test::ExitCode;
using isubd::test::Slurp;

namespace {

struct Result {
    int exitCode;
    std::string out;
    std::string err;
};

bool Exists(const std::string& path) {
    return access(path.c_str(), F_OK) == 0;
}

// One scratch directory per test process, removed when the process ends.
std::string Dir() {
    static const std::string dir = [] {
        std::string d = ::testing::TempDir() + "isubd-cli-" + std::to_string(getpid());
        std::filesystem::create_directories(d);
        // The handler runs after `dir` itself is destroyed: it keeps a copy of its own.
        static const std::string* const removeAtExit = new std::string(d);
        std::atexit([] {
            std::error_code ignored;
            std::filesystem::remove_all(*removeAtExit, ignored);
        });
        return d;
    }();
    return dir;
}

std::string Temp(const std::string& name) {
    return Dir() + "/" + name;
}

Result RunIsubd(const std::string& args) {
    const std::string out = Temp("stdout.txt"), err = Temp("stderr.txt");
    std::string cmd = std::string(ISUBD_CLI) + " " + args + " >'" + out + "' 2>'" + err + "'";
    const int code = ExitCode(std::system(cmd.c_str()));
    return {code, Slurp(out), Slurp(err)};
}

std::string Write(const std::string& name, const std::string& text) {
    std::string path = Temp(name);
    std::ofstream(path) << text;
    return path;
}

// A failure: non-zero exit, exactly one line on stderr containing `needle`, and no output.
void ExpectCleanFailure(const std::string& args, const std::string& needle,
                        const std::string& output = "") {
    if (!output.empty()) {
        std::remove(output.c_str());
    }
    Result r = RunIsubd(args);
    EXPECT_NE(r.exitCode, 0) << args;
    EXPECT_EQ(CountLines(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
    if (!output.empty()) {
        EXPECT_FALSE(Exists(output)) << output;
        // Nor is any temporary file left beside it.
        for (const auto& entry : std::filesystem::directory_iterator(Dir())) {
            EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
        }
    }
}

std::vector<std::string> ReadPolyline(const std::string& path, int& numVertices, bool& closed) {
    std::ifstream in(path);
    std::string line;
    std::vector<std::string> lLines;
    numVertices = 0;
    while (std::getline(in, line)) {
        if (line.rfind("v ", 0) == 0) {
            ++numVertices;
        } else if (line.rfind("l ", 0) == 0) {
            lLines.push_back(line);
        }
    }
    closed = !lLines.empty() && lLines[0].substr(lLines[0].rfind(' ')) == " 1";
    return lLines;
}

// An OBJ file's numbers: positions, texture coordinates, and each face corner's position
// and texture coordinate indices (0-based; -1 without).
struct ObjNumbers {
    std::vector<std::array<double, 3>> v;
    std::vector<std::array<double, 2>> vt;
    std::vector<std::vector<std::array<int, 2>>> faces;
};

ObjNumbers ReadObjNumbers(const std::string& path) {
    ObjNumbers obj;
    std::istringstream lines(Slurp(path));
    for (std::string line; std::getline(lines, line);) {
        std::istringstream words(line);
        std::string key;
        words >> key;
        if (key == "v") {
            std::array<double, 3> p{};
            words >> p[0] >> p[1] >> p[2];
            obj.v.push_back(p);
        } else if (key == "vt") {
            std::array<double, 2> t{};
            words >> t[0] >> t[1];
            obj.vt.push_back(t);
        } else if (key == "f") {
            obj.faces.emplace_back();
            for (std::string corner; words >> corner;) {
                const std::size_t slash = corner.find('/');
                obj.faces.back().push_back(
                    {std::stoi(corner) - 1,
                     slash == std::string::npos ? -1 : std::stoi(corner.substr(slash + 1)) - 1});
            }
        }
    }
    return obj;
}

// The largest difference between two meshes' numbers, corner by corner (the vertices and
// values may be numbered apart); infinity if their faces do not correspond.
double CornerDifference(const ObjNumbers& a, const ObjNumbers& b) {
    double worst = 0;
    if (a.faces.size() != b.faces.size()) {
        return HUGE_VAL;
    }
    for (std::size_t f = 0; f < a.faces.size(); ++f) {
        if (a.faces[f].size() != b.faces[f].size()) {
            return HUGE_VAL;
        }
        for (std::size_t k = 0; k < a.faces[f].size(); ++k) {
            const auto &ca = a.faces[f][k], &cb = b.faces[f][k];
            if ((ca[1] < 0) != (cb[1] < 0)) {
                return HUGE_VAL;
            }
            for (int c = 0; c < 3; ++c) {
                worst = std::max(worst, std::fabs(a.v[ca[0]][c] - b.v[cb[0]][c]));
            }
            for (int c = 0; c < 2 && ca[1] >= 0; ++c) {
                worst = std::max(worst, std::fabs(a.vt[ca[1]][c] - b.vt[cb[1]][c]));
            }
        }
    }
    return worst;
}

} // namespace

TEST(Cli, VersionNamesOpenSubdiv) {
    Result r = RunIsubd("--version");
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_NE(r.out.find("isubd 0.1.0 (OpenSubdiv 3."), std::string::npos) << r.out;
}

// Every command's --help: exit 0 and its own usage, which names its own options (and not
// another command's). isubd-viewer --help: ViewerCli.HelpExitsZero (tests/viewerTest.cpp,
// which knows where the viewer is).
TEST(Cli, HelpExitsZero) {
    struct Case {
        std::string command;
        std::vector<std::string> names, notNames;
    };
    const Case cases[] = {
        {"", {"mask", "curve", "refine", "stencils", "apply", "analyze", "limit", "--version"}, {}},
        {"mask",
         {"--arity", "--points", "--tension", "--vertex-parameter", "--format"},
         {"--levels", "--scheme"}},
        {"curve",
         {"IN", "--arity", "--tension", "--ends", "--levels", "--output"},
         {"--scheme", "--format"}},
        {"refine",
         {"IN", "--scheme", "--arity", "--tension-v", "--omega", "--levels", "--memory-limit",
          "--split", "--fvar-linear", "--evaluator", "--normals", "--output"},
         {"--per-level", "--first-frame"}},
        {"stencils",
         {"IN", "--scheme", "--omega", "--levels", "--per-level", "--precision", "--format",
          "--output"},
         {"--evaluator", "--normals"}},
        {"apply", {"TABLE", "CONTROL", "--output", "--first-frame"}, {"--scheme", "--levels"}},
        {"analyze",
         {"--scheme", "--arity", "--omega", "--vertex-parameter", "--scan-tension", "--order",
          "--max-steps", "--valence", "--format"},
         {"--levels", "--output"}},
        {"limit",
         {"IN", "--scheme", "--omega", "--split", "--locations", "--random", "--seed",
          "--write-locations", "--tolerance", "--output"},
         {"--levels", "--evaluator"}},
    };
    for (const Case& c : cases) {
        const std::string args = c.command.empty() ? "--help" : c.command + " --help";
        Result r = RunIsubd(args);
        EXPECT_EQ(r.exitCode, 0) << args;
        EXPECT_EQ(r.err, "") << args;
        const std::string usage =
            c.command.empty() ? " [OPTIONS] SUBCOMMAND\n" : " " + c.command + " [OPTIONS]";
        EXPECT_NE(r.out.find("Usage: "), std::string::npos) << args << "\n" << r.out;
        EXPECT_NE(r.out.find(usage), std::string::npos) << args << "\n" << r.out;
        for (const std::string& name : c.names) {
            // "  --levels INT=1", "  -o,--output TEXT", "  IN TEXT", "  refine  Refine ..."
            EXPECT_TRUE(Contains(r.out, " " + name + " ") || Contains(r.out, "," + name + " "))
                << args << ": " << name;
        }
        for (const std::string& name : c.notNames) {
            EXPECT_EQ(r.out.find(name), std::string::npos) << args << ": " << name;
        }
    }
}

TEST(Cli, MaskTextShowsTheTernaryRules) {
    Result r = RunIsubd("mask --arity 3 --points 4");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("shift 1: -5/81 20/27 10/27 -4/81   = (-5 60 30 -4)/81"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("shift 2: -4/81 10/27 20/27 -5/81"), std::string::npos);
    EXPECT_NE(r.out.find("reproduction degree: 3"), std::string::npos);
}

TEST(Cli, MaskJsonFollowsTheContract) {
    Result r = RunIsubd("mask --arity 2 --points 6 --format json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["arity"], 2);
    EXPECT_EQ(j["points"], 6);
    ASSERT_EQ(j["rules"].size(), 2u);
    const nlohmann::json& rule = j["rules"][1];
    EXPECT_EQ(rule["shift"], 1);
    EXPECT_EQ(rule["nodes"], nlohmann::json({-2, -1, 0, 1, 2, 3}));
    EXPECT_EQ(rule["weights"],
              nlohmann::json({"3/256", "-25/256", "75/128", "75/128", "-25/256", "3/256"}));
    EXPECT_EQ(j["rules"][0]["weights"], nlohmann::json({"0", "0", "1", "0", "0", "0"}));
}

TEST(Cli, MaskWithTensions) {
    Result r = RunIsubd("mask --arity 2 --tension=-1/32 --format json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["rules"][1]["weights"], nlohmann::json({"-1/32", "17/32", "17/32", "-1/32"}));
    // A_1:B_1 with B_1 = A_2 is accepted.
    r = RunIsubd("mask --arity 3 --tension -0.1:-1/20 --tension -0.05 --format json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["rules"][1]["weights"], nlohmann::json({"-1/10", "49/60", "1/3", "-1/20"}));
}

TEST(Cli, MaskRefusesBadParameters) {
    ExpectCleanFailure("mask --arity 1", "arity 1");
    ExpectCleanFailure("mask --arity 2 --points 5", "points 5 is not of the form 2N+4");
    ExpectCleanFailure("mask --points 2", "points 2");
    ExpectCleanFailure("mask --arity x", "--arity");
    ExpectCleanFailure("mask --arity 3 --tension 1/10", "takes 2 tension");
    ExpectCleanFailure("mask --arity 3 --tension 1/8:1/4 --tension 1/5", "symmetry");
    ExpectCleanFailure("mask --tension abc", "--tension: 'abc' is not a number");
    ExpectCleanFailure("mask --format xml",
                       "--format: unknown value 'xml' (expected text or json)");
    ExpectCleanFailure("", "subcommand");
}

TEST(Cli, CurveRefinesOpenAndClosedPolylines) {
    const std::string out = Temp("wave.obj");
    Result r = RunIsubd("curve " + Asset("wave-open.obj") +
                        " --arity 3 --points 6 --levels 2 -o '" + out + "'");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    int n = 0;
    bool closed = true;
    std::vector<std::string> l = ReadPolyline(out, n, closed);
    EXPECT_EQ(n, 9 * 9 - 8); // 9 points, two ternary levels: 3^2 (9 - 1) + 1
    EXPECT_EQ(l.size(), 1u);
    EXPECT_FALSE(closed);

    const std::string star = Temp("star.obj");
    r = RunIsubd("curve " + Asset("star-closed.obj") + " --levels 3 --ends polynomial -o " + star);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    ReadPolyline(star, n, closed);
    EXPECT_EQ(n, 10 * 8);
    EXPECT_TRUE(closed);
}

TEST(Cli, CurveKeepsTheControlPoints) {
    const std::string in = Write("square.obj", "v 0 0 0\nv 2 0 0\nv 2 2 1\nv 0 2 1\nl 1 2 3 4\n");
    const std::string out = Temp("square-out.obj");
    Result r = RunIsubd("curve '" + in + "' --levels 1 -o '" + out + "'");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream f(out);
    std::string line;
    std::vector<std::string> v;
    while (std::getline(f, line)) {
        if (line.rfind("v ", 0) == 0) {
            v.push_back(line);
        }
    }
    ASSERT_EQ(v.size(), 7u);
    EXPECT_EQ(v[0], "v 0 0 0");
    EXPECT_EQ(v[2], "v 2 0 0");
    EXPECT_EQ(v[4], "v 2 2 1");
    EXPECT_EQ(v[6], "v 0 2 1");
    // First new point of an open 4-point curve, paper ends: f_-1 = 2 f_0 - f_1 = (-2,0,0):
    // (-1 (-2,0,0) + 9 (0,0,0) + 9 (2,0,0) - (2,2,1)) / 16 = (18/16, -2/16, -1/16).
    EXPECT_EQ(v[1], "v 1.125 -0.125 -0.0625");
}

TEST(Cli, CurveRefusesBadInput) {
    const std::string out = Temp("never.obj");
    const std::string wave = Asset("wave-open.obj");
    ExpectCleanFailure("curve " + Temp("missing.obj") + " -o " + out, "missing.obj", out);
    ExpectCleanFailure("curve " + wave + " --arity 1 -o " + out, "arity 1", out);
    ExpectCleanFailure("curve " + wave + " --points 7 -o " + out, "points 7", out);
    ExpectCleanFailure("curve " + wave + " --arity 3 --tension 1/2 -o " + out, "tension", out);
    ExpectCleanFailure("curve " + wave + " --arity 3 --tension 1/8:1/4 --tension 1/5 -o " + out,
                       "symmetry", out);
    ExpectCleanFailure("curve " + wave + " --ends spline -o " + out,
                       "--ends: unknown value 'spline' (expected paper or polynomial)", out);
    ExpectCleanFailure("curve " + wave + " --levels -1 -o " + out, "negative", out);
    ExpectCleanFailure("curve " + wave + " --levels 40 -o " + out, "limit", out);
    const std::string bad = Write("bad.obj", "v 0 0 0\nv 1 zero 0\nl 1 2\n");
    ExpectCleanFailure("curve " + bad + " -o " + out, "bad.obj:2: bad coordinate 'zero'", out);
    const std::string range = Write("range.obj", "v 0 0 0\nv 1 0 0\nl 1 2 3\n");
    ExpectCleanFailure("curve " + range + " -o " + out, "range.obj:3: vertex index 3", out);
    const std::string nan = Write("nan.obj", "v 0 0 0\nv nan 0 0\n");
    ExpectCleanFailure("curve " + nan + " -o " + out, "nan.obj:2", out);
    const std::string twoLines = Write("two.obj", "v 0 0 0\nv 1 0 0\nl 1 2\nl 2 1\n");
    ExpectCleanFailure("curve " + twoLines + " -o " + out, "two.obj:4: a second 'l' line", out);
    // Too few points for the 8-point scheme's polynomial ends (needs 2N+2 = 6).
    const std::string shortLine =
        Write("short.obj", "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 3 0 0\nv 4 1 0\nl 1 2 3 4 5\n");
    ExpectCleanFailure("curve " + shortLine + " --points 8 --ends polynomial -o " + out,
                       "needs at least 6", out);
    // A failure leaves an existing output file untouched.
    const std::string keep = Write("keep.obj", "keep me\n");
    Result r = RunIsubd("curve " + bad + " -o " + keep);
    EXPECT_NE(r.exitCode, 0);
    EXPECT_EQ(Slurp(keep), "keep me\n");
}

TEST(Cli, RefineWritesTheRefinedMeshWithFaces) {
    const std::string out = Temp("grid-ternary.obj");
    Result r = RunIsubd("refine " + Asset("grid-open.obj") +
                        " --scheme lagrange --arity 3 --points 4 --levels 2 -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream in(out);
    std::string line;
    int v = 0, f = 0;
    while (std::getline(in, line)) {
        v += line.rfind("v ", 0) == 0;
        f += line.rfind("f ", 0) == 0;
    }
    EXPECT_EQ(v, (8 * 9 + 1) * (6 * 9 + 1));
    EXPECT_EQ(f, 48 * 81);
    // Generators, PLY output, a mixed-arity scheme and the other evaluators.
    const std::string ply = Temp("torus.ply");
    r = RunIsubd("refine torus:8x6 --arity 2x3 --points 4x6 --levels 1 --evaluator osd-omp -o " +
                 ply);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(Exists(ply));
    r = RunIsubd("refine grid:4x4 --ends polynomial --points 6 --evaluator far -o " +
                 Temp("g.off"));
    EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(Cli, RefineRefusesBadInput) {
    const std::string out = Temp("never.obj");
    const std::string grid = Asset("grid-open.obj");
    ExpectCleanFailure("refine " + Temp("missing.obj") + " -o " + out, "missing.obj", out);
    const std::string cube = Write("cube.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                               "v 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
                                               "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\n"
                                               "f 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
    // The 6-point lagrange schemes run on regular quad grids only (4 points on any mesh).
    ExpectCleanFailure("refine " + cube + " --points 6 -o " + out, "vertex 0 is irregular", out);
    const std::string tri = Write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    ExpectCleanFailure("refine " + tri + " --points 6 -o " + out, "face 0 has 3 vertices", out);
    const std::string badFace = Write("badface.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n");
    ExpectCleanFailure("refine " + badFace + " -o " + out, "badface.obj:4: vertex index 9", out);
    ExpectCleanFailure("refine " + grid + " --arity 2y3 -o " + out, "--arity '2y3'", out);
    ExpectCleanFailure("refine " + grid + " --points 5 -o " + out, "points 5", out);
    ExpectCleanFailure("refine " + grid + " --scheme loop -o " + out, "--scheme", out);
    ExpectCleanFailure("refine " + grid + " --evaluator gpu -o " + out,
                       "--evaluator: unknown value 'gpu' (expected isubd, osd-cpu, osd-omp or far)",
                       out);
    ExpectCleanFailure("refine " + grid + " --levels 0 -o " + out, "--levels 0", out);
    ExpectCleanFailure("refine grid:64x64 --levels 6 --memory-limit 1 -o " + out,
                       "over the memory limit of 1.0 GiB", out);
    ExpectCleanFailure("refine grid:0x4 -o " + out, "grid:0x4", out);
    ExpectCleanFailure("refine grid:2x8 --points 8 --ends polynomial -o " + out,
                       "open direction has only 3 points", out);
}

// Found when tried as a new user would: each used to run (levels 25 allocated until the
// machine ran out; omega 1e308 wrote NaN coordinates with exit 0; the limits were taken).
TEST(Cli, RefineRefusesWhatNoMachineCanDo) {
    const std::string out = Temp("never.obj");
    const std::string mesh = Asset("closed-valences.obj");
    ExpectCleanFailure("refine " + mesh + " --scheme kobbelt --levels 25 -o " + out,
                       "--levels 25: kobbelt refines at most 15 levels", out);
    ExpectCleanFailure("refine " + mesh + " --arity 3 --levels 10 -o " + out,
                       "refines at most 9 levels", out);
    ExpectCleanFailure("stencils " + mesh + " --scheme kobbelt --levels 23 -o " + out,
                       "--levels 23", out);
    // Omega's warnings come first (outside the proven range); then the one error line.
    // The mesh has 68 vertices, which interpolation keeps: 68 is the first new vertex.
    const std::pair<std::string, std::string> overflows[] = {
        {"refine " + mesh + " --scheme kobbelt --omega 1e308 --levels 2 -o " + out,
         "isubd refine: error: vertex 68 of the refined mesh has a coordinate that is not "
         "finite with --scheme kobbelt --omega 1e308: the parameters make the rules overflow\n"},
        {"stencils " + mesh + " --scheme kobbelt --omega 1e308 -o " + out,
         "isubd stencils: error: " + out +
             ": not written: stencil 68 has a weight that is not "
             "finite\n"}};
    for (const auto& c : overflows) {
        Result r = RunIsubd(c.first);
        EXPECT_EQ(r.exitCode, 1) << c.first;
        EXPECT_EQ(r.err.substr(r.err.rfind('\n', r.err.size() - 2) + 1), c.second) << r.err;
        EXPECT_FALSE(Exists(out));
    }
    ExpectCleanFailure("refine " + mesh + " --scheme kobbelt --omega nan -o " + out, "--omega",
                       out);
    for (const char* limit : {"-1", "0", "nan", "inf"}) {
        ExpectCleanFailure("refine " + mesh + " --scheme kobbelt --memory-limit " + limit + " -o " +
                               out,
                           "--memory-limit", out);
    }
}

TEST(Cli, RefineKobbeltOnAnyMesh) {
    const std::string out = Temp("kobbelt.obj");
    Result r = RunIsubd("refine " + Asset("closed-valences.obj") +
                        " --scheme kobbelt --omega 1 --levels 2 -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(Exists(out));
    // Triangles and pentagons are split first; tags are read; ignored tags warn.
    r = RunIsubd("refine " + Asset("prism-mixed.obj") + " --scheme kobbelt --levels 1 -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = RunIsubd("refine " + Asset("creased-grid.obj") + " --scheme kobbelt --levels 1 -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string tags = Write("tags.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"
                                               "t interpolateboundary 1/0/0 1\n"
                                               "t crease 2/1/0 0 1 -2\n");
    r = RunIsubd("refine " + tags + " --scheme kobbelt -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("tag 'interpolateboundary' is ignored"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("negative sharpness -2 counts as 0"), std::string::npos) << r.err;
    // Zero-area faces are accepted; an isolated vertex is reported and kept.
    const std::string flat = Write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nv 5 5 5\n"
                                               "f 1 2 3 4\n");
    r = RunIsubd("refine " + flat + " --scheme kobbelt -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("vertex 4 belongs to no face"), std::string::npos) << r.err;
    // A warning for omega outside the proven range.
    r = RunIsubd("refine " + Asset("cube.obj") + " --scheme kobbelt --omega 2 -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("valence 3"), std::string::npos) << r.err;
}

TEST(Cli, RefineLagrangeTakesAnyQuadMeshWithFourPoints) {
    // The ternary scheme on the cube (valence 3 everywhere): 8 + 12 * 2 + 6 * 4 vertices,
    // 6 * 9 faces; the quaternary one on non-quad, creased and non-manifold input.
    const std::string out = Temp("nary.obj");
    Result r = RunIsubd("refine " + Asset("cube.obj") + " --arity 3 -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("lagrange-3ary-4pt, 1 level(s), directly (no table); wrote 56 vertices "
                         "and 54 faces"),
              std::string::npos)
        << r.err;
    for (const char* name : {"prism-mixed.obj", "semisharp-cubes.obj", "fin.obj"}) {
        r = RunIsubd("refine " + Asset(name) + " --arity 4 --levels 1 -o " + out);
        EXPECT_EQ(r.exitCode, 0) << name << ": " << r.err;
    }
    // Tensions whose valence-3 spectrum fails: a warning naming the vertex, and the result.
    r = RunIsubd("refine " + Asset("cube.obj") + " --arity 3 --tension -1/9 --tension -4/45 -o " +
                 out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("warning: vertex 0 of valence 3: lagrange-3ary-4pt fails the necessary "
                         "C^1 condition there"),
              std::string::npos)
        << r.err;
    // Different arities need 2-coloured quad strips, which the cube's three strips are not.
    ExpectCleanFailure("refine " + Asset("cube.obj") + " --arity 2x3 -o " + Temp("never.obj"),
                       "cannot be 2-coloured", Temp("never.obj"));
}

TEST(Cli, RefineKobbeltRefinesNonManifoldMeshesWithAWarning) {
    const std::string out = Temp("nonmanifold.obj");
    const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    const std::string fin = Write("nme.obj", quad + "v 0 0 1\nv 1 0 1\nv 0 0 -1\nv 1 0 -1\n"
                                                    "f 1 2 3 4\nf 2 1 5 6\nf 1 2 8 7\n");
    Result r = RunIsubd("refine " + fin + " --scheme kobbelt --levels 1 -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("1 edge(s) (the first: edge (0, 1), faces 0, 1 and 2 share it) and 2 "
                         "vertex(es) with more than one fan (the first: vertex 0, 3 fans)"),
              std::string::npos)
        << r.err;
    // Three quads, each with one face point and three edge points of its own, and the fin
    // edge's point once: 8 + 3 + 9 + 1 vertices.
    EXPECT_NE(r.err.find("wrote 21 vertices and 12 faces"), std::string::npos) << r.err;
    const std::string bowtie =
        Write("bowtie.obj", quad + "v -1 0 0\nv -1 -1 0\nv 0 -1 0\nf 1 2 3 4\nf 1 5 6 7\n");
    r = RunIsubd("refine " + bowtie + " --scheme kobbelt -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("0 edge(s) and 1 vertex(es) with more than one fan (the first: vertex "
                         "0, 2 fans)"),
              std::string::npos)
        << r.err;
    // An exported table writes each vertex once too: applied, it is the refined mesh.
    const std::string table = Temp("fin.stencils"), applied = Temp("fin-applied.obj");
    r = RunIsubd("stencils " + fin + " --scheme kobbelt --levels 1 -o " + table);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = RunIsubd("apply " + table + " " + fin + " -o " + applied);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("wrote 21 vertices and 12 faces"), std::string::npos) << r.err;
    // Grid-only schemes (6 points and more) need a manifold mesh.
    ExpectCleanFailure("refine " + bowtie + " --scheme lagrange --points 6 -o " + Temp("never.obj"),
                       "non-manifold vertex 0", Temp("never.obj"));
    // A collapsed edge is taken away.
    const std::string collapsed = Write("collapsed.obj", quad + "f 1 2 2 3 4\n");
    r = RunIsubd("refine " + collapsed + " --scheme kobbelt -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("1 face(s) with a collapsed edge"), std::string::npos) << r.err;
}

TEST(Cli, RefineWritesTextureCoordinates) {
    // A unit square of two quads whose right quad is its own island (a seam down the
    // middle): 2 levels give 5 x 5 values per island, and the faces index them.
    const std::string in =
        Write("uv.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\n"
                        "vt 0 0\nvt 0.5 0\nvt 0.5 1\nvt 0 1\nvt 0.6 0\nvt 1 0\nvt 1 1\nvt 0.6 1\n"
                        "f 1/1 2/2 5/3 4/4\nf 2/5 3/6 6/7 5/8\n");
    const std::string out = Temp("uv-refined.obj");
    for (const std::string evaluator : {"", " --evaluator isubd"}) {
        Result r = RunIsubd("refine " + in + " --scheme kobbelt --levels 2 -o " + out + evaluator);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const std::string text = Slurp(out);
        int vt = 0, withSlash = 0;
        std::istringstream lines(text);
        for (std::string line; std::getline(lines, line);) {
            vt += line.rfind("vt ", 0) == 0;
            withSlash += line.rfind("f ", 0) == 0 && line.find('/') != std::string::npos;
        }
        EXPECT_EQ(vt, 2 * 25) << evaluator;
        EXPECT_EQ(withSlash, 2 * 16) << evaluator;
        // The island's corner values are kept (interpolation).
        EXPECT_NE(text.find("vt 0.6 0\n"), std::string::npos);
    }
    ExpectCleanFailure(
        "refine " + in + " --scheme kobbelt --fvar-linear linear -o " + Temp("never.obj"),
        "--fvar-linear: unknown value 'linear' (expected none, corners-only, boundaries or all)",
        Temp("never.obj"));
}

TEST(Cli, RefineCountsTheSmoothSplitAsLevelOne) {
    // A k-gon becomes k quads in the split, then 4 each per level: --levels L has the face
    // count OpenSubdiv gives at level L; --split linear adds a level before those.
    const std::string in = std::string(ISUBD_ASSETS) + "/prism-mixed.obj";
    std::istringstream lines(Slurp(in));
    int corners = 0;
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("f ", 0) == 0) {
            std::istringstream words(line.substr(2));
            for (std::string w; words >> w;) {
                ++corners;
            }
        }
    }
    auto faces = [](const std::string& path) {
        std::istringstream out(Slurp(path));
        int count = 0;
        for (std::string line; std::getline(out, line);) {
            count += line.rfind("f ", 0) == 0;
        }
        return count;
    };
    const std::string out = Temp("split.obj");
    ASSERT_EQ(RunIsubd("refine " + in + " --scheme kobbelt --levels 1 -o " + out).exitCode, 0);
    EXPECT_EQ(faces(out), corners);
    ASSERT_EQ(RunIsubd("refine " + in + " --scheme kobbelt --levels 2 --evaluator isubd -o " + out)
                  .exitCode,
              0);
    EXPECT_EQ(faces(out), 4 * corners);
    ASSERT_EQ(
        RunIsubd("refine " + in + " --scheme kobbelt --levels 1 --split linear -o " + out).exitCode,
        0);
    EXPECT_EQ(faces(out), 4 * corners);
    ExpectCleanFailure(
        "refine " + in + " --scheme kobbelt --split midpoint -o " + Temp("never.obj"),
        "--split: unknown value 'midpoint' (expected smooth or linear)", Temp("never.obj"));
    // A bad name is a usage error, refused as the command line is parsed (exit 2).
    for (const char* option : {"--split midpoint", "--fvar-linear linear", "--evaluator gpu"}) {
        EXPECT_EQ(RunIsubd("refine " + in + " " + std::string(option) + " -o " + Temp("never.obj"))
                      .exitCode,
                  2)
            << option;
    }
}

TEST(Cli, RefineKobbeltRefusesBadMeshes) {
    const std::string out = Temp("never.obj");
    const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    // A figure eight: a vertex repeated with area on both sides.
    const std::string repeated = Write("repeat.obj", quad + "v 2 0 0\nv 2 1 0\nf 1 2 3 4 2 5 6\n");
    ExpectCleanFailure("refine " + repeated + " --scheme kobbelt -o " + out,
                       "face 0 repeats vertex 1", out);
    const std::string inf = Write("inf.obj", "v 0 0 0\nv 1 0 inf\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    ExpectCleanFailure("refine " + inf + " --scheme kobbelt -o " + out, "inf.obj:2", out);
    const std::string range = Write("range.obj", quad + "f 1 2 3 5\n");
    ExpectCleanFailure("refine " + range + " --scheme kobbelt -o " + out,
                       "range.obj:5: vertex index 5 is out of range", out);
    const std::string crease = Write("crease.obj", quad + "f 1 2 3 4\nt crease 2/1/0 0 2 1\n");
    ExpectCleanFailure("refine " + crease + " --scheme kobbelt -o " + out,
                       "t crease names 0 and 2, which share no edge", out);
    const std::string nan = Write("nan.obj", quad + "f 1 2 3 4\nt crease 2/1/0 0 1 nan\n");
    ExpectCleanFailure("refine " + nan + " --scheme kobbelt -o " + out, "sharpness is NaN", out);
    ExpectCleanFailure("refine " + Asset("cube.obj") + " --scheme kobbelt --omega x -o " + out,
                       "--omega", out);
    // A number the scheme refuses: the library's reason, prefixed with the options.
    ExpectCleanFailure("refine " + Asset("cube.obj") + " --scheme kobbelt --omega -9 -o " + out,
                       "--scheme kobbelt: Kobbelt's omega = -9 is not usable (need a finite "
                       "omega > -8)",
                       out);
}

// Issue 26: a scheme option given to a scheme that does not use it (`refine mesh --omega 3`:
// the default scheme is lagrange) used to be dropped silently. Every command that takes the
// scheme options refuses it as a usage error (exit 2, as an unknown option), even at its
// default value, in one line naming the option and the scheme that uses it, before the mesh
// is read (a missing one is not reached) or anything is written.
TEST(Cli, SchemeOptionsTheSchemeDoesNotUseAreRefused) {
    const std::string out = Temp("never.obj");
    const std::string lagrangeOption =
        " is the Lagrange schemes' parameter; the kobbelt scheme does not use it (";
    const std::string omega = "--omega is Kobbelt's parameter; the lagrange scheme does not use "
                              "it (";
    const std::pair<std::string, std::string> cases[] = {
        {"--omega 3", omega + "add --scheme kobbelt)"},
        {"--omega 1", omega + "add --scheme kobbelt)"}, // the default value, given
        {"--scheme lagrange --omega 1/2", omega + "use --scheme kobbelt, or leave --omega out)"},
        {"--scheme kobbelt --arity 3",
         "--arity" + lagrangeOption + "use --scheme lagrange, or leave --arity out)"},
        {"--scheme kobbelt --arity 2",
         "--arity" + lagrangeOption + "use --scheme lagrange, or leave --arity out)"},
        {"--scheme kobbelt --points 4",
         "--points" + lagrangeOption + "use --scheme lagrange, or leave --points out)"},
        {"--scheme kobbelt --tension -1/16",
         "--tension" + lagrangeOption + "use --scheme lagrange, or leave --tension out)"},
        {"--scheme kobbelt --tension=-1/16 --tension=-1/16",
         "--tension" + lagrangeOption + "use --scheme lagrange, or leave --tension out)"},
        {"--scheme kobbelt --tension-v -1/16",
         "--tension-v" + lagrangeOption + "use --scheme lagrange, or leave --tension-v out)"},
        {"--scheme kobbelt --ends paper",
         "--ends" + lagrangeOption + "use --scheme lagrange, or leave --ends out)"},
        {"--scheme kobbelt --ends polynomial",
         "--ends" + lagrangeOption + "use --scheme lagrange, or leave --ends out)"},
        {"--scheme kobbelt --omega 2 --ends polynomial --points 6 --arity 3",
         "--arity, --points and --ends are the Lagrange schemes' parameters; the kobbelt scheme "
         "does not use them (use --scheme lagrange, or leave them out)"},
    };
    for (const std::string command : {"refine", "stencils", "analyze"}) {
        const bool meshIn = command != "analyze";
        for (const auto& c : cases) {
            for (const std::string& mesh : {Asset("cube.obj"), Temp("missing.obj")}) {
                const std::string args = command + " " + (meshIn ? mesh + " " : "") + c.first +
                                         (meshIn ? " -o " + out : "");
                std::remove(out.c_str());
                Result r = RunIsubd(args);
                EXPECT_EQ(r.exitCode, 2) << args;
                EXPECT_EQ(r.err, "isubd " + command + ": error: " + c.second + "\n") << args;
                EXPECT_EQ(r.out, "") << args;
                EXPECT_FALSE(Exists(out)) << args;
            }
        }
    }
    for (const auto& entry : std::filesystem::directory_iterator(Dir())) {
        EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
    }
}

// ... and the scheme that uses an option takes it: each changes the surface by its rule.
TEST(Cli, SchemeOptionsTheSchemeUsesAreTaken) {
    // torus:8x6 is regular; its first ring is the octagon P_k = 1.4 (cos 45k, sin 45k, 0),
    // its tube the hexagon Q_k = (1 + 0.4 cos 60k, 0, 0.4 sin 60k). A new point is the rule
    // of its shift on the four nearest points of its ring.
    const auto ring = [](double radius, double step, double x, int axis, int k) {
        const double a = k * step * std::acos(-1.0) / 180;
        std::array<double, 3> p{{x + radius * std::cos(a), 0, 0}};
        p[axis] = radius * std::sin(a);
        return p;
    };
    const auto octagon = [&](int k) { return ring(1.4, 45, 0, 1, k); };
    const auto hexagon = [&](int k) { return ring(0.4, 60, 1, 2, k); };
    const auto rule = [](const std::function<std::array<double, 3>(int)>& points,
                         const std::array<double, 4>& weights) {
        std::array<double, 3> p{};
        for (int i = 0; i < 4; ++i) {
            for (int c = 0; c < 3; ++c) {
                p[c] += weights[i] * points(i - 1)[c];
            }
        }
        return p;
    };
    const auto has = [](const ObjNumbers& obj, const std::array<double, 3>& p) {
        return std::any_of(obj.v.begin(), obj.v.end(), [&](const std::array<double, 3>& q) {
            return std::fabs(q[0] - p[0]) + std::fabs(q[1] - p[1]) + std::fabs(q[2] - p[2]) < 1e-12;
        });
    };
    const auto refine = [](const std::string& options) {
        const std::string out = Temp("taken.obj");
        Result r = RunIsubd("refine torus:8x6 " + options + " -o " + out);
        EXPECT_EQ(r.exitCode, 0) << options << "\n" << r.err;
        return ReadObjNumbers(out);
    };

    // Kobbelt's omega: the edge point (-w, 8 + w, 8 + w, -w)/16 of P_-1 .. P_2.
    const ObjNumbers omega3 = refine("--scheme kobbelt --omega 3");
    const ObjNumbers omega1 = refine("--scheme kobbelt");
    ASSERT_EQ(omega3.v.size(), 192u);
    EXPECT_TRUE(has(omega3, rule(octagon, {{-3. / 16, 11. / 16, 11. / 16, -3. / 16}})));
    EXPECT_FALSE(has(omega1, rule(octagon, {{-3. / 16, 11. / 16, 11. / 16, -3. / 16}})));
    EXPECT_TRUE(has(omega1, rule(octagon, {{-1. / 16, 9. / 16, 9. / 16, -1. / 16}})));
    // The same rule as lagrange's binary 4-point rule with A_1 = -3/16.
    EXPECT_LT(CornerDifference(omega3, refine("--scheme lagrange --tension -3/16")), 1e-12);

    // Lagrange's ternary tensions, per direction: shift 1 is (A_1, 4/5, 2/5, A_2) for the
    // tensions -1/9, -4/45 (isubd mask --arity 3 --tension -1/9 --tension -4/45), and
    // (-1/18, 13/18, 7/18, -1/18) for -1/18, -1/18.
    const std::array<double, 4> given = {{-1. / 9, 4. / 5, 2. / 5, -4. / 45}},
                                second = {{-1. / 18, 13. / 18, 7. / 18, -1. / 18}};
    const ObjNumbers both = refine("--scheme lagrange --arity 3 --tension -1/9 --tension -4/45");
    ASSERT_EQ(both.v.size(), 432u);
    EXPECT_TRUE(has(both, rule(octagon, given)));
    EXPECT_TRUE(has(both, rule(hexagon, given)));
    const ObjNumbers apart = refine("--scheme lagrange --arity 3 --tension -1/9 --tension -4/45 "
                                    "--tension-v -1/18 --tension-v -1/18");
    EXPECT_TRUE(has(apart, rule(octagon, given)));
    EXPECT_FALSE(has(apart, rule(hexagon, given)));
    EXPECT_TRUE(has(apart, rule(hexagon, second)));
    EXPECT_FALSE(has(refine("--arity 3"), rule(octagon, given)));

    // --points and --ends on an open grid: 6 points, and the end rules change the surface.
    const std::string paper = Temp("paper.obj"), polynomial = Temp("polynomial.obj");
    ASSERT_EQ(RunIsubd("refine " + Asset("grid-open.obj") + " --scheme lagrange --points 6 " +
                       "--ends paper -o " + paper)
                  .exitCode,
              0);
    ASSERT_EQ(RunIsubd("refine " + Asset("grid-open.obj") + " --points 6 --ends polynomial -o " +
                       polynomial)
                  .exitCode,
              0);
    const double ends = CornerDifference(ReadObjNumbers(paper), ReadObjNumbers(polynomial));
    EXPECT_GT(ends, 1e-3);
    EXPECT_LT(ends, HUGE_VAL); // the same faces

    // stencils and analyze take them as refine does.
    const std::string table = Temp("omega.json");
    Result r = RunIsubd("stencils torus:8x6 --scheme kobbelt --omega 3 --format json -o " + table);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(Slurp(table));
    EXPECT_EQ(j["metadata"]["parameters"]["omega"], "3");
    // The edge point of P_0 P_1: 11/16 on control vertices 0 and 1, -3/16 on 7 and 2.
    const nlohmann::json edge = {{"sources", {0, 1, 2, 7}},
                                 {"weights", {0.6875, 0.6875, -0.1875, -0.1875}}};
    EXPECT_NE(std::find(j["stencils"].begin(), j["stencils"].end(), edge), j["stencils"].end());
    // Valence 3 fails the necessary C^1 condition for omega > 1.665 (docs/kobbelt.md).
    for (const char* w : {"1", "3"}) {
        r = RunIsubd(std::string("analyze --scheme kobbelt --omega ") + w +
                     " --valence 3 --format json");
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const nlohmann::json report = nlohmann::json::parse(r.out);
        EXPECT_EQ(report["omega"], w);
        EXPECT_EQ(report["c1_condition_all"], std::string(w) == "1") << w;
    }
    r = RunIsubd("analyze --arity 3 --tension -1/9 --tension -4/45 --format json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["tensions"], nlohmann::json({"-1/9", "-4/45"}));
}

TEST(Cli, StencilsExportAndApplyMatchRefine) {
    const std::string table = Temp("grid.isst"), applied = Temp("applied.obj"),
                      refined = Temp("refined.obj");
    Result r = RunIsubd("stencils " + Asset("grid-open.obj") + " --arity 3 --levels 2 -o " + table);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = RunIsubd("apply " + table + " " + Asset("grid-open.obj") + " -o " + applied);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // The same table and evaluator: the same points, faces and bytes.
    r = RunIsubd("refine " + Asset("grid-open.obj") +
                 " --arity 3 --levels 2 --evaluator isubd -o " + refined);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(Slurp(applied), Slurp(refined));
    const std::string json = Temp("grid.json");
    r = RunIsubd("stencils grid:2x2 --per-level --precision double --format json -o " + json);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(Slurp(json));
    EXPECT_EQ(j["format"], "isubd-stencils");
    EXPECT_EQ(j["num_control_vertices"], 9);
    EXPECT_EQ(j["factorized"], false);
    EXPECT_EQ(j["metadata"]["scheme"], "lagrange-2ary-4pt");
    EXPECT_EQ(j["version"], 2);
    EXPECT_TRUE(j["channels"].empty()); // grid:2x2 has no texture coordinates
}

TEST(Cli, ApplyRefusesBadTablesAndControlPoints) {
    const std::string table = Temp("t.isst"), out = Temp("never.obj");
    ASSERT_EQ(RunIsubd("stencils grid:2x2 -o " + table).exitCode, 0);
    ExpectCleanFailure("apply " + Temp("missing.isst") + " " + Asset("grid-open.obj") + " -o " +
                           out,
                       "missing.isst: cannot open file", out);
    ExpectCleanFailure("apply " + table + " " + Asset("grid-open.obj") + " -o " + out,
                       "has 63 vertices, but", out);
    std::string bytes = Slurp(table);
    bytes[bytes.size() - 3] ^= 0x40;
    const std::string bad = Write("bad.isst", bytes);
    ExpectCleanFailure("apply " + bad + " grid:2x2 -o " + out, "payload checksum mismatch", out);
    const std::string text = Write("text.isst", "not a table at all, but long enough to be read "
                                                "as a header by a careless reader....\n");
    ExpectCleanFailure("apply " + text + " grid:2x2 -o " + out, "bad magic", out);
    ExpectCleanFailure("stencils grid:2x2 --precision half -o " + out,
                       "--precision: unknown value 'half' (expected float or double)", out);
}

// Lines "tag x y z" of an OBJ file as numbers.
static std::vector<std::array<double, 3>> ReadTriples(const std::string& path,
                                                      const std::string& tag) {
    std::vector<std::array<double, 3>> out;
    std::istringstream in(Slurp(path));
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream fields(line);
        std::string t;
        std::array<double, 3> x{};
        if (fields >> t && t == tag && fields >> x[0] >> x[1] >> x[2]) {
            out.push_back(x);
        }
    }
    return out;
}

TEST(Cli, RefineNormalsWritesUnitOutwardLimitNormalsOnBothPathsAndInEveryFormat) {
    const std::string direct = Temp("normals-direct.obj"), table = Temp("normals-table.obj");
    Result r = RunIsubd("refine " + Asset("cube.obj") +
                        " --scheme kobbelt --levels 2 --normals -o " + direct);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = RunIsubd("refine " + Asset("cube.obj") +
                 " --scheme kobbelt --levels 2 --normals --evaluator osd-omp -o " + table);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto v = ReadTriples(direct, "v"), n = ReadTriples(direct, "vn");
    const auto n2 = ReadTriples(table, "vn");
    ASSERT_EQ(v.size(), 98u); // 96 quads, closed: V = 2 + E - F = 2 + 192 - 96
    ASSERT_EQ(n.size(), v.size());
    ASSERT_EQ(n2.size(), v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        double length = 0, outward = 0;
        for (int k = 0; k < 3; ++k) {
            length += n[i][k] * n[i][k];
            outward += n[i][k] * (v[i][k] - 0.5); // the unit cube's centre
            EXPECT_NEAR(n[i][k], n2[i][k], 1e-5) << i;
        }
        EXPECT_NEAR(length, 1, 1e-12) << i;
        EXPECT_GT(outward, 0) << i;
    }
    // Faces name each vertex's normal.
    EXPECT_NE(Slurp(direct).find("\nf 1//1 "), std::string::npos);
    // PLY (nx ny nz) and OFF (NOFF) carry them too, per vertex after x y z, in float.
    for (const std::string ext : {"ply", "off"}) {
        const std::string path = Temp("normals." + ext);
        r = RunIsubd("refine " + Asset("cube.obj") + " --scheme kobbelt --levels 2 --normals -o " +
                     path);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        std::istringstream in(Slurp(path));
        std::string line;
        std::getline(in, line);
        if (ext == "ply") {
            while (std::getline(in, line) && line != "end_header") {
            }
        } else {
            EXPECT_EQ(line, "NOFF");
            std::getline(in, line); // the counts
        }
        for (std::size_t i = 0; i < v.size(); ++i) {
            std::array<double, 6> x{};
            ASSERT_TRUE(in >> x[0] >> x[1] >> x[2] >> x[3] >> x[4] >> x[5]) << ext << " " << i;
            for (int k = 0; k < 3; ++k) {
                EXPECT_NEAR(x[k], v[i][k], 1e-6) << ext << " " << i;
                EXPECT_NEAR(x[3 + k], n[i][k], 1e-6) << ext << " " << i;
            }
        }
    }
}

// A table exported from a mesh with texture coordinates carries a uv channel: applied, it
// gives what `isubd refine` computes directly (in double, no table), positions and texture
// coordinates, within float rounding; in both layouts and precisions, and with a linear mode.
TEST(Cli, StencilsAndApplyCarryTextureCoordinatesAsRefineDoes) {
    const std::string in = Asset("uv-seam.obj"), table = Temp("uv.isst"),
                      applied = Temp("uv-applied.obj"), refined = Temp("uv-refined.obj");
    for (const std::string mode : {"none", "boundaries"}) {
        const std::string scheme = " --scheme kobbelt --levels 2 --fvar-linear " + mode;
        Result r = RunIsubd("refine " + in + scheme + " -o " + refined);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const ObjNumbers expected = ReadObjNumbers(refined);
        // Two islands of 1 x 2 faces, 5 x 9 values each at level 2, touching at one value.
        ASSERT_EQ(expected.vt.size(), 2u * 45 - 1);
        ASSERT_EQ(expected.faces.size(), 64u);
        for (const std::string layout : {"", " --per-level"}) {
            for (const std::string precision : {"float", "double"}) {
                const std::string how = mode + layout + " " + precision;
                r = RunIsubd("stencils " + in + scheme + layout + " --precision " + precision +
                             " -o " + table);
                ASSERT_EQ(r.exitCode, 0) << r.err;
                EXPECT_NE(r.err.find("; uv channel: "), std::string::npos) << r.err;
                r = RunIsubd("apply " + table + " " + in + " -o " + applied);
                ASSERT_EQ(r.exitCode, 0) << r.err;
                EXPECT_EQ(CountLines(r.err), 1) << r.err;
                const ObjNumbers got = ReadObjNumbers(applied);
                EXPECT_EQ(got.v.size(), expected.v.size()) << how;
                EXPECT_LT(CornerDifference(got, expected), 1e-6) << how;
            }
        }
    }
    // Boundaries linear differs from the scheme along the seam: the comparison can tell.
    Result r = RunIsubd("refine " + in + " --scheme kobbelt --levels 2 -o " + refined);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_GT(CornerDifference(ReadObjNumbers(applied), ReadObjNumbers(refined)), 1e-3);
}

TEST(Cli, ApplyRefusesTextureCoordinatesThatDoNotFitTheChannel) {
    const std::string in = Asset("uv-seam.obj"), table = Temp("uv.isst"), out = Temp("never.obj");
    ASSERT_EQ(RunIsubd("stencils " + in + " --scheme kobbelt -o " + table).exitCode, 0);
    const std::string extra = Write("uv-extra.obj", Slurp(in) + "vt 0.25 0.25\n");
    ExpectCleanFailure("apply " + table + " " + extra + " -o " + out,
                       "uv-extra.obj has 12 texture coordinates, but the uv channel of " + table +
                           " needs 11",
                       out);
    // Without texture coordinates in the control mesh: positions only, and a warning.
    std::string plain;
    std::istringstream lines(Slurp(in));
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("vt ", 0) == 0) {
            continue;
        }
        for (std::size_t slash; line[0] == 'f' && (slash = line.find('/')) != std::string::npos;) {
            const std::size_t end = line.find(' ', slash);
            line.erase(slash, end == std::string::npos ? std::string::npos : end - slash);
        }
        plain += line + "\n";
    }
    const std::string noUvs = Write("uv-none.obj", plain);
    Result r = RunIsubd("apply " + table + " " + noUvs + " -o " + Temp("plain.obj"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("warning: no texture coordinates written: " + noUvs + " has none"),
              std::string::npos)
        << r.err;
    EXPECT_TRUE(ReadObjNumbers(Temp("plain.obj")).vt.empty());
    // JSON holds the channel: its name, control values, stencils and face values.
    const std::string json = Temp("uv.json");
    r = RunIsubd("stencils " + in + " --scheme kobbelt --format json -o " + json);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(Slurp(json));
    EXPECT_EQ(j["version"], 2);
    ASSERT_EQ(j["channels"].size(), 1u);
    const nlohmann::json& uv = j["channels"][0];
    EXPECT_EQ(uv["name"], "uv");
    EXPECT_EQ(uv["num_control_values"], 11);
    // One level on two islands of 1 x 2 faces: 3 x 5 values each, one shared.
    EXPECT_EQ(uv["stencils"].size(), 2u * 15 - 1);
    EXPECT_EQ(uv["face_values"].size(), j["faces"].size());
    EXPECT_EQ(uv["face_values"].size(), 16u);
}

// The "v x y z" lines of an OBJ file.
static std::vector<std::array<double, 3>> ReadObjPositions(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::array<double, 3>> points;
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("v ", 0) == 0) {
            std::istringstream s(line.substr(2));
            std::array<double, 3> p{};
            s >> p[0] >> p[1] >> p[2];
            points.push_back(p);
        }
    }
    return points;
}

TEST(Cli, ApplyFramesEqualRefineRunsAndRefuseOtherTopology) {
    // Three frames of a deforming cube: the table applied to each equals a refine run of it.
    const std::string cube = Slurp(Asset("cube.obj"));
    std::vector<std::string> frames;
    for (int k = 0; k < 3; ++k) {
        std::istringstream in(cube);
        std::ostringstream out;
        std::string line;
        while (std::getline(in, line)) {
            if (line.rfind("v ", 0) == 0) {
                std::istringstream s(line.substr(2));
                double x = 0, y = 0, z = 0;
                s >> x >> y >> z;
                out << "v " << x * (1 + 0.1 * k) << " " << y + 0.05 * k * z << " " << z << "\n";
            } else {
                out << line << "\n";
            }
        }
        frames.push_back(Write("frame" + std::to_string(k) + ".obj", out.str()));
    }
    const std::string table = Temp("frames.isst");
    ASSERT_EQ(
        RunIsubd("stencils " + frames[0] + " --scheme kobbelt --levels 2 -o " + table).exitCode, 0);
    Result r = RunIsubd("apply " + table + " " + frames[0] + " " + frames[1] + " " + frames[2] +
                        " --first-frame 7 -o " + Temp("applied_%04d.obj"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("3 frames; wrote " + Temp("applied_0007.obj") + " .. " +
                         Temp("applied_0009.obj")),
              std::string::npos)
        << r.err;
    for (int k = 0; k < 3; ++k) {
        const std::string refined = Temp("refined" + std::to_string(k) + ".obj");
        ASSERT_EQ(
            RunIsubd("refine " + frames[k] + " --scheme kobbelt --levels 2 -o " + refined).exitCode,
            0);
        const auto expected = ReadObjPositions(refined);
        const auto got = ReadObjPositions(Temp("applied_000" + std::to_string(7 + k) + ".obj"));
        ASSERT_EQ(got.size(), expected.size());
        ASSERT_EQ(got.size(), 98u);
        for (std::size_t v = 0; v < got.size(); ++v) {
            for (int i = 0; i < 3; ++i) {
                EXPECT_NEAR(got[v][i], expected[v][i], 1e-5) << "frame " << k << " vertex " << v;
            }
        }
    }
    // {} names frames too; a frame whose faces differ (same vertex count) is refused by name
    // after the frames before it, and nothing of it is written.
    std::string other = cube;
    const std::size_t f = other.find("\nf ");
    ASSERT_NE(f, std::string::npos);
    const std::size_t end = other.find('\n', f + 1);
    std::istringstream face(other.substr(f + 3, end - f - 3));
    std::vector<std::string> corners{std::istream_iterator<std::string>(face), {}};
    std::rotate(corners.begin(), corners.begin() + 1, corners.end()); // same face, other start
    std::string rotated = "\nf";
    for (const std::string& c : corners) {
        rotated += " " + c;
    }
    other.replace(f, end - f, rotated);
    const std::string otherFrame = Write("other.obj", other);
    std::remove(Temp("b-1.obj").c_str());
    ExpectCleanFailure("apply " + table + " " + frames[0] + " " + otherFrame + " -o " +
                           Temp("b-{}.obj"),
                       "other.obj: its faces are not those", Temp("b-2.obj"));
    EXPECT_TRUE(std::filesystem::exists(Temp("b-1.obj")));
    ExpectCleanFailure("apply " + table + " " + frames[0] + " " + frames[1] + " -o " +
                           Temp("plain.obj"),
                       "2 control meshes need an output pattern", Temp("plain.obj"));
}

TEST(Cli, ApplyRefusesOtherUvIndicesAndJsonTablesAndKeepsNoPaths) {
    // A table of uv-seam.obj; the same mesh with two corners' texture indices swapped (same
    // counts, same faces) is refused by its uv topology hash.
    const std::string table = Temp("uv.isst"), json = Temp("uv.json"), out = Temp("no.obj");
    ASSERT_EQ(
        RunIsubd("stencils " + Asset("uv-seam.obj") + " --scheme kobbelt -o " + table).exitCode, 0);
    std::string text = Slurp(Asset("uv-seam.obj"));
    const std::size_t f = text.find("\nf 1/1 2/2 5/3 4/4");
    ASSERT_NE(f, std::string::npos);
    text.replace(f, 18, "\nf 1/2 2/1 5/3 4/4");
    const std::string swapped = Write("uv-swapped.obj", text);
    ExpectCleanFailure("apply " + table + " " + swapped + " -o " + out,
                       "uv-swapped.obj: its texture coordinates' indices are not those", out);
    ASSERT_EQ(RunIsubd("apply " + table + " " + Asset("uv-seam.obj") + " -o " + out).exitCode, 0);
    // The JSON form is refused by name, and records the input's file name only.
    ASSERT_EQ(
        RunIsubd("stencils " + Asset("uv-seam.obj") + " --scheme kobbelt --format json -o " + json)
            .exitCode,
        0);
    ExpectCleanFailure("apply " + json + " " + Asset("uv-seam.obj") + " -o " + Temp("no2.obj"),
                       "the JSON form of a table", Temp("no2.obj"));
    const nlohmann::json j = nlohmann::json::parse(Slurp(json));
    EXPECT_EQ(j["metadata"]["input"], "uv-seam.obj");
    EXPECT_EQ(j["metadata"]["uv_topology_hash"].get<std::string>().size(), 16u);
}

// `isubd limit` output, or its --write-locations: the numbers of each line that is not a
// comment.
static std::vector<std::vector<double>> ReadRows(const std::string& path) {
    std::vector<std::vector<double>> rows;
    std::istringstream in(Slurp(path));
    for (std::string line; std::getline(in, line);) {
        if (line.rfind('#', 0) != 0) {
            std::istringstream words(line);
            rows.emplace_back(std::istream_iterator<double>(words),
                              std::istream_iterator<double>());
        }
    }
    return rows;
}

// The schemes interpolate: each ptex face's corner (0, 0) is a control vertex exactly (a
// quad's first, s toward its second, t toward its last; the corner c of another polygon's
// ptex face c), on quad meshes and on one with triangles and n-gons (ptex faces numbered as
// Far::PtexIndices numbers them).
TEST(Cli, LimitAtPtexCornersGivesTheControlVertices) {
    const std::string out = Temp("limit-corners.txt");
    for (const char* mesh : {"cube.obj", "closed-valences.obj", "prism-mixed.obj"}) {
        const ObjNumbers obj = ReadObjNumbers(Asset(mesh));
        std::string text = "# ptex face, s, t\n\n";
        std::vector<int> expected; // the control vertex of each location
        int ptex = 0;
        for (const auto& face : obj.faces) {
            if (face.size() == 4) {
                text += std::to_string(ptex) + " 0 0\n" + std::to_string(ptex) + " 1 0 # second\n" +
                        std::to_string(ptex) + " 1 1\n" + std::to_string(ptex) + " 0 1\n";
                for (const auto& corner : face) {
                    expected.push_back(corner[0]);
                }
                ++ptex;
                continue;
            }
            for (const auto& corner : face) {
                text += std::to_string(ptex++) + " 0 0\n";
                expected.push_back(corner[0]);
            }
        }
        const std::string locations = Write("corners.txt", text);
        for (const char* scheme :
             {"--scheme kobbelt", "--scheme kobbelt --omega 0.5", "--scheme kobbelt --split linear",
              "--scheme lagrange", "--scheme lagrange --arity 3"}) {
            const std::string args = std::string("limit ") + Asset(mesh) + " " + scheme +
                                     " --locations " + locations + " -o " + out;
            const Result r = RunIsubd(args);
            ASSERT_EQ(r.exitCode, 0) << args << "\n" << r.err;
            const std::vector<std::vector<double>> rows = ReadRows(out);
            ASSERT_EQ(rows.size(), expected.size()) << args;
            for (std::size_t i = 0; i < rows.size(); ++i) {
                ASSERT_EQ(rows[i].size(), 9u) << args << ": line " << i + 1;
                for (int k = 0; k < 3; ++k) {
                    EXPECT_NEAR(rows[i][std::size_t(k)],
                                obj.v[std::size_t(expected[i])][std::size_t(k)], 1e-12)
                        << args << ": location " << i;
                }
            }
        }
    }
}

// --random: the same output for the same seed, another for another; --write-locations
// gives them back as --locations reads them, and they avoid holes.
TEST(Cli, LimitRandomLocationsAreReproducible) {
    const std::string a = Temp("limit-a.txt"), b = Temp("limit-b.txt"), c = Temp("limit-c.txt");
    const std::string written = Temp("limit-locations.txt");
    const std::string cube = "limit " + Asset("cube.obj") + " --scheme kobbelt ";
    Result r = RunIsubd(cube + "--random 100 --seed 3 --write-locations " + written + " -o " + a);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    r = RunIsubd(cube + "--random 100 --seed 3 -o " + b);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(CountLines(Slurp(a)), 100);
    EXPECT_EQ(Slurp(a), Slurp(b));
    EXPECT_EQ(ReadRows(written).size(), 100u);
    r = RunIsubd(cube + "--locations " + written + " -o " + c);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(Slurp(c), Slurp(a));
    r = RunIsubd(cube + "--random 100 --seed 4 -o " + b);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(Slurp(a), Slurp(b));

    // hole.obj's face 4 is a hole: never drawn.
    r = RunIsubd("limit " + Asset("hole.obj") + " --scheme kobbelt --random 300 --seed 1 " +
                 "--write-locations " + written + " -o " + a);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::vector<std::vector<double>> locations = ReadRows(written);
    ASSERT_EQ(locations.size(), 300u);
    std::vector<int> seen(9, 0);
    for (const std::vector<double>& l : locations) {
        ASSERT_EQ(l.size(), 3u);
        ASSERT_TRUE(l[0] >= 0 && l[0] < 9) << l[0];
        seen[std::size_t(l[0])] = 1;
        EXPECT_TRUE(l[1] >= 0 && l[1] <= 1 && l[2] >= 0 && l[2] <= 1);
    }
    EXPECT_EQ(seen, std::vector<int>({1, 1, 1, 1, 0, 1, 1, 1, 1}));
}

// A bad location is refused naming the file and line; bad options as usage errors. Nothing
// is written either way.
TEST(Cli, LimitRefusesBadLocationsNamingTheLine) {
    const std::string out = Temp("limit-never.txt");
    struct Case {
        const char* mesh;
        const char* line;
        std::string reason;
    };
    const Case cases[] = {
        {"cube.obj", "0 0.5", "expected 'face s t', got 2 words"},
        {"cube.obj", "0 0.5 0.5 1", "expected 'face s t', got 4 words"},
        {"cube.obj", "x 0.5 0.5", "ptex face 'x' is not an integer"},
        {"cube.obj", "1.0 0.5 0.5", "ptex face '1.0' is not an integer"},
        {"cube.obj", "6 0.5 0.5", "ptex face 6 is out of range (6 ptex faces)"},
        {"cube.obj", "-1 0.5 0.5", "ptex face -1 is out of range (6 ptex faces)"},
        {"cube.obj", "99999999999999999999 0 0",
         "ptex face 99999999999999999999 is out of range (6 ptex faces)"},
        {"prism-mixed.obj", "33 0 0", "ptex face 33 is out of range (33 ptex faces)"},
        {"hole.obj", "4 0.5 0.5", "ptex face 4 is on a hole"},
        {"cube.obj", "0 1.5 0.5", "s = 1.5 is outside [0, 1]"},
        {"cube.obj", "0 0.5 -1e-9", "t = -1e-9 is outside [0, 1]"},
        {"cube.obj", "0 nan 0.5", "s = nan is not finite"},
        {"cube.obj", "0 0.5 inf", "t = inf is not finite"},
        {"cube.obj", "0 0.5x 0.5", "s '0.5x' is not a number"},
    };
    for (const Case& c : cases) {
        const std::string locations =
            Write("bad-locations.txt", "# face s t\n2 0.25 0.75\n" + std::string(c.line) + "\n");
        ExpectCleanFailure("limit " + Asset(c.mesh) + " --scheme kobbelt --locations " + locations +
                               " -o " + out,
                           locations + ":3: " + c.reason, out);
    }
    const std::string cube = "limit " + Asset("cube.obj") + " --scheme kobbelt ";
    const std::string empty = Write("no-locations.txt", "# nothing\n\n");
    ExpectCleanFailure(cube + "--locations " + empty + " -o " + out, empty + ": no locations", out);
    ExpectCleanFailure(cube + "--locations " + Temp("missing.txt") + " -o " + out,
                       "missing.txt: cannot open file", out);
    ExpectCleanFailure(cube + "-o " + out, "--locations FILE or --random N", out);
    ExpectCleanFailure(cube + "--random 5 --locations " + empty + " -o " + out, "excludes", out);
    ExpectCleanFailure(cube + "--seed 3 --locations " + empty + " -o " + out, "requires", out);
    ExpectCleanFailure(cube + "--random 0 -o " + out, "--random 0: need at least 1", out);
    ExpectCleanFailure(cube + "--random 5 --tolerance 0 -o " + out,
                       "--tolerance 0: need a positive finite number", out);
    // A written location file is not left behind either.
    ExpectCleanFailure(cube + "--random 5 --tolerance -1 --write-locations " + out + " -o " +
                           Temp("limit-never-2.txt"),
                       "--tolerance -1", out);
}

// du x dv points out of the cube, at random locations.
TEST(Cli, LimitTangentsOfTheCubeFaceOutward) {
    const std::string out = Temp("limit-cube.txt");
    for (const char* scheme : {"", " --omega 0.5"}) {
        const Result r = RunIsubd("limit " + Asset("cube.obj") + " --scheme kobbelt" + scheme +
                                  " --random 200 --seed 11 -o " + out);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const std::vector<std::vector<double>> rows = ReadRows(out);
        ASSERT_EQ(rows.size(), 200u);
        for (std::size_t i = 0; i < rows.size(); ++i) {
            ASSERT_EQ(rows[i].size(), 9u);
            const double* p = &rows[i][0];
            const double* du = p + 3;
            const double* dv = p + 6;
            const double n[3] = {du[1] * dv[2] - du[2] * dv[1], du[2] * dv[0] - du[0] * dv[2],
                                 du[0] * dv[1] - du[1] * dv[0]};
            double outward = 0;
            for (int k = 0; k < 3; ++k) {
                outward += n[k] * (p[k] - 0.5); // the unit cube's centre
            }
            EXPECT_GT(outward, 0) << scheme << ": location " << i;
        }
    }
}
