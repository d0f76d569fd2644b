// Non-manifold input (docs/kobbelt.md section 7) against its own definition: a mesh refined
// cut open along its non-manifold edges, with a corner per fan, equals its pieces refined
// apart with those corners tagged; and faces with collapsed edges equal the polygons
// without the repeats.

#include "isubd/topology/nonManifold.h"
#include "isubd/far/oneShotRefinement.h"
#include "isubd/far/refiner.h"
#include "isubd/io/meshIO.h"
#include "isubd/stencils/kobbelt.h"

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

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
    const PolygonMesh mesh = isubd::io::ReadMesh(Asset("fin.obj"));
    ASSERT_EQ(mesh.topology.GetNumFaces(), 18);
    for (int levels : {1, 3}) {
        ExpectEqualsPieces(mesh, {GridHalf(false), GridHalf(true), Range(12, 18)}, Seam(mesh),
                           levels);
    }
}

TEST(NonManifold, InconsistentOrientationEqualsTheHalvesCutApart) {
    const PolygonMesh mesh = isubd::io::ReadMesh(Asset("flipped-half.obj"));
    for (int levels : {1, 3}) {
        // Its faces: the left 2 x 3 grid, then the right one.
        ExpectEqualsPieces(mesh, {Range(0, 6), Range(6, 12)}, Seam(mesh), levels);
    }
}

TEST(NonManifold, TheFinEdgeGetsItsMidpointAndTheVerticesAreInterpolated) {
    const PolygonMesh mesh = isubd::io::ReadMesh(Asset("fin.obj"));
    const std::vector<int> seam = Seam(mesh);
    const Refined r = RefineOneShot(mesh, 1);
    // 4 x 3 grid and 2 x 3 fin at level 1: 9 x 7 + 7 x 5 vertices, the 7 on the seam once.
    ASSERT_EQ(r.points.size(), 9u * 7 + 7 * 5 - 7);
    for (std::size_t v = 0; v < mesh.points.size(); ++v) {
        for (int i = 0; i < 3; ++i) {
            EXPECT_EQ(r.points[v][i], mesh.points[v][i]) << v; // interpolatory, same index
        }
    }
    // Both ends of a fin edge end every curve through them: its point is the midpoint.
    int midpoints = 0;
    for (int j = 0; j < 3; ++j) {
        const Point3d& a = mesh.points[seam[j]];
        const Point3d& b = mesh.points[seam[j + 1]];
        for (const Point3d& p : r.points) {
            bool same = true;
            for (int i = 0; i < 3; ++i) {
                same = same && std::abs(p[i] - 0.5 * (a[i] + b[i])) < 1e-15;
            }
            midpoints += same;
        }
    }
    EXPECT_EQ(midpoints, 3); // one vertex each, not one per face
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
                              "fans)"},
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
        const auto& twins = refiner->GetLevel(3).GetVertexTwins();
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
