// isubd-viewer: its non-GL core (images, camera, tension scaling, the refined model) and
// its command line run as a user runs it (bad input, no display, no OSMesa context).

#include "camera.h"
#include "gpuEvaluation.h"
#include "image.h"
#include "offscreen.h"
#include "renderer.h"
#include "viewerModel.h"

#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/mask/lagrangeMask.h"
#include "isubd/mask/rational.h"
#include "isubd/tools/limitJob.h"

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>

namespace {

using namespace isubd;
using test::Asset;
using test::CountLines;
namespace fs = std::filesystem;

// A scratch directory removed when the test ends.
struct ScratchDir {
    fs::path path;
    ScratchDir()
        : path(fs::path(::testing::TempDir()) /
               ("isubd-viewer-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
        fs::create_directories(path);
    }
    ~ScratchDir() {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    }
    std::string operator/(const std::string& name) const { return (path / name).string(); }
};

viewer::Image Checkerboard(int width, int height) {
    viewer::Image image;
    image.width = width;
    image.height = height;
    image.rgba.resize(std::size_t(width) * std::size_t(height) * 4);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            std::uint8_t* p = image.GetRow(y) + 4 * x;
            p[0] = std::uint8_t((x * 7 + y) & 0xff);
            p[1] = std::uint8_t(((x + y) & 1) ? 255 : 0);
            p[2] = std::uint8_t(y * 3);
            p[3] = 255;
        }
    }
    return image;
}

} // namespace

TEST(ViewerImage, PngRoundTripIsExact) {
    ScratchDir dir;
    const viewer::Image image = Checkerboard(37, 23);
    viewer::WritePng(dir / "a.png", image);
    const viewer::Image back = viewer::ReadPng(dir / "a.png");
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 23);
    EXPECT_EQ(back.rgba, image.rgba);
    EXPECT_FALSE(fs::exists(dir / "a.png.tmp." + std::to_string(::getpid())));
}

TEST(ViewerImage, CompareCountsPixelsBeyondTheTolerance) {
    const viewer::Image a = Checkerboard(10, 10);
    viewer::Image b = a;
    b.GetRow(2)[4 * 3 + 0] = std::uint8_t(a.GetRow(2)[4 * 3 + 0] + 2); // within tolerance 2
    b.GetRow(5)[4 * 1 + 2] = std::uint8_t(a.GetRow(5)[4 * 1 + 2] + 3); // beyond
    b.GetRow(9)[4 * 9 + 1] = std::uint8_t(255 - a.GetRow(9)[4 * 9 + 1]);
    const viewer::ImageDifference d = viewer::CompareImages(b, a, 2);
    EXPECT_EQ(d.numPixels, 100);
    EXPECT_EQ(d.numDifferent, 2);
    EXPECT_EQ(d.maxChannelDifference, 255);
    // Differing pixels are red in the diff image, the others are not.
    EXPECT_EQ(d.diff.GetRow(5)[4 * 1 + 0], 255);
    EXPECT_EQ(d.diff.GetRow(5)[4 * 1 + 1], 0);
    EXPECT_NE(d.diff.GetRow(2)[4 * 3 + 1], 0);
    EXPECT_EQ(viewer::CompareImages(a, a, 0).numDifferent, 0);
    EXPECT_THROW(viewer::CompareImages(a, Checkerboard(10, 11), 2), std::invalid_argument);
}

TEST(ViewerImage, UnreadableFilesNameThePath) {
    ScratchDir dir;
    std::ofstream(dir / "text.png") << "not a png";
    try {
        viewer::ReadPng(dir / "text.png");
        FAIL();
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("text.png: not a PNG file"), std::string::npos);
    }
    // A truncated PNG is refused, not read past its end.
    viewer::WritePng(dir / "ok.png", Checkerboard(64, 64));
    const std::uintmax_t size = fs::file_size(dir / "ok.png");
    fs::resize_file(dir / "ok.png", size / 2);
    EXPECT_THROW(viewer::ReadPng(dir / "ok.png"), std::runtime_error);
    EXPECT_THROW(viewer::ReadPng(dir / "missing.png"), std::runtime_error);
}

TEST(ViewerCamera, ParsesAndRefuses) {
    viewer::Camera c;
    viewer::ParseCamera("45,-10,2.5", c);
    EXPECT_EQ(c.azimuth, 45);
    EXPECT_EQ(c.elevation, -10);
    EXPECT_EQ(c.distance, 2.5);
    for (const char* bad : {"", "1,2", "1,2,0", "1,2,-3", "a,b,c", "1,95,2", "1,2,3,4", "1;2;3"}) {
        EXPECT_THROW(viewer::ParseCamera(bad, c), std::invalid_argument) << bad;
    }
}

TEST(ViewerCamera, EyeLooksAtTheFramedBoxFromTheGivenAngles) {
    viewer::Camera c;
    c.azimuth = 90;
    c.elevation = 0;
    c.distance = 3;
    c.Frame(Eigen::Vector3d(-1, -2, -2), Eigen::Vector3d(1, 2, 2)); // radius 3, centre 0
    const Eigen::Vector3d eye = c.GetEye();
    EXPECT_NEAR(eye[0], 9, 1e-12); // azimuth 90: on +x
    EXPECT_NEAR(eye[1], 0, 1e-12);
    EXPECT_NEAR(eye[2], 0, 1e-12);
    // The view matrix maps the eye to the origin and the target onto -z.
    const Eigen::Matrix4f view = c.GetView();
    const Eigen::Vector4f target = view * Eigen::Vector4f(0, 0, 0, 1);
    EXPECT_NEAR(target[0], 0, 1e-5);
    EXPECT_NEAR(target[1], 0, 1e-5);
    EXPECT_NEAR(target[2], -9, 1e-5);
}

TEST(ViewerCamera, ParsesTheUpAxisAndRefusesOthers) {
    EXPECT_EQ(viewer::ParseUpAxis("y"), viewer::UpAxis::Y);
    EXPECT_EQ(viewer::ParseUpAxis("z"), viewer::UpAxis::Z);
    EXPECT_EQ(viewer::Camera().up, viewer::UpAxis::Y); // most OBJ files have y up
    for (const char* bad : {"", "x", "Y", "-z", "yz", " y"}) {
        EXPECT_THROW(viewer::ParseUpAxis(bad), std::invalid_argument) << bad;
    }
    try {
        viewer::ParseUpAxis("x");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), "--up: unknown value 'x' (expected y or z)");
    }
}

namespace {

// The view's right, up and backward unit vectors are the rows of its rotation.
void ExpectViewBasis(const viewer::Camera& c, const Eigen::Vector3d& right,
                     const Eigen::Vector3d& up, const Eigen::Vector3d& back, double tolerance) {
    const Eigen::Matrix3d rotation = c.GetView().block<3, 3>(0, 0).cast<double>();
    EXPECT_LT((rotation.row(0).transpose() - right).norm(), tolerance) << rotation;
    EXPECT_LT((rotation.row(1).transpose() - up).norm(), tolerance) << rotation;
    EXPECT_LT((rotation.row(2).transpose() - back).norm(), tolerance) << rotation;
}

viewer::Camera FramedCamera(viewer::UpAxis up, double azimuth, double elevation) {
    viewer::Camera c;
    c.up = up;
    c.azimuth = azimuth;
    c.elevation = elevation;
    c.distance = 2;
    c.Frame(Eigen::Vector3d(-1, 0, 1), Eigen::Vector3d(3, 4, 3)); // centre (1, 2, 2), radius 3
    return c;
}

} // namespace

TEST(ViewerCamera, AnglesAreAboutTheUpAxis) {
    using viewer::UpAxis;
    const Eigen::Vector3d x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    // z up: azimuth 0 is on -y looking along +y, x to the right, z up on the screen.
    viewer::Camera c = FramedCamera(UpAxis::Z, 0, 0);
    EXPECT_LT((c.GetEye() - Eigen::Vector3d(1, -4, 2)).norm(), 1e-12) << c.GetEye();
    ExpectViewBasis(c, x, z, -y, 1e-6);
    // y up: azimuth 0 is on +z looking along -z (OpenGL's front view), y up on the screen.
    c = FramedCamera(UpAxis::Y, 0, 0);
    EXPECT_LT((c.GetEye() - Eigen::Vector3d(1, 2, 8)).norm(), 1e-12) << c.GetEye();
    ExpectViewBasis(c, x, y, z, 1e-6);
    // Azimuth 90 is on +x for both; looking along -x with y up, -z is to the right.
    c = FramedCamera(UpAxis::Z, 90, 0);
    EXPECT_LT((c.GetEye() - Eigen::Vector3d(7, 2, 2)).norm(), 1e-12) << c.GetEye();
    ExpectViewBasis(c, y, z, x, 1e-6);
    c = FramedCamera(UpAxis::Y, 90, 0);
    EXPECT_LT((c.GetEye() - Eigen::Vector3d(7, 2, 2)).norm(), 1e-12) << c.GetEye();
    ExpectViewBasis(c, -z, y, x, 1e-6);
    // Elevation 30 raises the eye along the up axis: 6 sin 30 = 3 above the centre.
    c = FramedCamera(UpAxis::Y, 0, 30);
    EXPECT_LT((c.GetEye() - Eigen::Vector3d(1, 5, 2 + 3 * std::sqrt(3.0))).norm(), 1e-12);
    ExpectViewBasis(c, x, Eigen::Vector3d(0, std::sqrt(3.0) / 2, -0.5),
                    Eigen::Vector3d(0, 0.5, std::sqrt(3.0) / 2), 1e-6);
    c = FramedCamera(UpAxis::Z, 0, 30);
    EXPECT_LT((c.GetEye() - Eigen::Vector3d(1, 2 - 3 * std::sqrt(3.0), 5)).norm(), 1e-12);
    // Looking (almost) straight down the up axis, the far side is up on the screen.
    ExpectViewBasis(FramedCamera(UpAxis::Z, 0, 89), x, y, z, 0.02);
    ExpectViewBasis(FramedCamera(UpAxis::Y, 0, 89), x, -z, y, 0.02);
    // The target sits on the view axis at the framed distance for both.
    for (UpAxis up : {UpAxis::Y, UpAxis::Z}) {
        const Eigen::Vector4f target =
            FramedCamera(up, 30, 25).GetView() * Eigen::Vector4f(1, 2, 2, 1);
        EXPECT_LT((target - Eigen::Vector4f(0, 0, -6, 1)).norm(), 1e-5) << target;
    }
}

TEST(ViewerCamera, YUpShowsTheTurnedMeshAsZUpShowsTheMesh) {
    // A z-up mesh turned to y up, p -> turn p = (x, z, -y), framed and seen with the same
    // angles (and panned alike), lands on the same view coordinates.
    Eigen::Matrix3d turn;
    turn << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    const Eigen::Vector3d lo(-1, 0, 1), hi(3, 4, 3);
    for (const double azimuth : {0.0, 30.0, 135.0, -100.0}) {
        for (const double elevation : {-89.0, -40.0, 0.0, 25.0, 88.0, 89.0}) {
            viewer::Camera z, y;
            z.up = viewer::UpAxis::Z;
            y.up = viewer::UpAxis::Y;
            for (viewer::Camera* c : {&z, &y}) {
                c->azimuth = azimuth;
                c->elevation = elevation;
            }
            z.Frame(lo, hi);
            y.Frame((turn * lo).cwiseMin(turn * hi), (turn * lo).cwiseMax(turn * hi));
            z.Pan(0.1, -0.2);
            y.Pan(0.1, -0.2);
            EXPECT_LT((y.target - turn * z.target).norm(), 1e-12);
            EXPECT_LT((y.GetEye() - turn * z.GetEye()).norm(), 1e-12);
            const Eigen::Matrix4d viewZ = z.GetView().cast<double>();
            const Eigen::Matrix4d viewY = y.GetView().cast<double>();
            EXPECT_LT((viewY.block<3, 3>(0, 0) * turn - viewZ.block<3, 3>(0, 0)).norm(), 1e-6)
                << azimuth << "," << elevation;
            EXPECT_LT((viewY.col(3) - viewZ.col(3)).norm(), 1e-5) << azimuth << "," << elevation;
        }
    }
    // The isophotes' direction turns with the mesh, exactly.
    viewer::Camera z, y;
    z.up = viewer::UpAxis::Z;
    const Eigen::Vector3d direction(0.3, -0.5, 0.8);
    EXPECT_EQ(z.ToWorld(direction), direction);
    const Eigen::Vector3d turned = turn * direction;
    EXPECT_EQ(y.ToWorld(direction), turned);
}

namespace {

viewer::ViewerSettings Settings(const std::string& mesh, const std::string& scheme, int level) {
    viewer::ViewerSettings s;
    s.job.input = mesh;
    s.job.scheme.scheme = scheme;
    s.job.levels = level;
    return s;
}

} // namespace

TEST(ViewerTension, ScalesTheDefaultTensionsExactly) {
    viewer::ViewerSettings s = Settings("grid:4x4", "lagrange", 1);
    s.tensionPercent = 120;
    // Binary 4-point: the default outer weight is A_1 = L_{-1}(1/2) = -1/16 (math.md §3).
    ASSERT_EQ(mask::LagrangeMask::GetDefaultTensions(2, 0),
              std::vector<mask::Rational>{mask::Rational(-1, 16)});
    const tools::SchemeCliOptions scaled = viewer::GetScaledSchemeOptions(s);
    ASSERT_EQ(scaled.tensions.size(), 1u);
    EXPECT_EQ(mask::ParseRational(scaled.tensions[0]), mask::Rational(-3, 40));
    EXPECT_EQ(mask::ParseRational(scaled.tensionsV[0]), mask::Rational(-3, 40));

    s.job.scheme.scheme = "kobbelt";
    s.job.scheme.omega = "1";
    s.tensionPercent = 90;
    EXPECT_EQ(mask::ParseRational(viewer::GetScaledSchemeOptions(s).omega), mask::Rational(9, 10));
    s.tensionPercent = 0;
    EXPECT_THROW(viewer::GetScaledSchemeOptions(s), std::invalid_argument);
}

TEST(ViewerModel, LevelZeroIsTheControlMesh) {
    viewer::ViewerModel model;
    model.Build(Settings(Asset("cube.obj"), "kobbelt", 0));
    model.Evaluate(osd::EvaluatorKind::Isubd);
    EXPECT_EQ(model.GetNumFaces(), 6);
    EXPECT_EQ(model.GetTriangles().size(), 6u * 2 * 3);
    EXPECT_EQ(model.GetEdges().size(), 12u * 2); // a cube has 12 edges
    EXPECT_EQ(model.GetPositions(), model.GetCagePositions());
    // Normals point outward: at a cube corner, along the diagonal.
    const std::vector<float>& p = model.GetPositions();
    const std::vector<float>& n = model.GetNormals();
    Eigen::Vector3d lo, hi;
    model.GetBounds(lo, hi);
    const Eigen::Vector3d centre = 0.5 * (lo + hi);
    for (std::size_t i = 0; i < p.size(); i += 3) {
        const Eigen::Vector3d out(p[i] - centre[0], p[i + 1] - centre[1], p[i + 2] - centre[2]);
        const Eigen::Vector3d normal(n[i], n[i + 1], n[i + 2]);
        EXPECT_NEAR(normal.norm(), 1, 1e-6);
        EXPECT_NEAR(normal.dot(out.normalized()), 1, 1e-5);
    }
}

TEST(ViewerModel, RefinedMeshInterpolatesTheMovingCage) {
    viewer::ViewerModel model;
    viewer::ViewerSettings settings = Settings(Asset("closed-valences.obj"), "kobbelt", 2);
    settings.normals = viewer::NormalSource::Faces; // the vertex table
    model.Build(settings);
    ASSERT_NE(model.GetStencilTable(), nullptr);
    // Closed all-quad mesh: 66 faces, 16 per face after two binary levels; every edge is
    // shared by two quads, so edges = 2 x faces.
    EXPECT_EQ(model.GetNumFaces(), 66 * 16);
    EXPECT_EQ(model.GetEdges().size(), 2u * 2 * 66 * 16);
    for (double time : {0.0, 0.3}) {
        model.Deform(time);
        model.Evaluate(osd::EvaluatorKind::OsdCpu);
        const std::vector<float>& cage = model.GetCagePositions();
        const std::vector<float>& p = model.GetPositions();
        // Interpolatory: every control point, moved or not, is a vertex of the refined mesh.
        for (std::size_t c = 0; c < cage.size(); c += 3) {
            double best = 1e30;
            for (std::size_t i = 0; i < p.size(); i += 3) {
                best = std::min<double>(best, std::hypot(p[i] - cage[c], p[i + 1] - cage[c + 1],
                                                         p[i + 2] - cage[c + 2]));
            }
            EXPECT_LT(best, 1e-5) << "control point " << c / 3 << " at time " << time;
        }
    }
    // The evaluators agree on the deformed cage.
    const std::vector<float> cpu = model.GetPositions();
    model.Evaluate(osd::EvaluatorKind::Isubd);
    for (std::size_t i = 0; i < cpu.size(); ++i) {
        ASSERT_NEAR(model.GetPositions()[i], cpu[i], 1e-5);
    }
}

TEST(ViewerModel, ScatteredPointsLieOnTheLimitSurface) {
    // At level 0 and at level 2, with either normal source: the points are the location
    // table's (evaluated here in double at the same random locations by tools::), lifted
    // along the limit normal by a 500th of the box's diagonal.
    for (int level : {0, 2}) {
        viewer::ViewerSettings settings = Settings(Asset("closed-valences.obj"), "kobbelt", level);
        settings.scatter = 300;
        settings.scatterSeed = 7;
        viewer::ViewerModel model;
        model.Build(settings);
        model.Evaluate(osd::EvaluatorKind::Isubd);
        const std::vector<float>& p = model.GetScatterPositions();
        ASSERT_EQ(p.size(), 3u * 300);
        tools::TableJobOptions options = settings.job;
        options.levels = 1;
        const tools::TableJob job = tools::PrepareTableJob(options, "test");
        const tools::LimitLocations locations = tools::GetRandomLocations(
            300, 7, far::LimitStencilTableFactory::GetPtexFaceHoles(*job.refiner));
        // The viewer's locations are floats.
        tools::LimitLocations rounded = locations;
        for (std::size_t i = 0; i < rounded.GetNumLocations(); ++i) {
            rounded.s[i] = double(float(rounded.s[i]));
            rounded.t[i] = double(float(rounded.t[i]));
        }
        const tools::LimitValues values = tools::EvaluateLimit(job, rounded, 1e-6);
        Eigen::Vector3d lo, hi;
        model.GetBounds(lo, hi);
        const double lift = (hi - lo).norm() / 500;
        for (std::size_t i = 0; i < 300; ++i) {
            const double distance =
                std::hypot(p[3 * i] - values.positions[i][0], p[3 * i + 1] - values.positions[i][1],
                           p[3 * i + 2] - values.positions[i][2]);
            EXPECT_NEAR(distance, lift, 1e-4) << "level " << level << " point " << i;
        }
    }
}

TEST(ViewerModel, FailedBuildKeepsTheShownModel) {
    viewer::ViewerModel model;
    model.Build(Settings(Asset("cube.obj"), "kobbelt", 1));
    const int faces = model.GetNumFaces();
    // The cube has valence-3 vertices: the 6-point tensor-product scheme refuses it.
    viewer::ViewerSettings sixPoint = Settings(Asset("cube.obj"), "lagrange", 1);
    sixPoint.job.scheme.points = "6";
    EXPECT_THROW(model.Build(sixPoint), std::exception);
    EXPECT_EQ(model.GetNumFaces(), faces);
    EXPECT_THROW(model.Build(Settings(Asset("no-such-mesh.obj"), "kobbelt", 1)), std::exception);
    EXPECT_EQ(model.GetNumFaces(), faces);
}

// The command line.

namespace {

struct ViewerRun {
    int exitCode;
    std::string err;
};

ViewerRun RunViewer(const ScratchDir& dir, const std::string& environment,
                    const std::string& args) {
    const std::string err = dir / "stderr.txt";
    const std::string command = "cd '" + std::string(ISUBD_SOURCE_DIR) + "' && env -u DISPLAY " +
                                environment + " '" + ISUBD_VIEWER + "' " + args + " 2>'" + err +
                                "' >/dev/null";
    const int code = test::ExitCode(std::system(command.c_str()));
    return {code, test::Slurp(err)};
}

} // namespace

TEST(ViewerCli, RendersHeadlessWithNoDisplay) {
    ScratchDir dir;
    const ViewerRun r = RunViewer(dir, "",
                                  "assets/cube.obj --levels 2 --size 64x48 --offscreen '" +
                                      (dir / "cube.png") + "'");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    const viewer::Image image = viewer::ReadPng(dir / "cube.png");
    EXPECT_EQ(image.width, 64);
    EXPECT_EQ(image.height, 48);
    // Not blank: the surface covers part of the picture.
    const viewer::Image blank = [&] {
        viewer::Image b = image;
        for (std::size_t i = 0; i < b.rgba.size(); ++i) {
            b.rgba[i] = image.rgba[i % 4]; // the corner pixel is background
        }
        return b;
    }();
    EXPECT_GT(viewer::CompareImages(image, blank, 10).numDifferent, 64 * 48 / 10);
}

TEST(ViewerCli, BadInputGivesOneLineAndNoFile) {
    ScratchDir dir;
    const std::string out = dir / "out.png";
    struct Case {
        std::string environment, args, message;
        int exitCode;
    };
    const Case cases[] = {
        {"", "assets/no-such.obj --offscreen '" + out + "'", "assets/no-such.obj", 1},
        {"", "assets/cube.obj --size 0x10 --offscreen '" + out + "'", "--size '0x10'", 1},
        {"", "assets/cube.obj --size 640 --offscreen '" + out + "'", "--size '640'", 1},
        {"", "assets/cube.obj --size 99999x10 --offscreen '" + out + "'", "--size", 1},
        {"", "assets/cube.obj --camera 1,2 --offscreen '" + out + "'", "--camera '1,2'", 1},
        {"", "assets/cube.obj --up x --offscreen '" + out + "'",
         "--up: unknown value 'x' (expected y or z)", 1},
        {"", "assets/cube.obj --up x", "--up: unknown value 'x' (expected y or z)",
         1}, // before any window
        {"", "assets/cube.obj --shading flat --offscreen '" + out + "'",
         "--shading: unknown value 'flat'", 1},
        {"", "assets/cube.obj --levels -1 --offscreen '" + out + "'", "--levels -1", 1},
        {"", "assets/cube.obj --scheme lagrange --points 6 --offscreen '" + out + "'", "vertex 0",
         1},
        {"", "assets/cube.obj --evaluator gpu --offscreen '" + out + "'",
         "--evaluator: unknown value 'gpu' (expected isubd, osd-cpu, osd-omp, far, osd-glcompute "
         "or osd-glxfb)",
         1},
        {"GALLIUM_DRIVER=bogus", "assets/cube.obj --offscreen '" + out + "'", "no OSMesa context",
         1},
        // No EGL vendor library: glvnd finds no driver.
        {"__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json",
         "assets/cube.obj --gl egl --offscreen '" + out + "'", "no EGL context", 1},
        {"", "assets/cube.obj --gl vulkan --offscreen '" + out + "'",
         "--gl: unknown value 'vulkan'", 1},
        // Osd's GL evaluators cannot see an OSMesa context: the line names the back end.
        {"", "assets/cube.obj --evaluator osd-glcompute --offscreen '" + out + "'",
         "needs --offscreen OUT.png --gl egl", 1},
        {"", "assets/cube.obj --evaluator osd-glxfb", "needs --offscreen OUT.png --gl egl", 1},
        {"", "assets/cube.obj --offscreen '" + (dir / "missing-dir/out.png") + "'",
         "missing-dir/out.png", 1},
        // No display and no --offscreen: the window cannot open, and says what to do.
        {"", "assets/cube.obj", "use --offscreen", 1},
        {"", "assets/cube.obj --no-such-flag", "--no-such-flag", 2},
    };
    for (const Case& c : cases) {
        const ViewerRun r = RunViewer(dir, c.environment, c.args);
        EXPECT_EQ(r.exitCode, c.exitCode) << c.args << "\n" << r.err;
        EXPECT_EQ(CountLines(r.err), 1) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find("isubd-viewer: error: "), std::string::npos) << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_FALSE(fs::exists(out)) << c.args;
    }
    // Nothing half-written is left behind either.
    for (const auto& entry : fs::directory_iterator(dir.path)) {
        EXPECT_EQ(entry.path().filename(), "stderr.txt");
    }
}

// As every isubd command's (Cli.HelpExitsZero): exit 0 and the usage, naming the viewer's
// own options and the scheme options it shares with isubd refine.
TEST(ViewerCli, HelpExitsZero) {
    ScratchDir dir;
    const std::string out = dir / "stdout.txt";
    const std::string command = "'" + std::string(ISUBD_VIEWER) + "' --help >'" + out + "'";
    EXPECT_EQ(test::ExitCode(std::system(command.c_str())), 0);
    const std::string help = test::Slurp(out);
    EXPECT_NE(help.find("Usage: "), std::string::npos) << help;
    EXPECT_NE(help.find(" [OPTIONS] IN"), std::string::npos) << help;
    for (const char* option :
         {" IN ", " --scheme ", " --arity ", " --tension-v ", " --omega ", " --levels ",
          " --evaluator ", " --tension-scale ", " --offscreen ", " --gl ", " --size ", " --camera ",
          " --shading ", " --normals ", " --cage ", " --frames ", " --screenshot "}) {
        EXPECT_NE(help.find(option), std::string::npos) << option;
    }
}

// Issue 26, as for isubd refine (Cli.SchemeOptionsTheSchemeDoesNotUseAreRefused): the viewer
// parses the scheme options with the same code and refuses, as a usage error (exit 2), an
// option its scheme does not use. Its default scheme is kobbelt: a Lagrange option alone is
// refused, before any window or image.
TEST(ViewerCli, SchemeOptionsTheSchemeDoesNotUseAreRefused) {
    ScratchDir dir;
    const std::string out = dir / "out.png";
    const std::string lagrange =
        " is the Lagrange schemes' parameter; the kobbelt scheme does not use it (";
    const std::pair<std::string, std::string> cases[] = {
        {"--arity 3", "--arity" + lagrange + "add --scheme lagrange)"},
        {"--points 4", "--points" + lagrange + "add --scheme lagrange)"},
        {"--tension -1/16", "--tension" + lagrange + "add --scheme lagrange)"},
        {"--tension-v -1/16", "--tension-v" + lagrange + "add --scheme lagrange)"},
        {"--ends paper", "--ends" + lagrange + "add --scheme lagrange)"},
        {"--scheme kobbelt --ends polynomial",
         "--ends" + lagrange + "use --scheme lagrange, or leave --ends out)"},
        {"--scheme lagrange --omega 1",
         "--omega is Kobbelt's parameter; the lagrange scheme does not use it (use --scheme "
         "kobbelt, or leave --omega out)"},
    };
    for (const auto& c : cases) {
        for (const std::string& where : {" --offscreen '" + out + "'", std::string()}) {
            const std::string args = "assets/cube.obj " + c.first + where;
            const ViewerRun r = RunViewer(dir, "", args);
            EXPECT_EQ(r.exitCode, 2) << args;
            EXPECT_EQ(r.err, "isubd-viewer: error: " + c.second + "\n") << args;
            EXPECT_FALSE(fs::exists(out)) << args;
        }
    }
    // The scheme that uses them takes them: omega changes the picture.
    const std::string omega1 = dir / "omega1.png", omega3 = dir / "omega3.png";
    for (const auto& run : {std::make_pair(omega1, ""), std::make_pair(omega3, " --omega 3")}) {
        const ViewerRun r = RunViewer(dir, "",
                                      std::string("assets/cube.obj --levels 2 --size 96x72") +
                                          run.second + " --offscreen '" + run.first + "'");
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    EXPECT_GT(
        viewer::CompareImages(viewer::ReadPng(omega1), viewer::ReadPng(omega3), 10).numDifferent,
        96 * 72 / 10); // the shape and its framing change
    const ViewerRun r =
        RunViewer(dir, "", "assets/cube.obj --scheme lagrange --arity 3 --offscreen '" + out + "'");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(fs::exists(out));
}

TEST(ViewerModel, LimitNormalsByDefaultCloseToTheFacesButNotEqual) {
    EXPECT_EQ(viewer::ParseNormalSource("limit"), viewer::NormalSource::Limit);
    EXPECT_EQ(viewer::ParseNormalSource("faces"), viewer::NormalSource::Faces);
    EXPECT_THROW(viewer::ParseNormalSource("vertex"), std::invalid_argument);
    viewer::ViewerSettings s = Settings(Asset("closed-valences.obj"), "kobbelt", 3);
    ASSERT_EQ(s.normals, viewer::NormalSource::Limit);
    viewer::ViewerModel limit, faces;
    limit.Build(s);
    s.normals = viewer::NormalSource::Faces;
    faces.Build(s);
    limit.Evaluate(osd::EvaluatorKind::OsdCpu);
    faces.Evaluate(osd::EvaluatorKind::OsdCpu);
    EXPECT_EQ(limit.GetNormalSource(), viewer::NormalSource::Limit);
    EXPECT_EQ(faces.GetNormalSource(), viewer::NormalSource::Faces);
    ASSERT_NE(limit.GetLimitStencilTable(), nullptr);
    // No twins or holes: the limit table's vertices are the level's, in order.
    ASSERT_EQ(limit.GetPositions().size(), faces.GetPositions().size());
    EXPECT_EQ(limit.GetTriangles(), faces.GetTriangles());
    double largest = 0;
    for (std::size_t i = 0; i < limit.GetPositions().size(); i += 3) {
        Eigen::Vector3d a, b;
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(limit.GetPositions()[i + c], faces.GetPositions()[i + c], 1e-5);
            a[c] = limit.GetNormals()[i + c];
            b[c] = faces.GetNormals()[i + c];
        }
        EXPECT_NEAR(a.norm(), 1, 1e-5);
        largest = std::max(largest, std::acos(std::min(1.0, a.dot(b) / b.norm())));
    }
    // The faces' normals of level 3 are within a few degrees of the limit's, not equal.
    EXPECT_LT(largest * 180 / 3.14159265358979, 10.0);
    EXPECT_GT(largest * 180 / 3.14159265358979, 0.01);
    // The control mesh has no limit table: the faces' normals.
    viewer::ViewerModel control;
    control.Build(Settings(Asset("cube.obj"), "kobbelt", 0));
    EXPECT_EQ(control.GetNormalSource(), viewer::NormalSource::Faces);
}

namespace {

// |gpu - cpu| <= 2 n eps sum_i |w_i| |p_i| per component, n the stencil's size: the
// classic bound of an n-term float sum (each evaluator's error is within n eps of the
// exact sum; FMA contraction on the GPU stays within it), twice for the two sides.
// Returns the largest ratio of the difference to that bound (<= 1 passes).
double WorstRatio(const std::vector<int>& sizes, const std::vector<int>& offsets,
                  const std::vector<int>& indices, const std::vector<float>& weights,
                  const std::vector<float>& control, const std::vector<float>& gpu,
                  const std::vector<float>& cpu) {
    const double eps = std::numeric_limits<float>::epsilon();
    double worst = 0;
    for (std::size_t s = 0; s < sizes.size(); ++s) {
        for (int c = 0; c < 3; ++c) {
            double magnitude = 0;
            for (int k = offsets[s]; k < offsets[s] + sizes[s]; ++k) {
                magnitude += std::abs(weights[std::size_t(k)]) *
                             std::abs(control[3 * std::size_t(indices[std::size_t(k)]) + c]);
            }
            const double bound = 2 * sizes[s] * eps * magnitude + 1e-30;
            worst = std::max(worst, std::abs(gpu[3 * s + c] - cpu[3 * s + c]) / bound);
        }
    }
    return worst;
}

} // namespace

// Osd's GL evaluators under EGL against isubd's CPU evaluator, on every bundled asset that
// Kobbelt refines, for the vertex table and the limit table (positions, du, dv), read back
// once: within the float-rounding bound of WorstRatio.
TEST(ViewerGpu, GLEvaluatorsEqualTheCpuEvaluatorOnEveryAsset) {
    viewer::OffscreenContext context(64, 64, viewer::HeadlessBackend::Egl);
    context.BindFramebuffer(); // Osd::GLXFBEvaluator draws: no default framebuffer here
    int numAssets = 0;
    double worst = 0;
    for (const auto& entry : fs::directory_iterator(ISUBD_ASSETS)) {
        if (entry.path().extension() != ".obj") {
            continue;
        }
        for (viewer::NormalSource normals :
             {viewer::NormalSource::Faces, viewer::NormalSource::Limit}) {
            viewer::ViewerSettings s = Settings(entry.path().string(), "kobbelt", 2);
            s.normals = normals;
            viewer::ViewerModel model;
            try {
                model.Build(s);
            } catch (const std::exception&) {
                continue; // not a mesh Kobbelt takes (counted below)
            }
            model.Deform(0.3); // not the rest positions: a moved cage
            model.Evaluate(osd::EvaluatorKind::Isubd);
            numAssets += normals == viewer::NormalSource::Faces;
            const std::vector<float>& control = model.GetCagePositions();
            for (viewer::GpuEvaluatorKind kind :
                 {viewer::GpuEvaluatorKind::GLCompute, viewer::GpuEvaluatorKind::GLXFB}) {
                SCOPED_TRACE(entry.path().filename().string() + " " +
                             viewer::GetGpuEvaluatorName(kind) + " " +
                             viewer::GetNormalSourceName(normals));
                viewer::GpuEvaluation gpu(kind, model.GetStencilTable(),
                                          model.GetLimitStencilTable(), int(control.size() / 3));
                gpu.Evaluate(control);
                ASSERT_EQ(gpu.ReadPositions().size(), model.GetPositions().size());
                if (const far::LimitStencilTable* t = model.GetLimitStencilTable()) {
                    const osd::LimitEvaluation cpu =
                        osd::EvaluateLimitStencils(*t, osd::EvaluatorKind::Isubd, control);
                    const std::vector<float>* w[3] = {&t->GetWeights(), &t->GetDuWeights(),
                                                      &t->GetDvWeights()};
                    const std::vector<float> g[3] = {gpu.ReadPositions(), gpu.ReadDu(),
                                                     gpu.ReadDv()};
                    const std::vector<float>* c[3] = {&cpu.positions, &cpu.du, &cpu.dv};
                    for (int i = 0; i < 3; ++i) {
                        const double r =
                            WorstRatio(t->GetSizes(), t->GetOffsets(), t->GetControlIndices(),
                                       *w[i], control, g[i], *c[i]);
                        EXPECT_LE(r, 1.0) << "output " << i;
                        worst = std::max(worst, r);
                    }
                } else {
                    const far::StencilTable& v = *model.GetStencilTable();
                    const double r = WorstRatio(v.GetSizes(), v.GetOffsets(), v.GetControlIndices(),
                                                v.GetWeights(), control, gpu.ReadPositions(),
                                                model.GetPositions());
                    EXPECT_LE(r, 1.0);
                    worst = std::max(worst, r);
                }
            }
        }
    }
    EXPECT_GE(numAssets, 15);
    std::printf("GL evaluators on %d assets: worst difference %.3g of the bound\n", numAssets,
                worst);
}

// The image metric itself: a real golden with a small block changed just past the channel
// tolerance fails isubd_image_compare once the block exceeds 0.1 % of the pixels, and
// passes below it; a change within the tolerance passes everywhere.
TEST(ViewerImage, GoldenWithAChangedBlockFailsTheComparison) {
    ScratchDir dir;
    const std::string golden = std::string(ISUBD_SOURCE_DIR) + "/tests/golden/cube-kobbelt-l3.png";
    const viewer::Image image = viewer::ReadPng(golden);
    auto compare = [&](int block, int delta) {
        viewer::Image changed = image;
        const int x0 = (image.width - block) / 2, y0 = (image.height - block) / 2;
        for (int y = y0; y < y0 + block; ++y) {
            for (int x = x0; x < x0 + block; ++x) {
                for (int c = 0; c < 3; ++c) {
                    std::uint8_t& v = changed.GetRow(y)[4 * x + c];
                    v = std::uint8_t(v >= 128 ? v - delta : v + delta);
                }
            }
        }
        viewer::WritePng(dir / "changed.png", changed);
        const std::string command = "'" + std::string(ISUBD_IMAGE_COMPARE) + "' '" +
                                    (dir / "changed.png") + "' '" + golden + "' '" +
                                    (dir / "diff.png") + "' >/dev/null";
        return test::ExitCode(std::system(command.c_str()));
    };
    ASSERT_EQ(image.width * image.height, 76800); // 0.1 % is 76.8 pixels
    EXPECT_EQ(compare(9, 3), 1);                  // 81 pixels off by 3: must fail
    EXPECT_EQ(compare(8, 3), 0);                  // 64 pixels: within the bounded count
    EXPECT_EQ(compare(240, 2), 0);                // every pixel of the block within the tolerance
    EXPECT_EQ(compare(30, 40), 1);                // a visible 30x30 blot
}

// Every named option of the viewer refuses other names in one line that lists the choices.
TEST(ViewerOptions, NamesParseAndOtherNamesAreRefusedWithTheChoices) {
    auto message = [](auto parse, const std::string& name) {
        try {
            parse(name);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_EQ(viewer::ParseShading("isophote"), viewer::Shading::Isophote);
    EXPECT_EQ(viewer::ParseHeadlessBackend("egl"), viewer::HeadlessBackend::Egl);
    EXPECT_EQ(message(viewer::ParseShading, "flat"),
              "--shading: unknown value 'flat' (expected smooth, isophote or none)");
    EXPECT_EQ(message(viewer::ParseNormalSource, "vertex"),
              "--normals: unknown value 'vertex' (expected limit or faces)");
    EXPECT_EQ(message(viewer::ParseHeadlessBackend, "vulkan"),
              "--gl: unknown value 'vulkan' (expected osmesa or egl)");
}

TEST(ViewerCli, DrawsScatteredPointsHeadless) {
    ScratchDir dir;
    const std::string common = "assets/closed-valences.obj --levels 2 --size 160x120 ";
    ASSERT_EQ(RunViewer(dir, "", common + "--offscreen '" + (dir / "plain.png") + "'").exitCode, 0);
    const ViewerRun r =
        RunViewer(dir, "", common + "--scatter 400 --offscreen '" + (dir / "points.png") + "'");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const viewer::Image plain = viewer::ReadPng(dir / "plain.png");
    const viewer::Image points = viewer::ReadPng(dir / "points.png");
    // The points are green (0.05, 0.65, 0.25): the pixels that changed are green ones.
    int changed = 0, green = 0;
    for (int y = 0; y < plain.height; ++y) {
        for (int x = 0; x < plain.width; ++x) {
            const std::uint8_t* a = plain.GetRow(y) + 4 * x;
            const std::uint8_t* b = points.GetRow(y) + 4 * x;
            if (std::abs(int(a[0]) - int(b[0])) + std::abs(int(a[1]) - int(b[1])) +
                    std::abs(int(a[2]) - int(b[2])) >
                30) {
                ++changed;
                green += b[1] > b[0] + 40 && b[1] > b[2] + 40 ? 1 : 0;
            }
        }
    }
    EXPECT_GT(changed, 200);
    EXPECT_GT(green, changed * 8 / 10);
    const ViewerRun bad =
        RunViewer(dir, "", common + "--scatter -3 --offscreen '" + (dir / "bad.png") + "'");
    EXPECT_NE(bad.exitCode, 0);
    EXPECT_FALSE(fs::exists(dir / "bad.png"));
}
