#ifndef ISUBD_TESTS_TEST_HELPERS_H
#define ISUBD_TESTS_TEST_HELPERS_H

// Helpers shared by the test programs, in three sections by what they need:
//
//  - the standard library only: every test program, the CLI tests included (they link no
//    isubd library and run the real binaries);
//  - exact arithmetic (isubd/mask, GMP): programs that link isubd;
//  - the refinement library (far, io): programs that link isubd.
//
// A section is compiled only where its headers are on the include path, so that every test
// program includes this one header. Asset() needs ISUBD_ASSETS (tests/CMakeLists.txt
// defines it for the programs that read assets). No GoogleTest here: the fuzz replay
// driver has none.

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

#if __has_include("isubd/mask/rational.h")
#define ISUBD_TEST_HELPERS_EXACT 1
#include "isubd/mask/rational.h"
#endif

#if __has_include("isubd/far/primvarRefiner.h")
#define ISUBD_TEST_HELPERS_LIBRARY 1
#include "isubd/far/oneShotRefinement.h"
#include "isubd/far/primvarRefiner.h"
#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/far/stencilTable.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/polygonMesh.h"
#include "isubd/stencils/point.h"
#include "isubd/stencils/scheme.h"
#include "isubd/stencils/schemeRegistry.h"

#include <map>
#include <memory>
#endif

namespace isubd {
namespace test {

// ---------------------------------------------------------------------------------------
// Standard library only

#ifdef ISUBD_ASSETS
/// The path of a file in assets/.
inline std::string Asset(const std::string& name) {
    return std::string(ISUBD_ASSETS) + "/" + name;
}
#endif

/// A whole text file ("" if it cannot be read).
inline std::string Slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The number of '\n' in `s`.
inline int CountLines(const std::string& s) {
    int n = 0;
    for (char c : s) {
        n += c == '\n';
    }
    return n;
}

inline bool Contains(const std::string& text, const std::string& needle) {
    return text.find(needle) != std::string::npos;
}

/// The exit code of a process from the status std::system or pclose returns; 128 if it did
/// not exit (e.g. killed by a signal).
inline int ExitCode(int status) {
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

// ---------------------------------------------------------------------------------------
// Exact arithmetic

#ifdef ISUBD_TEST_HELPERS_EXACT
/// The exact fraction num / den, canonical.
inline mask::Rational Q(long num, long den = 1) {
    return mask::MakeRational(num, den);
}

/// x^d for d >= 0, exactly.
inline mask::Rational Power(const mask::Rational& x, int d) {
    mask::Rational p = 1;
    for (int i = 0; i < d; ++i) {
        p *= x;
    }
    return p;
}
#endif

// ---------------------------------------------------------------------------------------
// The refinement library

#ifdef ISUBD_TEST_HELPERS_LIBRARY
using stencils::Point3d;

/// A registered scheme by name, with the same arity in both directions (the other
/// parameters at their defaults).
inline std::unique_ptr<stencils::Scheme> CreateScheme(const std::string& name, int arity = 2) {
    stencils::SchemeOptions o;
    o.name = name;
    o.arity[0] = o.arity[1] = arity;
    return stencils::CreateScheme(o);
}

/// The options of a table of the last level only, factorized, in float and double.
inline far::StencilTableFactory::Options LastLevel(int levels) {
    far::StencilTableFactory::Options o;
    o.maxLevel = levels;
    o.generateIntermediateLevels = false;
    o.generateDoubleTable = true;
    return o;
}

/// Builds tables as the tools do: refuses a request over the memory limit before any work
/// (StencilTableFactory::CheckMemory), refines to options.maxLevel, then builds.
inline far::StencilTableFactory::Result BuildTables(far::Refiner& refiner,
                                                    const far::StencilTableFactory::Options& o) {
    far::StencilTableFactory::CheckMemory(refiner, o);
    refiner.RefineUniform(o.maxLevel);
    return far::StencilTableFactory::Create(refiner, o);
}

/// Refines control points `levels` times through the scheme's rules directly (no tables):
/// the control map first (the split of non-quad input), then level by level.
/// \pre refiner.GetMaxLevel() >= levels.
inline std::vector<Point3d> RefineDirect(const far::Refiner& refiner,
                                         const std::vector<Point3d>& control, int levels) {
    const far::PrimvarRefiner primvar(refiner);
    std::vector<Point3d> points(refiner.GetLevel(0).GetNumVertices());
    primvar.InterpolateControl(control.data(), points.data());
    for (int level = 1; level <= levels; ++level) {
        std::vector<Point3d> next(refiner.GetLevel(level).GetNumVertices());
        primvar.Interpolate(level, points.data(), next.data());
        points.swap(next);
    }
    return points;
}

/// What `isubd refine` writes of a refined level: the emitted points (each vertex once) and
/// the faces over them, and the refiner's warnings.
struct Emitted {
    std::vector<Point3d> points;
    std::vector<int> faces;
    std::vector<std::string> warnings;
};

/// One-shot refinement of an unrefined refiner, then its last level as a mesh emits it.
inline Emitted RefineAndEmit(far::Refiner& refiner, const std::vector<Point3d>& control,
                             int levels) {
    far::OneShotOptions o;
    o.maxLevel = levels;
    std::vector<Point3d> all = far::RefineOneShot(refiner, control, o);
    auto emitted = far::internal::RefinerAccess::TakeLastLevelMesh(refiner);
    Emitted e;
    e.faces = std::move(emitted.faceVertices);
    e.points = emitted.Select(std::move(all));
    return e;
}

/// A table applied to points in double (Far's UpdateValues).
inline std::vector<Point3d> Apply(const far::StencilTableDouble& t,
                                  const std::vector<Point3d>& control) {
    std::vector<Point3d> out(t.GetNumStencils());
    t.UpdateValues(control.data(), out.data());
    return out;
}

/// Stencil s as a map control index -> weight.
inline std::map<int, double> Row(const far::StencilTableDouble& t, int s) {
    std::map<int, double> row;
    for (int k = 0; k < t.GetSizes()[s]; ++k) {
        row[t.GetControlIndices()[t.GetOffsets()[s] + k]] += t.GetWeights()[t.GetOffsets()[s] + k];
    }
    return row;
}

/// Points as floats xyz xyz ..., the layout the evaluators take.
inline std::vector<float> Flatten(const std::vector<Point3d>& p) {
    std::vector<float> out;
    out.reserve(3 * p.size());
    for (const Point3d& q : p) {
        out.insert(out.end(), {float(q[0]), float(q[1]), float(q[2])});
    }
    return out;
}

/// The unit cube, vertex i at (i & 1, (i >> 1) & 1, (i >> 2) & 1): every vertex of
/// valence 3.
inline io::PolygonMesh Cube() {
    io::PolygonMesh m;
    for (int i = 0; i < 8; ++i) {
        m.points.push_back({{double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)}});
    }
    m.topology.numVertices = static_cast<int>(m.points.size());
    m.topology.faceVertices = {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4,
                               2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
    m.topology.faceSizes.assign(6, 4);
    return m;
}
#endif

} // namespace test
} // namespace isubd

#endif // ISUBD_TESTS_TEST_HELPERS_H
