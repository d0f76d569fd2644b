#ifndef ISUBD_TESTS_SCHEME_CHECKS_H
#define ISUBD_TESTS_SCHEME_CHECKS_H

// GoogleTest checks shared by the scheme tests (kobbeltTest, lagrangeFourPointTest): stencil
// tables equal row by row, and refinement independent of face vertex order and mirror.

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

namespace isubd {
namespace test {

/// Two tables with the same stencils, weight by weight within `tolerance`.
inline void ExpectSameRows(const far::StencilTableDouble& a, const far::StencilTableDouble& b,
                           double tolerance, const std::string& what = "") {
    ASSERT_EQ(a.GetNumStencils(), b.GetNumStencils()) << what;
    for (int s = 0; s < a.GetNumStencils(); ++s) {
        std::map<int, double> ra = Row(a, s), rb = Row(b, s);
        for (const auto& e : ra) {
            ASSERT_NEAR(e.second, rb.count(e.first) ? rb[e.first] : 0.0, tolerance)
                << what << " stencil " << s << " control " << e.first;
        }
        for (const auto& e : rb) {
            ASSERT_NEAR(e.second, ra.count(e.first) ? ra[e.first] : 0.0, tolerance)
                << what << " stencil " << s << " control " << e.first;
        }
    }
}

/// The refined points of `levels` levels (through the last level's table) are the same
/// set when every face's vertex list is rotated by its index, and when the mesh is
/// mirrored in x with its faces reversed.
inline void ExpectIndependentOfFaceOrderAndMirror(const stencils::Scheme& scheme,
                                                  const io::PolygonMesh& mesh, int levels,
                                                  const std::string& what) {
    auto refine = [&](const io::PolygonMesh& m) {
        return Apply(
            *BuildTables(*far::Refiner::Create(scheme, m.topology), LastLevel(levels)).tableDouble,
            m.points);
    };
    auto sorted = [](std::vector<Point3d> p) {
        auto key = [](const Point3d& a) {
            return std::make_tuple(std::round(a[0] * 1e8), std::round(a[1] * 1e8),
                                   std::round(a[2] * 1e8));
        };
        std::sort(p.begin(), p.end(),
                  [&](const Point3d& a, const Point3d& b) { return key(a) < key(b); });
        return p;
    };
    const std::vector<Point3d> reference = sorted(refine(mesh));
    io::PolygonMesh rotated = mesh;
    for (int f = 0; f < mesh.GetNumFaces(); ++f) {
        std::rotate(rotated.topology.faceVertices.begin() + 4 * f,
                    rotated.topology.faceVertices.begin() + 4 * f + f % 4,
                    rotated.topology.faceVertices.begin() + 4 * f + 4);
    }
    const std::vector<Point3d> r = sorted(refine(rotated));
    io::PolygonMesh mirrored = mesh;
    for (Point3d& p : mirrored.points) {
        p[0] = -p[0];
    }
    for (int f = 0; f < mesh.GetNumFaces(); ++f) {
        std::reverse(mirrored.topology.faceVertices.begin() + 4 * f,
                     mirrored.topology.faceVertices.begin() + 4 * f + 4);
    }
    std::vector<Point3d> m = refine(mirrored);
    for (Point3d& p : m) {
        p[0] = -p[0];
    }
    m = sorted(m);
    ASSERT_EQ(r.size(), reference.size()) << what;
    ASSERT_EQ(m.size(), reference.size()) << what;
    for (std::size_t i = 0; i < reference.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            ASSERT_NEAR(r[i][c], reference[i][c], 1e-9) << what << " rotated";
            ASSERT_NEAR(m[i][c], reference[i][c], 1e-9) << what << " mirrored";
        }
    }
}

} // namespace test
} // namespace isubd

#endif // ISUBD_TESTS_SCHEME_CHECKS_H
