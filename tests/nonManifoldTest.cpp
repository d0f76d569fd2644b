// Non-manifold input (docs/kobbelt.md section 7) against its own definition: a mesh refined
// cut open along its non-manifold edges, with a corner per fan, equals its pieces refined
// apart with those corners tagged; a seam of three or more sheets (an interior non-manifold
// crease) is no corner but the 4-point curve of its own vertices, derived here apart from
// the library, the same from every sheet; and faces with collapsed edges equal the
// polygons without the repeats.

#include "isubd/topology/nonManifold.h"
#include "isubd/far/oneShotRefinement.h"
#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/io/meshIO.h"
#include "isubd/stencils/kobbelt.h"

#include "testHelpers.h"

#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

using isubd::far::internal::RefinerAccess;

using isubd::far::Refiner;
using isubd::io::PolygonMesh;
using isubd::stencils::Kobbelt;
using isubd::stencils::Point3d;
using isubd::test::Apply;
using isubd::test::Asset;
using isubd::test::BuildTables;
using isubd::test::LastLevel;
using isubd::test::RefineDirect;
using isubd::topology::MeshTopology;

namespace {

using Refined = isubd::test::Emitted;

Refined RefineOneShot(const PolygonMesh& mesh, int levels) {
    std::vector<std::string> warnings;
    auto refiner = Refiner::Create(Kobbelt(), mesh.topology, &warnings);
    Refined r = isubd::test::RefineAndEmit(*refiner, mesh.points, levels);
    r.warnings = std::move(warnings);
    return r;
}

// The faces `faces` of a mesh as a mesh of their own (vertices renumbered in order of
// use), with a corner of infinite sharpness on each of `corners` that it uses.
PolygonMesh Piece(const PolygonMesh& mesh, const std::vector<int>& faces,
                  const std::vector<int>& corners) {
    std::vector<int> offsets(mesh.topology.GetNumFaces() + 1, 0);
    for (int f = 0; f < mesh.topology.GetNumFaces(); ++f) {
        offsets[f + 1] = offsets[f] + mesh.topology.faceSizes[f];
    }
    PolygonMesh piece;
    std::map<int, int> local;
    for (int f : faces) {
        piece.topology.faceSizes.push_back(mesh.topology.faceSizes[f]);
        for (int i = offsets[f]; i < offsets[f + 1]; ++i) {
            const int v = mesh.topology.faceVertices[i];
            auto inserted = local.emplace(v, static_cast<int>(piece.points.size()));
            if (inserted.second) {
                piece.points.push_back(mesh.points[v]);
            }
            piece.topology.faceVertices.push_back(inserted.first->second);
        }
    }
    piece.topology.numVertices = static_cast<int>(piece.points.size());
    for (int c : corners) {
        if (local.count(c)) {
            piece.topology.tags.corners.push_back({local[c], 10.0, 0});
        }
    }
    return piece;
}

// Every child face of face f of `mesh` (after `levels` binary levels: 4^levels faces in a
// row) has the corner positions of the same child of f in the piece that holds f.
void ExpectEqualsPieces(const PolygonMesh& mesh, const std::vector<std::vector<int>>& pieces,
                        const std::vector<int>& corners, int levels) {
    const Refined whole = RefineOneShot(mesh, levels);
    const int children = 1 << (2 * levels);
    int covered = 0;
    for (const std::vector<int>& faces : pieces) {
        const Refined part = RefineOneShot(Piece(mesh, faces, corners), levels);
        for (std::size_t local = 0; local < faces.size(); ++local) {
            for (int c = 0; c < children; ++c) {
                for (int k = 0; k < 4; ++k) {
                    const Point3d& a =
                        whole.points[whole.faces[4 * (faces[local] * children + c) + k]];
                    const Point3d& b = part.points[part.faces[4 * (local * children + c) + k]];
                    for (int i = 0; i < 3; ++i) {
                        ASSERT_NEAR(a[i], b[i], 1e-12)
                            << "face " << faces[local] << ", child " << c << ", corner " << k;
                    }
                }
            }
            ++covered;
        }
    }
    EXPECT_EQ(covered, mesh.topology.GetNumFaces());
}

std::vector<int> Range(int begin, int end) {
    std::vector<int> r;
    for (int i = begin; i < end; ++i) {
        r.push_back(i);
    }
    return r;
}

// The vertex at a position (the assets are written with exact small coordinates there).
int VertexAt(const PolygonMesh& mesh, double x, double y) {
    for (std::size_t v = 0; v < mesh.points.size(); ++v) {
        if (mesh.points[v][0] == x && mesh.points[v][1] == y) {
            return static_cast<int>(v);
        }
    }
    throw std::logic_error("no vertex there");
}

// Faces of a 4 x 3 grid asset (faces 0..11, row by row) with x < 2 or x >= 2.
std::vector<int> GridHalf(bool right) {
    std::vector<int> faces;
    for (int f = 0; f < 12; ++f) {
        if ((f % 4 >= 2) == right) {
            faces.push_back(f);
        }
    }
    return faces;
}

// The vertices on the line x = 2 of the grid assets (lowest z where a fin stands).
std::vector<int> Seam(const PolygonMesh& mesh) {
    std::vector<int> seam;
    for (int j = 0; j <= 3; ++j) {
        seam.push_back(VertexAt(mesh, 2.0, j));
    }
    return seam;
}

// ---- Seams: the vertices of edges with three or more faces, against the 4-point curve.

Point3d Combine(double a, const Point3d& p, double b, const Point3d& q) {
    return {{a * p[0] + b * q[0], a * p[1] + b * q[1], a * p[2] + b * q[2]}};
}

// `levels` steps of the binary 4-point rule (docs/kobbelt.md, notation: weights a1, a0, a0,
// a1 with a0 = (8 + omega)/16, a1 = -omega/16) on a polygon, closed or open; an open one
// ends at corners, the point beyond an end f_-1 = 2 f_0 - f_1 (section 3). Written here
// from the rule alone, to check the library against.
std::vector<Point3d> FourPointCurve(std::vector<Point3d> p, bool closed, int levels,
                                    double omega = 1.0) {
    const double a0 = (8 + omega) / 16, a1 = -omega / 16;
    for (int level = 0; level < levels; ++level) {
        const int n = static_cast<int>(p.size());
        auto at = [&](int i) {
            if (closed) {
                return p[(i % n + n) % n];
            }
            if (i < 0) {
                return Combine(2, p[0], -1, p[1]);
            }
            if (i >= n) {
                return Combine(2, p[n - 1], -1, p[n - 2]);
            }
            return p[i];
        };
        std::vector<Point3d> q;
        for (int i = 0; i < (closed ? n : n - 1); ++i) {
            q.push_back(p[i]);
            const Point3d inner = Combine(1, at(i), 1, at(i + 1));
            const Point3d outer = Combine(1, at(i - 1), 1, at(i + 2));
            q.push_back(Combine(a0, inner, a1, outer));
        }
        if (!closed) {
            q.push_back(p[n - 1]);
        }
        p = std::move(q);
    }
    return p;
}

// The same polygon refined by midpoints: the seam of the corner rule (a polyline).
std::vector<Point3d> Polyline(std::vector<Point3d> p, int levels) {
    for (int level = 0; level < levels; ++level) {
        std::vector<Point3d> q;
        for (std::size_t i = 0; i + 1 < p.size(); ++i) {
            q.push_back(p[i]);
            q.push_back(Combine(0.5, p[i], 0.5, p[i + 1]));
        }
        q.push_back(p.back());
        p = std::move(q);
    }
    return p;
}

// A number for the test report (RecordProperty).
std::string Format(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", x);
    return text;
}

double Distance(const Point3d& a, const Point3d& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
}

// The emitted vertices on an edge of three or more faces (a seam, whose vertices a mesh
// that keeps its sheets joined emits once).
std::vector<int> SeamVertices(const Refined& r) {
    std::map<std::array<int, 2>, int> faces;
    for (std::size_t f = 0; f < r.faces.size() / 4; ++f) {
        for (int k = 0; k < 4; ++k) {
            const int a = r.faces[4 * f + k], b = r.faces[4 * f + (k + 1) % 4];
            ++faces[{std::min(a, b), std::max(a, b)}];
        }
    }
    std::vector<int> seam;
    for (const auto& e : faces) {
        if (e.second >= 3) {
            seam.push_back(e.first[0]);
            seam.push_back(e.first[1]);
        }
    }
    std::sort(seam.begin(), seam.end());
    seam.erase(std::unique(seam.begin(), seam.end()), seam.end());
    return seam;
}

// Checks that the seam vertices of `r` are exactly the points of `curves`: each point has
// one emitted vertex within 1e-9 (not one per sheet), on the seam, and the seam has no
// others. Returns the largest distance between a point and its vertex.
double SeamDeviation(const Refined& r, const std::vector<std::vector<Point3d>>& curves) {
    const std::vector<int> seam = SeamVertices(r);
    std::vector<int> matched;
    double deviation = 0;
    for (const std::vector<Point3d>& curve : curves) {
        for (const Point3d& p : curve) {
            int count = 0, nearest = -1;
            for (std::size_t v = 0; v < r.points.size(); ++v) {
                const double d = Distance(p, r.points[v]);
                if (d < 1e-9) {
                    ++count;
                    nearest = static_cast<int>(v);
                    deviation = std::max(deviation, d);
                }
            }
            EXPECT_EQ(count, 1) << "curve point (" << p[0] << ", " << p[1] << ", " << p[2] << ")";
            if (nearest >= 0) {
                EXPECT_TRUE(std::binary_search(seam.begin(), seam.end(), nearest)) << nearest;
                matched.push_back(nearest);
            }
        }
    }
    std::sort(matched.begin(), matched.end());
    matched.erase(std::unique(matched.begin(), matched.end()), matched.end());
    EXPECT_EQ(matched, seam) << "seam vertices that are no curve point";
    return deviation;
}

// The positions of vertices.
std::vector<Point3d> At(const PolygonMesh& mesh, const std::vector<int>& vertices) {
    std::vector<Point3d> p;
    p.reserve(vertices.size());
    for (int v : vertices) {
        p.push_back(mesh.points[v]);
    }
    return p;
}

// Every copy of a vertex has its original's position after `levels` levels of direct
// refinement, to rounding (the fans compute the seam from the same points, but a copy of
// an edge may run the other way, which sums the same terms in another order).
void ExpectTwinsCoincide(const PolygonMesh& mesh, int levels, const std::string& name) {
    auto refiner = Refiner::Create(Kobbelt(), mesh.topology);
    refiner->RefineUniform(levels);
    const std::vector<Point3d> direct = RefineDirect(*refiner, mesh.points, levels);
    const auto& twins = RefinerAccess::GetLevel(*refiner, levels).GetVertexTwins();
    ASSERT_FALSE(twins.empty());
    double largest = 0;
    for (const auto& t : twins) {
        largest = std::max(largest, Distance(direct[t[0]], direct[t[1]]));
    }
    EXPECT_LT(largest, 1e-14);
    ::testing::Test::RecordProperty("twins_apart_" + name, Format(largest));
}

// Builds meshes: vertices and quads, face indices in order of addition.
struct MeshBuilder {
    PolygonMesh mesh;

    int Vertex(double x, double y, double z) {
        mesh.points.push_back({{x, y, z}});
        return mesh.topology.numVertices++;
    }
    int Quad(int a, int b, int c, int d) {
        mesh.topology.faceSizes.push_back(4);
        mesh.topology.faceVertices.insert(mesh.topology.faceVertices.end(), {a, b, c, d});
        return mesh.topology.GetNumFaces() - 1;
    }
    // An (nx x ny) grid over [0, nx] x [0, ny] with a gentle height; its vertex (i, j).
    std::vector<std::vector<int>> Grid(int nx, int ny, std::vector<int>* faces) {
        std::vector<std::vector<int>> v(nx + 1, std::vector<int>(ny + 1));
        for (int j = 0; j <= ny; ++j) {
            for (int i = 0; i <= nx; ++i) {
                v[i][j] = Vertex(i, j, 0.3 * std::sin(1.1 * i + 0.7 * j) + 0.05 * j * j);
            }
        }
        for (int j = 0; j < ny; ++j) {
            for (int i = 0; i < nx; ++i) {
                faces->push_back(Quad(v[i][j], v[i + 1][j], v[i + 1][j + 1], v[i][j + 1]));
            }
        }
        return v;
    }
    // A sheet of `rows` rows of quads standing on a chain of vertices (a fin), its own
    // vertices leaning in x and curving along the chain.
    void Fin(const std::vector<int>& chain, int rows, std::vector<int>* faces) {
        std::vector<int> below = chain;
        for (int r = 1; r <= rows; ++r) {
            std::vector<int> above;
            for (std::size_t k = 0; k < chain.size(); ++k) {
                const Point3d& p = mesh.points[chain[k]];
                above.push_back(
                    Vertex(p[0] + 0.15 * r * r, p[1] + 0.1 * r * std::sin(1.0 * k), p[2] + r));
            }
            for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
                faces->push_back(Quad(below[k], below[k + 1], above[k + 1], above[k]));
            }
            below = above;
        }
    }
};

// An open tube of two rows of quads around a wavy closed seam of n vertices, and a
// flange of two rows standing out from the seam: three sheets on every seam edge, the
// seam closed, each vertex of it on an interior non-manifold crease. pieces: the tube's
// lower and upper rows, the flange; seam: its vertices in order.
PolygonMesh TubeWithFlange(int n, std::vector<std::vector<int>>* pieces, std::vector<int>* seam) {
    MeshBuilder b;
    constexpr double kPi = 3.14159265358979323846;
    std::vector<std::vector<int>> ring(5);
    // Rings: bottom, seam, top of the tube; then the flange's two rings.
    const double lift[5] = {-1, 0, 1, 0.1, 0.3}, out[5] = {0, 0, 0, 0.6, 1.3};
    for (int r = 0; r < 5; ++r) {
        for (int i = 0; i < n; ++i) {
            const double t = 2 * kPi * i / n;
            const double radius = 1 + 0.25 * std::cos(3 * t) + out[r] + (r == 0 ? 0.1 : 0.0);
            ring[r].push_back(b.Vertex(radius * std::cos(t), radius * std::sin(t),
                                       0.3 * std::sin(2 * t) + lift[r]));
        }
    }
    pieces->assign(3, {});
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        (*pieces)[0].push_back(b.Quad(ring[0][i], ring[0][j], ring[1][j], ring[1][i]));
    }
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        (*pieces)[1].push_back(b.Quad(ring[1][i], ring[1][j], ring[2][j], ring[2][i]));
    }
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        (*pieces)[2].push_back(b.Quad(ring[1][i], ring[1][j], ring[3][j], ring[3][i]));
        (*pieces)[2].push_back(b.Quad(ring[3][i], ring[3][j], ring[4][j], ring[4][i]));
    }
    *seam = ring[1];
    return b.mesh;
}

} // namespace

TEST(NonManifold, PinchedVertexEqualsTheTwoClosedMeshesWithACorner) {
    const PolygonMesh mesh = isubd::io::ReadMesh(Asset("pinched-cubes.obj"));
    ASSERT_EQ(mesh.topology.GetNumFaces(), 12);
    for (int levels : {1, 3}) {
        ExpectEqualsPieces(mesh, {Range(0, 6), Range(6, 12)}, {7}, levels);
    }
}

TEST(NonManifold, BowtieEqualsTheTwoOpenPatchesWithACorner) {
    const PolygonMesh mesh = isubd::io::ReadMesh(Asset("bowtie.obj"));
    for (int levels : {1, 3}) {
        ExpectEqualsPieces(mesh, {Range(0, 9), Range(9, 18)}, {VertexAt(mesh, 0, 0)}, levels);
    }
}

TEST(NonManifold, FinEqualsThreeSheetsCutApartAlongIt) {
    // The foot of the fin is an interior non-manifold crease: only its ends, on the
    // boundary, are corners; each sheet sees the foot as a boundary curve.
    const PolygonMesh mesh = isubd::io::ReadMesh(Asset("fin.obj"));
    ASSERT_EQ(mesh.topology.GetNumFaces(), 18);
    const std::vector<int> seam = Seam(mesh);
    for (int levels : {1, 3}) {
        ExpectEqualsPieces(mesh, {GridHalf(false), GridHalf(true), Range(12, 18)},
                           {seam.front(), seam.back()}, levels);
    }
}

TEST(NonManifold, InconsistentOrientationEqualsTheHalvesCutApart) {
    const PolygonMesh mesh = isubd::io::ReadMesh(Asset("flipped-half.obj"));
    for (int levels : {1, 3}) {
        // Its faces: the left 2 x 3 grid, then the right one.
        ExpectEqualsPieces(mesh, {Range(0, 6), Range(6, 12)}, Seam(mesh), levels);
    }
}

TEST(NonManifold, TheFinFootIsTheFourPointCurveOfItsVertices) {
    const PolygonMesh mesh = isubd::io::ReadMesh(Asset("fin.obj"));
    const std::vector<int> seam = Seam(mesh);
    {
        const Refined r = RefineOneShot(mesh, 1);
        // 4 x 3 grid and 2 x 3 fin at level 1: 9 x 7 + 7 x 5 vertices, the 7 on the seam once.
        ASSERT_EQ(r.points.size(), 9u * 7 + 7 * 5 - 7);
        for (std::size_t v = 0; v < mesh.points.size(); ++v) {
            for (int i = 0; i < 3; ++i) {
                EXPECT_EQ(r.points[v][i], mesh.points[v][i]) << v; // interpolatory, same index
            }
        }
    }
    // The foot's vertices in the limit: the open 4-point curve through its four vertices,
    // whose ends (on the boundary) are corners; not the polyline of the corner rule.
    for (int levels : {1, 2, 3}) {
        const Refined r = RefineOneShot(mesh, levels);
        const std::vector<Point3d> curve = FourPointCurve(At(mesh, seam), false, levels);
        ASSERT_EQ(curve.size(), 3u * (1u << levels) + 1);
        const double deviation = SeamDeviation(r, {curve});
        EXPECT_LT(deviation, 1e-12) << levels;
        double fromPolyline = 0;
        const std::vector<Point3d> polyline = Polyline(At(mesh, seam), levels);
        for (std::size_t i = 0; i < curve.size(); ++i) {
            fromPolyline = std::max(fromPolyline, Distance(curve[i], polyline[i]));
        }
        EXPECT_GT(fromPolyline, 1e-4) << "the check would not tell the two apart";
        RecordProperty("seam_from_curve_level_" + std::to_string(levels), Format(deviation));
        RecordProperty("polyline_from_curve_level_" + std::to_string(levels), Format(fromPolyline));
    }
    ExpectTwinsCoincide(mesh, 3, "fin");
}

TEST(NonManifold, AClosedSeamOfThreeSheetsIsTheClosedFourPointCurve) {
    std::vector<std::vector<int>> pieces;
    std::vector<int> seam;
    const PolygonMesh mesh = TubeWithFlange(8, &pieces, &seam);
    {
        std::vector<std::string> warnings;
        auto refiner = Refiner::Create(Kobbelt(), mesh.topology, &warnings);
        ASSERT_EQ(warnings.size(), 1u);
        EXPECT_NE(warnings[0].find("8 of those vertices are on interior non-manifold creases"),
                  std::string::npos)
            << warnings[0];
        const auto& level0 = RefinerAccess::GetLevel(*refiner, 0);
        for (int v = 0; v < level0.GetNumVertices(); ++v) {
            EXPECT_FALSE(level0.IsVertexCorner(v)) << v;
        }
    }
    // No corner anywhere: the sheets refined apart, each with the seam as its boundary.
    for (int levels : {1, 3}) {
        ExpectEqualsPieces(mesh, pieces, {}, levels);
    }
    for (int levels : {1, 2, 3}) {
        const Refined r = RefineOneShot(mesh, levels);
        const std::vector<Point3d> curve = FourPointCurve(At(mesh, seam), true, levels);
        const double deviation = SeamDeviation(r, {curve});
        EXPECT_LT(deviation, 1e-12) << levels;
        RecordProperty("seam_from_curve_level_" + std::to_string(levels), Format(deviation));
    }
    ExpectTwinsCoincide(mesh, 3, "tube");
}

TEST(NonManifold, APinchOnTheSeamEndsItThere) {
    // The tube with its flange and a closed cube touching the seam at its vertex 0: a
    // fourth fan there, closed, so that vertex is a corner, and the seam an open curve
    // from it round to it.
    std::vector<std::vector<int>> pieces;
    std::vector<int> seam;
    PolygonMesh mesh = TubeWithFlange(8, &pieces, &seam);
    ASSERT_FALSE(seam.empty());
    // cppcheck-suppress containerOutOfBounds ; it does not see TubeWithFlange fill seam
    const int pinchVertex = seam.front();
    PolygonMesh cube = isubd::test::Cube();
    const Point3d pinch = mesh.points[pinchVertex]; // a copy: mesh.points grows below
    std::vector<int> index(8);
    for (int i = 0; i < 8; ++i) {
        // Cube vertex 0 on the pinch, the cube standing outwards (+x) from it.
        if (i == 0) {
            index[i] = pinchVertex;
            continue;
        }
        index[i] = mesh.topology.numVertices++;
        mesh.points.push_back(Combine(1, pinch, 0.5, cube.points[i]));
    }
    pieces.emplace_back();
    for (int f = 0; f < 6; ++f) {
        pieces.back().push_back(mesh.topology.GetNumFaces());
        mesh.topology.faceSizes.push_back(4);
        for (int k = 0; k < 4; ++k) {
            mesh.topology.faceVertices.push_back(index[cube.topology.faceVertices[4 * f + k]]);
        }
    }
    for (int levels : {1, 3}) {
        ExpectEqualsPieces(mesh, pieces, {pinchVertex}, levels);
    }
    std::vector<int> open = seam;
    open.push_back(pinchVertex);
    for (int levels : {1, 2, 3}) {
        const Refined r = RefineOneShot(mesh, levels);
        EXPECT_LT(SeamDeviation(r, {FourPointCurve(At(mesh, open), false, levels)}), 1e-12);
    }
    ExpectTwinsCoincide(mesh, 3, "pinch");
}

TEST(NonManifold, AThirdNonManifoldEdgeEndsTheSeams) {
    // Two fins on a 4 x 3 grid: one along x = 2, one along y = 1 from x = 2 to 4. Vertex
    // (2, 1) has three non-manifold edges: a corner, where three seams end; (2, 2) and
    // (3, 1) are on interior non-manifold creases.
    MeshBuilder b;
    std::vector<int> plane, finA, finB;
    const auto v = b.Grid(4, 3, &plane);
    b.Fin({v[2][0], v[2][1], v[2][2], v[2][3]}, 2, &finA);
    b.Fin({v[2][1], v[3][1], v[4][1]}, 1, &finB);
    // The plane in three pieces: x <= 2, and x >= 2 below and above y = 1.
    std::vector<std::vector<int>> pieces(3);
    for (int f : plane) {
        const int i = f % 4, j = f / 4;
        pieces[i < 2 ? 0 : j < 1 ? 1 : 2].push_back(f);
    }
    pieces.push_back(finA);
    pieces.push_back(finB);
    const PolygonMesh& mesh = b.mesh;
    for (int levels : {1, 3}) {
        ExpectEqualsPieces(mesh, pieces, {v[2][1]}, levels);
    }
    for (int levels : {1, 2, 3}) {
        const Refined r = RefineOneShot(mesh, levels);
        EXPECT_LT(SeamDeviation(
                      r, {FourPointCurve(At(mesh, {v[2][0], v[2][1]}), false, levels),
                          FourPointCurve(At(mesh, {v[2][1], v[2][2], v[2][3]}), false, levels),
                          FourPointCurve(At(mesh, {v[2][1], v[3][1], v[4][1]}), false, levels)}),
                  1e-12);
    }
    ExpectTwinsCoincide(mesh, 3, "two_fins");
}

TEST(NonManifold, TheSeamVerticesAreThoseOpenSubdivLeavesUnsharpened) {
    // OpenSubdiv's own test (far/topologyRefinerFactory.cpp) on the meshes above and the
    // assets: a non-manifold vertex it does not make infinitely sharp is exactly one that is
    // no corner here. (They differ by design at a pinch on a seam, where OpenSubdiv 3.5
    // reads the counts alone, and at the seam vertices of the next test.)
    std::vector<PolygonMesh> meshes;
    for (const char* asset : {"fin.obj", "flipped-half.obj", "pinched-cubes.obj", "bowtie.obj"}) {
        meshes.push_back(isubd::io::ReadMesh(Asset(asset)));
    }
    std::vector<std::vector<int>> pieces;
    std::vector<int> seam;
    meshes.push_back(TubeWithFlange(8, &pieces, &seam));
    MeshBuilder b;
    std::vector<int> faces;
    const auto v = b.Grid(4, 3, &faces);
    b.Fin({v[2][0], v[2][1], v[2][2], v[2][3]}, 2, &faces);
    b.Fin({v[2][1], v[3][1], v[4][1]}, 1, &faces);
    meshes.push_back(b.mesh);
    using OpenSubdiv::Far::TopologyDescriptor;
    using Factory = OpenSubdiv::Far::TopologyRefinerFactory<TopologyDescriptor>;
    int creases = 0;
    for (const PolygonMesh& mesh : meshes) {
        TopologyDescriptor d;
        d.numVertices = mesh.topology.numVertices;
        d.numFaces = mesh.topology.GetNumFaces();
        d.numVertsPerFace = mesh.topology.faceSizes.data();
        d.vertIndicesPerFace = mesh.topology.faceVertices.data();
        std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> osd(Factory::Create(
            d, Factory::Options(OpenSubdiv::Sdc::SCHEME_CATMARK, OpenSubdiv::Sdc::Options())));
        ASSERT_TRUE(osd);
        const OpenSubdiv::Far::TopologyLevel& base = osd->GetLevel(0);
        auto refiner = Refiner::Create(Kobbelt(), mesh.topology);
        const auto& level0 = RefinerAccess::GetLevel(*refiner, 0);
        for (int u = 0; u < mesh.topology.numVertices; ++u) {
            if (!base.IsVertexNonManifold(u)) {
                continue;
            }
            const bool sharpened = base.GetVertexSharpness(u) >= 10.0f;
            EXPECT_EQ(level0.IsVertexCorner(u), sharpened) << "vertex " << u;
            creases += !sharpened;
        }
    }
    EXPECT_EQ(creases, 2 + 8 + 2); // fin.obj's, the tube's and the two fins'
}

TEST(NonManifold, AFanOfOneFaceOrASharpEdgeAtASeamVertexEndsTheSeamInEveryFan) {
    // An L-shaped fin foot: at its bend one fan of the grid is a single face, whose copy of
    // the vertex ends every curve (a boundary vertex with one face); so the bend is a corner
    // of every fan, and the two legs are curves of their own.
    {
        MeshBuilder b;
        std::vector<int> plane, fin;
        const auto v = b.Grid(4, 3, &plane);
        b.Fin({v[2][0], v[2][1], v[2][2], v[3][2], v[4][2]}, 1, &fin);
        for (int levels : {1, 3}) {
            const Refined r = RefineOneShot(b.mesh, levels);
            EXPECT_LT(
                SeamDeviation(
                    r, {FourPointCurve(At(b.mesh, {v[2][0], v[2][1], v[2][2]}), false, levels),
                        FourPointCurve(At(b.mesh, {v[2][2], v[3][2], v[4][2]}), false, levels)}),
                1e-12);
        }
        ExpectTwinsCoincide(b.mesh, 3, "l_fin");
    }
    // fin.obj with an infinitely sharp crease across the foot at (2, 1): a junction in the
    // fans that hold it, so a corner of all; and with a semi-sharp corner tag (1.5) at
    // (2, 2), which its copies share: the fans agree at every level.
    PolygonMesh mesh = isubd::io::ReadMesh(Asset("fin.obj"));
    const std::vector<int> seam = Seam(mesh);
    mesh.topology.tags.creases.push_back({VertexAt(mesh, 1, 1), seam[1], 10.0, 0});
    for (int levels : {1, 3}) {
        const Refined r = RefineOneShot(mesh, levels);
        EXPECT_LT(SeamDeviation(
                      r, {FourPointCurve(At(mesh, {seam[0], seam[1]}), false, levels),
                          FourPointCurve(At(mesh, {seam[1], seam[2], seam[3]}), false, levels)}),
                  1e-12);
    }
    ExpectTwinsCoincide(mesh, 3, "crossing_crease");
    mesh.topology.tags.creases.clear();
    mesh.topology.tags.corners.push_back({seam[2], 1.5, 0});
    ExpectTwinsCoincide(mesh, 3, "semi_sharp_corner");
}

TEST(NonManifold, ANonQuadFinIsSplitFirstThenItsFootIsACrease) {
    // fin.obj with its corner face 0 (away from the fin) as two triangles: every face is
    // split first (stencils/polygonSplit), by rules that see the foot as an interior
    // non-manifold crease too; the split mesh is cut again, and its foot is a crease there:
    // the seam is the 4-point curve of its vertices from the split on.
    PolygonMesh mesh = isubd::io::ReadMesh(Asset("fin.obj"));
    std::vector<int>& fv = mesh.topology.faceVertices;
    const std::vector<int> quad(fv.begin(), fv.begin() + 4);
    fv.erase(fv.begin(), fv.begin() + 4);
    fv.insert(fv.begin(), {quad[0], quad[1], quad[2], quad[0], quad[2], quad[3]});
    mesh.topology.faceSizes.erase(mesh.topology.faceSizes.begin());
    mesh.topology.faceSizes.insert(mesh.topology.faceSizes.begin(), {3, 3});
    auto refiner = Refiner::Create(Kobbelt(), mesh.topology);
    ASSERT_EQ(refiner->GetNumSplitLevels(), 1);
    const std::vector<int> seam = Seam(mesh);
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(RefinerAccess::GetLevel(*refiner, 0).IsVertexCorner(seam[k]), k == 0 || k == 3)
            << k;
    }
    ExpectTwinsCoincide(mesh, 3, "split_fin");
    for (int levels : {1, 3}) {
        const Refined r = RefineOneShot(mesh, levels);
        // The split is a level of its own: levels + 1 steps of the curve.
        EXPECT_LT(SeamDeviation(r, {FourPointCurve(At(mesh, seam), false, levels + 1)}), 1e-12)
            << levels;
    }
}

TEST(NonManifold, WarnsOnceWithCountsAndTheFirstOfEachNamed) {
    struct Expected {
        const char* asset;
        const char* text;
    };
    for (const Expected& e :
         {Expected{"pinched-cubes.obj", "0 edge(s) and 1 vertex(es) with more than one fan "
                                        "(the first: vertex 7, 2 fans)"},
          Expected{"fin.obj", "3 edge(s) (the first: edge (2, 7), faces 1, 2 and 12 share it) "
                              "and 4 vertex(es) with more than one fan (the first: vertex 2, 3 "
                              "fans); 2 of those vertices are on interior non-manifold creases"},
          Expected{"flipped-half.obj", "3 edge(s) (the first: edge (2, 5), faces 1 and 6 "
                                       "traverse it the same way) and 4 vertex(es)"}}) {
        std::vector<std::string> warnings;
        Refiner::Create(Kobbelt(), isubd::io::ReadMesh(Asset(e.asset)).topology, &warnings);
        ASSERT_EQ(warnings.size(), 1u) << e.asset;
        EXPECT_NE(warnings[0].find(e.text), std::string::npos) << warnings[0];
    }
}

TEST(NonManifold, TablesEqualDirectRefinementAndTwinsAgree) {
    for (const char* asset : {"pinched-cubes.obj", "bowtie.obj", "fin.obj", "flipped-half.obj"}) {
        const PolygonMesh mesh = isubd::io::ReadMesh(Asset(asset));
        auto refiner = Refiner::Create(Kobbelt(), mesh.topology);
        const auto tables = BuildTables(*refiner, LastLevel(3));
        const std::vector<Point3d> direct = RefineDirect(*refiner, mesh.points, 3);
        const std::vector<Point3d> table = Apply(*tables.tableDouble, mesh.points);
        ASSERT_EQ(table.size(), direct.size());
        for (std::size_t v = 0; v < direct.size(); ++v) {
            for (int i = 0; i < 3; ++i) {
                ASSERT_NEAR(table[v][i], direct[v][i], 1e-12) << asset << " vertex " << v;
            }
        }
        // A copy and its original are one vertex of the mesh: the rules must agree.
        const auto& twins = RefinerAccess::GetLevel(*refiner, 3).GetVertexTwins();
        ASSERT_FALSE(twins.empty());
        for (const auto& t : twins) {
            for (int i = 0; i < 3; ++i) {
                ASSERT_NEAR(direct[t[0]][i], direct[t[1]][i], 1e-12) << asset << " twin " << t[0];
            }
        }
    }
}

TEST(NonManifold, CollapsedEdgesAreTheFacesWithoutTheRepeat) {
    // A fan of four quads around vertex 0 with one quad collapsed to a triangle (its last
    // vertex repeated, as OpenSubdiv's quad-pole shapes write it), against the same mesh
    // with that face written as a triangle.
    PolygonMesh mesh;
    mesh.points = {{{0, 0, 0}},  {{1, 0, 0.2}},   {{1, 1, 0}},  {{0, 1, -0.1}}, {{-1, 1, 0}},
                   {{-1, 0, 0}}, {{-1, -1, 0.3}}, {{0, -1, 0}}, {{1, -1, 0}}};
    mesh.topology.numVertices = 9;
    mesh.topology.faceSizes = {4, 4, 4, 4};
    mesh.topology.faceVertices = {0, 1, 2, 3, 0, 3, 4, 4, 0, 5, 6, 7, 0, 7, 8, 1};
    PolygonMesh triangle = mesh;
    triangle.topology.faceSizes = {4, 3, 4, 4};
    triangle.topology.faceVertices = {0, 1, 2, 3, 0, 3, 4, 0, 5, 6, 7, 0, 7, 8, 1};
    const Refined a = RefineOneShot(mesh, 2), b = RefineOneShot(triangle, 2);
    ASSERT_FALSE(a.warnings.empty());
    EXPECT_NE(a.warnings[0].find("1 face(s) with a collapsed edge"), std::string::npos);
    ASSERT_EQ(a.points.size(), b.points.size());
    EXPECT_EQ(a.faces, b.faces);
    for (std::size_t v = 0; v < a.points.size(); ++v) {
        for (int i = 0; i < 3; ++i) {
            EXPECT_EQ(a.points[v][i], b.points[v][i]);
        }
    }
}

TEST(NonManifold, SpikesAndFacesWithoutAreaAreLeftOutAndFigureEightsRefused) {
    MeshTopology mesh;
    mesh.numVertices = 6;
    // A quad, a spike 1-0-1-3 (edge walked there and back, no area), and a quad.
    mesh.faceSizes = {4, 4, 4};
    mesh.faceVertices = {0, 1, 2, 3, 1, 0, 1, 3, 1, 4, 5, 2};
    mesh.holes = {2};
    std::vector<std::string> warnings = isubd::topology::CollapseRepeatedVertices(mesh);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("1 face(s) with fewer than 3 distinct vertices (the first: face "
                               "1) are left out"),
              std::string::npos)
        << warnings[0];
    EXPECT_EQ(mesh.faceSizes, (std::vector<int>{4, 4}));
    EXPECT_EQ(mesh.faceVertices, (std::vector<int>{0, 1, 2, 3, 1, 4, 5, 2}));
    EXPECT_EQ(mesh.holes, (std::vector<int>{1})); // the hole follows its face
    // A vertex repeated with area on both sides stays an error, naming the face.
    MeshTopology eight;
    eight.numVertices = 7;
    eight.faceSizes = {7};
    eight.faceVertices = {0, 1, 2, 3, 1, 4, 5};
    EXPECT_TRUE(isubd::topology::CollapseRepeatedVertices(eight).empty());
    try {
        Refiner::Create(Kobbelt(), eight);
        FAIL() << "a figure eight was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("face 0 repeats vertex 1"), std::string::npos)
            << e.what();
    }
}

TEST(NonManifold, NonQuadNonManifoldInputIsSplitThenCutAndNamedOnTheInput) {
    // Three triangles on one edge (0, 1): split into quads, then cut; the warning names the
    // input's edge and faces, not the split's.
    PolygonMesh mesh;
    mesh.points = {{{0, 0, 0}}, {{1, 0, 0}}, {{0.5, 1, 0}}, {{0.5, 0, 1}}, {{0.5, -1, 0.2}}};
    mesh.topology.numVertices = 5;
    mesh.topology.faceSizes = {3, 3, 3};
    mesh.topology.faceVertices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    const Refined r = RefineOneShot(mesh, 2);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("edge (0, 1), faces 0, 1 and 2 share it"), std::string::npos)
        << r.warnings[0];
    // Three triangles apart: 3 x (split: 7 vertices, 9 edges, 3 quads; level 1: 19, 30, 12;
    // level 2: 19 + 30 + 12 = 61 vertices), the 2 * 4 + 1 = 9 on the shared edge once.
    EXPECT_EQ(r.points.size(), 3u * 61 - 2 * 9);
    for (int v = 0; v < 5; ++v) {
        for (int i = 0; i < 3; ++i) {
            EXPECT_EQ(r.points[v][i], mesh.points[v][i]);
        }
    }
}
