// Face-varying channels (texture coordinates): refined by the same scheme on their own
// topology, whose seams are boundaries (far::Refiner::CreateFaceVarying), against what that
// means without the code: a channel without seams is the vertices' refinement of the same
// data, a one-face island is bilinear, and the linear modes give midpoints.

#include "isubd/far/oneShotRefinement.h"
#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/io/meshIO.h"
#include "isubd/stencils/kobbelt.h"

#include "testHelpers.h"

#include <opensubdiv/far/topologyDescriptor.h>

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using isubd::far::internal::RefinerAccess;

using isubd::far::Refiner;
using isubd::io::PolygonMesh;
using isubd::stencils::Kobbelt;
using isubd::stencils::Point3d;
using isubd::test::Asset;
using isubd::test::Cube;
using isubd::topology::FVarChannel;
using isubd::topology::FVarLinear;

namespace {

using Refined = isubd::test::Emitted;

Refined Emit(Refiner& refiner, const std::vector<Point3d>& control, int levels) {
    return isubd::test::RefineAndEmit(refiner, control, levels);
}

Refined RefineVertices(const PolygonMesh& mesh, int levels) {
    auto refiner = Refiner::Create(Kobbelt(), mesh.topology);
    return Emit(*refiner, mesh.points, levels);
}

Refined RefineChannel(const PolygonMesh& mesh, const std::vector<Point3d>& values, int levels,
                      FVarLinear mode = FVarLinear::None) {
    auto refiner = Refiner::CreateFaceVarying(Kobbelt(), mesh.topology, 0, mode);
    return Emit(*refiner, values, levels);
}

// Channel 0 with the vertices' own topology, values (x, y, 0) of the positions.
std::vector<Point3d> WithoutSeams(PolygonMesh& mesh) {
    FVarChannel c;
    c.numValues = mesh.topology.numVertices;
    c.valueIndices = mesh.topology.faceVertices;
    mesh.topology.fvarChannels = {c};
    std::vector<Point3d> values;
    for (const Point3d& p : mesh.points) {
        values.push_back({{p[0], p[1], 0.0}});
    }
    return values;
}

// The cube with each face its own island of 4 values (every edge a seam): face f's island
// is a quad at (2 f, 0), twisted so that no two islands overlap and none is a
// parallelogram (where bilinear and the scheme would agree anyway).
std::vector<Point3d> Islands(PolygonMesh& mesh) {
    FVarChannel c;
    c.numValues = 24;
    std::vector<Point3d> values;
    for (int f = 0; f < 6; ++f) {
        const double corner[4][2] = {{0, 0}, {1, 0.1 * f}, {1.2, 1}, {-0.1, 1}};
        for (int k = 0; k < 4; ++k) {
            c.valueIndices.push_back(4 * f + k);
            values.push_back({{2.0 * f + corner[k][0], corner[k][1], 0.0}});
        }
    }
    mesh.topology.fvarChannels = {c};
    return values;
}

void ExpectSame(const std::vector<Point3d>& a, const std::vector<Point3d>& b, double tolerance) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (int k = 0; k < 2; ++k) {
            ASSERT_NEAR(a[i][k], b[i][k], tolerance) << "value " << i;
        }
    }
}

} // namespace

TEST(FaceVarying, AChannelWithoutSeamsIsTheVertexRefinementOfTheSameData) {
    for (const char* asset : {"closed-valences.obj", "prism-mixed.obj", "creased-grid.obj",
                              "fin.obj", "semisharp-creases.obj", "hole.obj"}) {
        PolygonMesh mesh = isubd::io::ReadMesh(Asset(asset));
        const std::vector<Point3d> values = WithoutSeams(mesh);
        const Refined channel = RefineChannel(mesh, values, 3);
        const Refined vertices = RefineVertices(mesh, 3);
        EXPECT_EQ(channel.faces, vertices.faces) << asset;
        ASSERT_EQ(channel.points.size(), vertices.points.size()) << asset;
        for (std::size_t i = 0; i < channel.points.size(); ++i) {
            for (int k = 0; k < 2; ++k) {
                ASSERT_EQ(channel.points[i][k], vertices.points[i][k]) << asset << " value " << i;
            }
        }
    }
}

TEST(FaceVarying, SeamsAreBoundariesSoAOneFaceIslandIsBilinear) {
    PolygonMesh mesh = Cube();
    const std::vector<Point3d> values = Islands(mesh);
    const int levels = 3, n = 1 << levels;
    const Refined r = RefineChannel(mesh, values, levels);
    EXPECT_EQ(r.points.size(), 6u * (n + 1) * (n + 1));
    // Its stencil table over the channel's values is the direct refinement too.
    auto tableRefiner = Refiner::CreateFaceVarying(Kobbelt(), mesh.topology, 0, FVarLinear::None);
    const auto tables = isubd::test::BuildTables(*tableRefiner, isubd::test::LastLevel(levels));
    ExpectSame(isubd::test::Apply(*tables.tableDouble, values),
               isubd::test::RefineDirect(*tableRefiner, values, levels), 1e-12);
    const Refined vertices = RefineVertices(mesh, levels);
    ASSERT_EQ(r.faces.size(), vertices.faces.size());
    // Every corner of face f's children is a point of f's bilinear grid at spacing 1/n.
    for (int f = 0; f < 6; ++f) {
        const Point3d* q = &values[4 * f];
        for (int c = 0; c < (1 << (2 * levels)); ++c) {
            for (int k = 0; k < 4; ++k) {
                const Point3d& p = r.points[r.faces[4 * (f * (1 << (2 * levels)) + c) + k]];
                bool found = false;
                for (int i = 0; i <= n && !found; ++i) {
                    for (int j = 0; j <= n && !found; ++j) {
                        const double s = double(i) / n, t = double(j) / n;
                        bool same = true;
                        for (int d = 0; d < 2; ++d) {
                            const double b = (1 - s) * (1 - t) * q[0][d] + s * (1 - t) * q[1][d] +
                                             s * t * q[2][d] + (1 - s) * t * q[3][d];
                            same = same && std::abs(b - p[d]) < 1e-12;
                        }
                        found = same;
                    }
                }
                ASSERT_TRUE(found) << "face " << f << " child " << c << " corner " << k;
            }
        }
    }
}

TEST(FaceVarying, TheOriginalValuesAreInterpolatedAndTheVerticesDoNotChange) {
    PolygonMesh mesh = isubd::io::ReadMesh(Asset("closed-valences.obj"));
    const Refined before = RefineVertices(mesh, 2);
    // Seams along the faces of one "island": values per face corner, equal where the
    // corners share a vertex unless the face is in the first half.
    FVarChannel c;
    std::vector<Point3d> values;
    const int half = mesh.topology.GetNumFaces() / 2;
    std::vector<int> shared(mesh.topology.numVertices, -1);
    std::size_t corner = 0;
    for (int f = 0; f < mesh.topology.GetNumFaces(); ++f) {
        for (int k = 0; k < mesh.topology.faceSizes[f]; ++k, ++corner) {
            const int v = mesh.topology.faceVertices[corner];
            if (f < half || shared[v] < 0) {
                const Point3d& p = mesh.points[v];
                values.push_back({{p[0] + (f < half ? 0.25 : 0.0), p[2], 0.0}});
                if (f >= half) {
                    shared[v] = static_cast<int>(values.size()) - 1;
                }
                c.valueIndices.push_back(static_cast<int>(values.size()) - 1);
            } else {
                c.valueIndices.push_back(shared[v]);
            }
        }
    }
    c.numValues = static_cast<int>(values.size());
    mesh.topology.fvarChannels = {c};
    const Refined r = RefineChannel(mesh, values, 2);
    for (std::size_t i = 0; i < values.size(); ++i) {
        EXPECT_EQ(r.points[i][0], values[i][0]);
        EXPECT_EQ(r.points[i][1], values[i][1]);
    }
    const Refined after = RefineVertices(mesh, 2);
    ExpectSame(before.points, after.points, 0.0);
}

TEST(FaceVarying, IslandsThatTouchAtAValueAreRefinedAsANonManifoldChannel) {
    // Two 1 x 2 strips of values, which share one value at their top: 3 x 5 values each at
    // level 1, the shared one once.
    const PolygonMesh mesh = isubd::io::ReadMesh(Asset("uv-seam.obj"));
    std::vector<Point3d> values;
    for (const auto& uv : mesh.uvs) {
        values.push_back({{uv[0], uv[1], 0.0}});
    }
    const Refined r = RefineChannel(mesh, values, 1);
    EXPECT_EQ(r.points.size(), 2u * 15 - 1);
    EXPECT_EQ(r.faces.size(), RefineVertices(mesh, 1).faces.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
        EXPECT_EQ(r.points[i][0], values[i][0]);
        EXPECT_EQ(r.points[i][1], values[i][1]);
    }
}

TEST(FaceVarying, AFaceCollapsedInUvSpaceKeepsItsValue) {
    // OpenSubdiv's hole_test4 writes every corner as vt 1: one value for the whole mesh. Each
    // face repeats its value, its vertices do not: the channel keeps the faces (with a copy
    // per repeat) and every refined value is that value.
    PolygonMesh mesh = Cube();
    FVarChannel c;
    c.numValues = 2;
    c.valueIndices.assign(24, 0);
    for (int k = 0; k < 4; ++k) {
        c.valueIndices[4 * 5 + k] = k % 2; // the last face: two values, each twice
    }
    mesh.topology.fvarChannels = {c};
    const std::vector<Point3d> values = {{{0.25, 0.75, 0.0}}, {{1.0, 0.5, 0.0}}};
    const Refined r = RefineChannel(mesh, values, 2);
    EXPECT_EQ(r.faces.size(), RefineVertices(mesh, 2).faces.size());
    for (std::size_t f = 0; f < r.faces.size() / 4; ++f) {
        for (int k = 0; k < 4; ++k) {
            const Point3d& p = r.points[r.faces[4 * f + k]];
            if (f < 5 * 16) {
                EXPECT_NEAR(p[0], 0.25, 1e-15);
                EXPECT_NEAR(p[1], 0.75, 1e-15);
            } else {
                EXPECT_GE(p[0], 0.25 - 1e-12); // between the two values (a bilinear island)
                EXPECT_LE(p[0], 1.0 + 1e-12);
                EXPECT_NEAR(p[1], 0.75 - (p[0] - 0.25) / 3, 1e-12);
            }
        }
    }
    // Its table is over the channel's two values.
    auto refiner = Refiner::CreateFaceVarying(Kobbelt(), mesh.topology, 0, FVarLinear::None);
    EXPECT_EQ(refiner->GetNumControlVertices(), 2);
    const auto tables = isubd::test::BuildTables(*refiner, isubd::test::LastLevel(2));
    ExpectSame(isubd::test::Apply(*tables.tableDouble, values),
               isubd::test::RefineDirect(*refiner, values, 2), 1e-12);
}

TEST(FaceVarying, LinearModesGiveMidpoints) {
    PolygonMesh mesh = isubd::io::ReadMesh(Asset("grid-open.obj"));
    const std::vector<Point3d> values = WithoutSeams(mesh);
    auto first = [&](FVarLinear mode) { return RefineChannel(mesh, values, 1, mode); };
    // Linear everywhere: every value of level 1 is the mean of its parents' on the face.
    const Refined all = first(FVarLinear::All);
    auto refiner = Refiner::Create(Kobbelt(), mesh.topology);
    refiner->RefineUniform(1);
    const auto& level0 = RefinerAccess::GetLevel(*refiner, 0);
    const int edgeBase = RefinerAccess::GetRefinement(*refiner, 1).GetFirstChildVertexFromEdges();
    for (int e = 0; e < level0.GetNumEdges(); ++e) {
        const auto ev = level0.GetEdgeVertices(e);
        for (int d = 0; d < 2; ++d) {
            EXPECT_NEAR(all.points[edgeBase + e][d], 0.5 * (values[ev[0]][d] + values[ev[1]][d]),
                        1e-15);
        }
    }
    // Linear boundaries: boundary edges get midpoints, interior ones the scheme's point.
    const Refined boundaries = first(FVarLinear::Boundaries);
    const Refined smooth = first(FVarLinear::None);
    int boundary = 0;
    for (int e = 0; e < level0.GetNumEdges(); ++e) {
        const auto ev = level0.GetEdgeVertices(e);
        const double mid = 0.5 * (values[ev[0]][0] + values[ev[1]][0]);
        const double midY = 0.5 * (values[ev[0]][1] + values[ev[1]][1]);
        if (level0.IsEdgeBoundary(e)) {
            ++boundary;
            EXPECT_NEAR(boundaries.points[edgeBase + e][0], mid, 1e-15);
            EXPECT_NEAR(boundaries.points[edgeBase + e][1], midY, 1e-15);
        } else if (!level0.IsVertexBoundary(ev[0]) && !level0.IsVertexBoundary(ev[1])) {
            EXPECT_EQ(boundaries.points[edgeBase + e][0], smooth.points[edgeBase + e][0]);
        }
    }
    EXPECT_EQ(boundary, 2 * (8 + 6)); // the 8 x 6 grid's rim
    // Corners only is the scheme itself here (corners already end their curves).
    ExpectSame(first(FVarLinear::CornersOnly).points, smooth.points, 0.0);
}

TEST(FaceVarying, ObjTexcoordsAreReadAndWrittenBack) {
    std::istringstream in("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
                          "vt 0 0\nvt 0.5 0\nvt 0.5 1\nvt 0 1 0\nvt 0.6 0\nvt 1 0\nvt 1 1\n"
                          "vt 0.6 1\nf 1/1 2/2/1 3/3 4/4\nf 2/5 5/6 6/7 3/8\n");
    const PolygonMesh mesh = isubd::io::ReadMesh(in, "obj", "uv.obj");
    ASSERT_EQ(mesh.uvs.size(), 8u);
    EXPECT_EQ(mesh.uvs[4][0], 0.6);
    ASSERT_EQ(mesh.topology.fvarChannels.size(), 1u);
    EXPECT_EQ(mesh.topology.fvarChannels[0].valueIndices,
              (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
    const std::string path = ::testing::TempDir() + "isubd-uv-roundtrip.obj";
    isubd::io::WriteMesh(path, mesh, isubd::io::Precision::Double);
    const PolygonMesh back = isubd::io::ReadMesh(path);
    EXPECT_EQ(back.uvs, mesh.uvs);
    EXPECT_EQ(back.topology.fvarChannels[0].valueIndices,
              mesh.topology.fvarChannels[0].valueIndices);
    EXPECT_NE(isubd::test::Slurp(path).find("f 1/1 2/2 3/3 4/4\n"), std::string::npos);
}

TEST(FaceVarying, ObjTexcoordErrorsNameTheLine) {
    const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\n";
    struct Bad {
        std::string text, message;
    };
    for (const Bad& b :
         {Bad{quad + "f 1/1 2/2 3/1 4/1\n", "uv.obj:6: texture coordinate index 2 is out of range "
                                            "(1 texture coordinates so far)"},
          Bad{quad + "f 1/1 2/1 3 4/1\n", "uv.obj:6: a face gives texture coordinates for some "
                                          "corners only"},
          Bad{quad + "f 1 2 3 4\nf 1/1 2/1 3/1 4/1\n",
              "uv.obj:7: this face has texture "
              "coordinates, the faces before it have none"},
          Bad{quad + "vt 1\n", "uv.obj:6: a 'vt' line needs two coordinates"}}) {
        std::istringstream in(b.text);
        try {
            isubd::io::ReadMesh(in, "obj", "uv.obj");
            ADD_FAILURE() << "accepted: " << b.text;
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find(b.message), std::string::npos) << e.what();
        }
    }
}

TEST(FaceVarying, DescriptorChannelsGiveTheSameAsTheMeshTopology) {
    PolygonMesh mesh = Cube();
    const std::vector<Point3d> values = Islands(mesh);
    const Refined expected = RefineChannel(mesh, values, 2);
    // Left-handed: faces and their values reversed, each keeping its first corner.
    std::vector<int> sizes(6, 4), vertices, indices;
    for (int f = 0; f < 6; ++f) {
        for (int k : {0, 3, 2, 1}) {
            vertices.push_back(mesh.topology.faceVertices[4 * f + k]);
            indices.push_back(mesh.topology.fvarChannels[0].valueIndices[4 * f + k]);
        }
    }
    OpenSubdiv::Far::TopologyDescriptor d;
    d.numVertices = 8;
    d.numFaces = 6;
    d.numVertsPerFace = sizes.data();
    d.vertIndicesPerFace = vertices.data();
    d.isLeftHanded = true;
    OpenSubdiv::Far::TopologyDescriptor::FVarChannel channel;
    channel.numValues = 24;
    channel.valueIndices = indices.data();
    d.numFVarChannels = 1;
    d.fvarChannels = &channel;
    auto fromDescriptor = Refiner::CreateFaceVarying(Kobbelt(), d, 0, FVarLinear::None);
    EXPECT_EQ(RefinerAccess::GetLevel(*fromDescriptor, 0).GetFaceVertexIndices(),
              mesh.topology.fvarChannels[0].valueIndices);
    const Refined r = Emit(*fromDescriptor, values, 2);
    EXPECT_EQ(r.faces, expected.faces);
    ExpectSame(r.points, expected.points, 0.0);
    EXPECT_THROW(Refiner::CreateFaceVarying(Kobbelt(), d, 1, FVarLinear::None),
                 std::invalid_argument);
}
