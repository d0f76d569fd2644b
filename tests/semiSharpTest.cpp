// Semi-sharp creases and corners (docs/kobbelt.md section 8, OpenSubdiv's Sdc semantics)
// against derivations that do not use the code's own semi-sharp output: integer sharpness
// as sharp levels followed by an untagged refinement, fractional sharpness as the blend of
// the two integer results, Chaikin's rule from OpenSubdiv's formula, the OBJ tags `t hole`
// and `t creasemethod`, and Far descriptors and the linear split taking the same path.

#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/polygonMesh.h"
#include "isubd/stencils/kobbelt.h"
#include "isubd/topology/quadRefinement.h"

#include "testHelpers.h"

#include <opensubdiv/far/topologyDescriptor.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using isubd::far::internal::RefinerAccess;

using isubd::far::Refiner;
using isubd::io::PolygonMesh;
using isubd::stencils::Kobbelt;
using isubd::stencils::Point3d;
using namespace isubd::test; // Apply, Asset, BuildTables, LastLevel, RefineDirect
using isubd::topology::QuadTopology;

namespace {

PolygonMesh SemiSharp() {
    return isubd::io::ReadMesh(Asset("semisharp-creases.obj"));
}

// The mesh with every crease and corner tag at sharpness s.
PolygonMesh WithSharpness(PolygonMesh mesh, double s) {
    for (auto& t : mesh.topology.tags.creases) {
        t.sharpness = s;
    }
    for (auto& t : mesh.topology.tags.corners) {
        t.sharpness = s;
    }
    return mesh;
}

// The points of `mesh` after `levels` levels of Kobbelt's scheme.
std::vector<Point3d> Refined(const PolygonMesh& mesh, int levels) {
    const Kobbelt kobbelt(1.0);
    auto refiner = Refiner::Create(kobbelt, mesh.topology);
    refiner->RefineUniform(levels);
    return RefineDirect(*refiner, mesh.points, levels);
}

double MaxDifference(const std::vector<Point3d>& a, const std::vector<Point3d>& b) {
    EXPECT_EQ(a.size(), b.size());
    double d = 0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
        for (int c = 0; c < 3; ++c) {
            d = std::max(d, std::abs(a[i][c] - b[i][c]));
        }
    }
    return d;
}

// The indices of the points that differ by more than 1e-12.
std::vector<int> Differing(const std::vector<Point3d>& a, const std::vector<Point3d>& b) {
    std::vector<int> out;
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            if (std::abs(a[i][c] - b[i][c]) > 1e-12) {
                out.push_back(static_cast<int>(i));
                break;
            }
        }
    }
    return out;
}

// A level's topology built anew from its faces and edges: no sharpness, no crease method.
QuadTopology Untagged(const QuadTopology& level) {
    std::vector<int> faceEdges, edgeVerts;
    for (int f = 0; f < level.GetNumFaces(); ++f) {
        faceEdges.insert(faceEdges.end(), level.GetFaceEdges(f), level.GetFaceEdges(f) + 4);
    }
    for (int e = 0; e < level.GetNumEdges(); ++e) {
        const auto ev = level.GetEdgeVertices(e);
        edgeVerts.insert(edgeVerts.end(), ev.begin(), ev.end());
    }
    return QuadTopology::CreateWithEdges(level.GetNumVertices(), level.GetFaceVertexIndices(),
                                         faceEdges, edgeVerts, level.GetEdgeDirections());
}

// k levels with every tag infinitely sharp, then levels - k levels of the untagged level-k
// mesh: what sharpness k means (docs/kobbelt.md section 8).
std::vector<Point3d> SharpThenSmooth(const PolygonMesh& mesh, int k, int levels) {
    const Kobbelt kobbelt(1.0);
    auto sharp = Refiner::Create(kobbelt, WithSharpness(mesh, 10).topology);
    sharp->RefineUniform(k, true);
    const std::vector<Point3d> atK = RefineDirect(*sharp, mesh.points, k);
    Refiner smooth(kobbelt, Untagged(RefinerAccess::GetLevel(*sharp, k)));
    EXPECT_FALSE(RefinerAccess::GetLevel(smooth, 0).HasSharpEdges());
    smooth.RefineUniform(levels - k);
    return RefineDirect(smooth, atK, levels - k);
}

} // namespace

TEST(SemiSharp, IntegerSharpnessIsThatManySharpLevelsThenSmooth) {
    const PolygonMesh mesh = SemiSharp();
    const int levels = 3;
    for (int k = 0; k <= levels; ++k) {
        const std::vector<Point3d> tagged = Refined(WithSharpness(mesh, k), levels);
        EXPECT_LT(MaxDifference(tagged, SharpThenSmooth(mesh, k, levels)), 1e-12) << "k " << k;
        if (k > 0) {
            // Not vacuous: one level more of sharp rules moves points.
            EXPECT_GT(MaxDifference(tagged, Refined(WithSharpness(mesh, k - 1), levels)), 1e-3);
        }
    }
}

TEST(SemiSharp, FractionalSharpnessBlendsTheTwoIntegerResults) {
    const PolygonMesh mesh = SemiSharp();
    const int levels = 3;
    for (int k = 0; k < levels; ++k) {
        const std::vector<Point3d> lower = Refined(WithSharpness(mesh, k), levels);
        const std::vector<Point3d> upper = Refined(WithSharpness(mesh, k + 1), levels);
        for (double t : {0.25, 0.5, 0.875}) {
            std::vector<Point3d> blend(lower.size());
            for (std::size_t i = 0; i < lower.size(); ++i) {
                for (int c = 0; c < 3; ++c) {
                    blend[i][c] = (1 - t) * lower[i][c] + t * upper[i][c];
                }
            }
            EXPECT_LT(MaxDifference(Refined(WithSharpness(mesh, k + t), levels), blend), 1e-12)
                << "sharpness " << k + t;
        }
    }
}

TEST(SemiSharp, TenEqualsHugeEqualsInfiniteEqualsSetEdgeSharpAtEveryLevel) {
    const PolygonMesh mesh = SemiSharp();
    const Kobbelt kobbelt(1.0);
    // The flags another caller sets: true means infinitely sharp.
    QuadTopology flagged = isubd::topology::ToQuadTopology(mesh.topology, "test");
    for (const auto& t : mesh.topology.tags.creases) {
        flagged.SetEdgeSharp(flagged.FindEdge(t.a, t.b), true);
    }
    for (const auto& t : mesh.topology.tags.corners) {
        flagged.SetVertexCorner(t.vertex, true);
    }
    Refiner viaFlags(kobbelt, flagged);
    const int levels = 4;
    viaFlags.RefineUniform(levels);
    for (int level = 1; level <= levels; ++level) {
        const std::vector<Point3d> ten = Refined(WithSharpness(mesh, 10), level);
        EXPECT_EQ(MaxDifference(ten, Refined(WithSharpness(mesh, 1e9), level)), 0.0);
        EXPECT_EQ(
            MaxDifference(
                ten, Refined(WithSharpness(mesh, std::numeric_limits<double>::infinity()), level)),
            0.0);
        EXPECT_EQ(MaxDifference(ten, RefineDirect(viaFlags, mesh.points, level)), 0.0);
        // And sharpness 10 is sharp rules at every level: as many sharp levels as asked.
        EXPECT_LT(MaxDifference(ten, SharpThenSmooth(mesh, level, level)), 1e-12);
    }
    // Sharpness 9 is not infinite: the levels count it down.
    auto nine = Refiner::Create(kobbelt, WithSharpness(mesh, 9).topology);
    nine->RefineUniform(2, true);
    const QuadTopology& level2 = RefinerAccess::GetLevel(*nine, 2);
    float largest = 0;
    for (int e = 0; e < level2.GetNumEdges(); ++e) {
        largest = std::max(largest, level2.GetEdgeSharpness(e));
    }
    EXPECT_EQ(largest, 7.0f);
}

TEST(SemiSharp, SharpnessIsStoredAsFloatAndDecrementedPerLevel) {
    const PolygonMesh mesh = SemiSharp();
    const Kobbelt kobbelt(1.0);
    auto refiner = Refiner::Create(kobbelt, mesh.topology);
    refiner->RefineUniform(3, true);
    const QuadTopology& level0 = RefinerAccess::GetLevel(*refiner, 0);
    EXPECT_EQ(level0.GetEdgeSharpness(level0.FindEdge(42, 59)), 2.5f);
    EXPECT_EQ(level0.GetVertexSharpness(93), 0.5f);
    EXPECT_FALSE(level0.IsVertexCorner(93)); // fractional: blended, not sharp
    EXPECT_TRUE(level0.HasFractionalSharpness());
    // The 2.5 curve: 1.5 in level 1, 0.5 in level 2, smooth in level 3; vertex 42's child
    // segment is the one at vertex 42 in every level (vertex points keep their index).
    const float expected[] = {2.5f, 1.5f, 0.5f, 0.0f};
    for (int level = 0; level <= 3; ++level) {
        const QuadTopology& l = RefinerAccess::GetLevel(*refiner, level);
        float at42 = 0;
        for (int i = 0; i < l.GetNumVertexEdges(42); ++i) {
            at42 = std::max(at42, l.GetEdgeSharpness(l.GetVertexEdge(42, i)));
        }
        EXPECT_EQ(at42, expected[level]) << "level " << level;
    }
    EXPECT_EQ(RefinerAccess::GetLevel(*refiner, 1).GetVertexSharpness(93), 0.0f); // 0.5 ends
    EXPECT_TRUE(
        RefinerAccess::GetLevel(*refiner, 1).HasFractionalSharpness()); // the varying 1.5 -> 0.5
    EXPECT_TRUE(RefinerAccess::GetLevel(*refiner, 2).HasFractionalSharpness());  // 2.5 -> 0.5
    EXPECT_FALSE(RefinerAccess::GetLevel(*refiner, 3).HasFractionalSharpness()); // 10 -> 10, 4 -> 1
}

namespace {

// The sharpness of the segments of the parent edge (a, b) in a child level, from a to b:
// walks the child edges from a, each time to the next vertex on the line to b (the child
// of a straight grid edge is straight in the parameter, and the test grid keeps x, y).
std::vector<float> SegmentSharpness(const QuadTopology& child, const std::vector<Point3d>& points,
                                    int a, int b, int segments) {
    std::vector<float> out;
    int at = a;
    for (int s = 0; s < segments; ++s) {
        int best = -1;
        double bestDistance = 1e30;
        for (int i = 0; i < child.GetNumVertexEdges(at); ++i) {
            const auto ev = child.GetEdgeVertices(child.GetVertexEdge(at, i));
            const int next = ev[0] == at ? ev[1] : ev[0];
            const double dx = points[b][0] - points[next][0], dy = points[b][1] - points[next][1];
            const double distance = dx * dx + dy * dy;
            if (distance < bestDistance) {
                bestDistance = distance;
                best = child.GetVertexEdge(at, i);
            }
        }
        out.push_back(child.GetEdgeSharpness(best));
        const auto ev = child.GetEdgeVertices(best);
        at = ev[0] == at ? ev[1] : ev[0];
    }
    EXPECT_EQ(at, b);
    return out;
}

// OpenSubdiv's Chaikin rule as its documentation states it, for the child segment of an
// edge of sharpness s at a vertex whose other semi-sharp edges have these sharpnesses.
float Chaikin(float s, const std::vector<float>& others) {
    float child = s;
    if (!others.empty()) {
        float sum = 0;
        for (float x : others) {
            sum += x;
        }
        child = 0.75f * s + 0.25f * (sum / static_cast<float>(others.size()));
    }
    return std::max(child - 1.0f, 0.0f);
}

// The semi-sharp creases' mesh with its crease method set by the OBJ tag.
PolygonMesh WithMethod(PolygonMesh mesh, bool chaikin) {
    mesh.topology.tags.chaikin = chaikin;
    return mesh;
}

} // namespace

TEST(SemiSharp, ChaikinFollowsOpenSubdivsRuleAtTheVertexEndOfEachSegment) {
    // The x = 14 curve: edges 0.5, 1, 1.5, 2, 3, 4 from y = 2 to y = 8 (vertices 48 + 17 j).
    const PolygonMesh mesh = WithMethod(SemiSharp(), true);
    const int v[7] = {48, 65, 82, 99, 116, 133, 150};
    const float s[6] = {0.5f, 1, 1.5f, 2, 3, 4};
    QuadTopology level0 = isubd::topology::ToQuadTopology(mesh.topology, "test");
    isubd::topology::ApplyTags(mesh.topology.tags, level0);
    ASSERT_TRUE(level0.IsChaikin());
    // Positions of the child vertices that lie on the parent grid (the corners keep theirs).
    std::vector<Point3d> points(mesh.points);
    for (int arity : {2, 3}) {
        const isubd::topology::QuadRefinement refinement(level0, arity, arity);
        const QuadTopology& child = refinement.GetChild();
        EXPECT_TRUE(child.IsChaikin());
        // Child positions by the linear rule (a, b) of each child vertex's home face.
        std::vector<Point3d> linear(child.GetNumVertices());
        for (int c = 0; c < child.GetNumVertices(); ++c) {
            const auto home = refinement.GetChildVertexHome(c);
            const int* fv = level0.GetFaceVertices(home.face);
            const double u = double(home.a) / refinement.GetFaceArityA(home.face);
            const double w = double(home.b) / refinement.GetFaceArityB(home.face);
            for (int k = 0; k < 3; ++k) {
                linear[c][k] = points[fv[0]][k] + u * (points[fv[1]][k] - points[fv[0]][k]) +
                               w * (points[fv[3]][k] - points[fv[0]][k]);
            }
        }
        for (int i = 0; i < 6; ++i) {
            const std::vector<float> got = SegmentSharpness(child, linear, v[i], v[i + 1], arity);
            const std::vector<float> before =
                i > 0 ? std::vector<float>{s[i - 1]} : std::vector<float>{};
            const std::vector<float> after =
                i < 5 ? std::vector<float>{s[i + 1]} : std::vector<float>{};
            EXPECT_EQ(got.front(), Chaikin(s[i], before)) << "edge " << i << " arity " << arity;
            EXPECT_EQ(got.back(), Chaikin(s[i], after)) << "edge " << i << " arity " << arity;
            if (arity == 3) {
                EXPECT_EQ(got[1], std::max(s[i] - 1, 0.0f)) << "middle segment: uniform";
            }
        }
    }
    // A spot check by hand: the 1.5 edge at the vertex it shares with the 2 edge.
    EXPECT_EQ(Chaikin(1.5f, {2.0f}), 0.625f);
}

TEST(SemiSharp, ChaikinEqualsUniformWhereSharpnessIsConstantAlongACurve) {
    PolygonMesh constant = SemiSharp();
    auto& creases = constant.topology.tags.creases;
    const int varyingLine = creases.back().line;
    creases.erase(std::remove_if(creases.begin(), creases.end(),
                                 [&](const auto& t) { return t.line == varyingLine; }),
                  creases.end());
    ASSERT_EQ(creases.size(), 24u);
    const int levels = 4;
    EXPECT_EQ(MaxDifference(Refined(WithMethod(constant, true), levels),
                            Refined(WithMethod(constant, false), levels)),
              0.0);
}

TEST(SemiSharp, ChaikinDiffersOnlyNearACurveOfVaryingSharpness) {
    const PolygonMesh mesh = SemiSharp();
    const int levels = 3;
    const std::vector<Point3d> chaikin = Refined(WithMethod(mesh, true), levels);
    const std::vector<Point3d> uniform = Refined(WithMethod(mesh, false), levels);
    const std::vector<int> differ = Differing(chaikin, uniform);
    // The varying curve x = 14, y in [2, 8]: its level-1 segments differ from the uniform
    // ones, and a point's rules reach less than two level-0 edges from the curve.
    EXPECT_GT(differ.size(), 0u);
    for (int i : differ) {
        EXPECT_LT(std::abs(chaikin[i][0] - 14), 2.0) << "point " << i;
        EXPECT_GT(chaikin[i][1], 0.0) << "point " << i;
        EXPECT_LT(chaikin[i][1], 10.0) << "point " << i;
    }
    std::printf("Chaikin vs uniform, level %d: %zu of %zu points differ, by at most %g\n", levels,
                differ.size(), chaikin.size(), MaxDifference(chaikin, uniform));
}

TEST(SemiSharp, TablesEqualDirectRefinementAndInterpolateAtEveryLevel) {
    const Kobbelt kobbelt(1.0);
    for (const PolygonMesh& mesh : {WithMethod(SemiSharp(), false), WithMethod(SemiSharp(), true),
                                    isubd::io::ReadMesh(Asset("semisharp-cubes.obj")),
                                    isubd::io::ReadMesh(Asset("hole.obj"))}) {
        const int levels = 3;
        auto refiner = Refiner::Create(kobbelt, mesh.topology);
        auto tables = BuildTables(*refiner, LastLevel(levels));
        EXPECT_LT(MaxDifference(Apply(*tables.tableDouble, mesh.points),
                                RefineDirect(*refiner, mesh.points, levels)),
                  1e-12);
        std::vector<Point3d> previous = mesh.points;
        for (int level = 1; level <= levels; ++level) {
            const std::vector<Point3d> points = RefineDirect(*refiner, mesh.points, level);
            for (std::size_t v = 0; v < previous.size(); ++v) {
                for (int c = 0; c < 3; ++c) {
                    ASSERT_EQ(points[v][c], previous[v][c]) << "level " << level << " v " << v;
                }
            }
            previous = points;
        }
    }
}

TEST(SemiSharp, DescriptorWeightsGiveTheSameAsObjTags) {
    // The asset's tags as OBJ text at sharpness 2.5 (corner 0.5), and as Far weights.
    const PolygonMesh asset = SemiSharp();
    std::ostringstream obj;
    for (const Point3d& p : asset.points) {
        obj << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
    }
    std::vector<int> pairs;
    for (int f = 0; f < asset.topology.GetNumFaces(); ++f) {
        obj << "f";
        for (int k = 0; k < 4; ++k) {
            obj << " " << asset.topology.faceVertices[4 * f + k] + 1;
        }
        obj << "\n";
    }
    for (const auto& t : asset.topology.tags.creases) {
        pairs.insert(pairs.end(), {t.a, t.b});
        obj << "t crease 2/1/0 " << t.a << " " << t.b << " 2.5\n";
    }
    obj << "t corner 1/1/0 93 0.5\n";
    std::istringstream in(obj.str());
    const PolygonMesh fromObj = isubd::io::ReadMesh(in, "obj", "mem");

    const std::vector<float> weights(pairs.size() / 2, 2.5f);
    const int corner = 93;
    const float cornerWeight = 0.5f;
    OpenSubdiv::Far::TopologyDescriptor d;
    d.numVertices = asset.topology.numVertices;
    d.numFaces = asset.topology.GetNumFaces();
    d.numVertsPerFace = asset.topology.faceSizes.data();
    d.vertIndicesPerFace = asset.topology.faceVertices.data();
    d.numCreases = static_cast<int>(weights.size());
    d.creaseVertexIndexPairs = pairs.data();
    d.creaseWeights = weights.data();
    d.numCorners = 1;
    d.cornerVertexIndices = &corner;
    d.cornerWeights = &cornerWeight;
    const Kobbelt kobbelt(1.0);
    auto fromDescriptor = Refiner::Create(kobbelt, d);
    auto fromTags = Refiner::Create(kobbelt, fromObj.topology);
    const int levels = 3;
    auto a = BuildTables(*fromDescriptor, LastLevel(levels));
    auto b = BuildTables(*fromTags, LastLevel(levels));
    EXPECT_EQ(
        MaxDifference(Apply(*a.tableDouble, asset.points), Apply(*b.tableDouble, asset.points)),
        0.0);
    EXPECT_EQ(RefinerAccess::GetLevel(*fromDescriptor, 0)
                  .GetEdgeSharpness(
                      RefinerAccess::GetLevel(*fromDescriptor, 0).FindEdge(pairs[0], pairs[1])),
              2.5f);
}

TEST(SemiSharp, SharpnessCarriesThroughTheLinearSplit) {
    // prism-mixed.obj (a triangle, pentagon, hexagon, octagon and quad cap) with its bottom
    // rim creased at 2.5, against closed-valences.obj (make_assets.py's own linear split of
    // it) with both halves of every rim edge tagged 2.5 by hand: the linear split is not a
    // level.
    PolygonMesh prism = isubd::io::ReadMesh(Asset("prism-mixed.obj"));
    PolygonMesh split = isubd::io::ReadMesh(Asset("closed-valences.obj"));
    const Kobbelt kobbelt(1.0);
    const QuadTopology splitQuads = isubd::topology::ToQuadTopology(split.topology, "test");
    for (int i = 0; i < 10; ++i) {
        const int a = i, b = (i + 1) % 10;
        prism.topology.tags.creases.push_back({a, b, 2.5, 0});
        // The midpoint of (a, b): the one vertex joined to both.
        int mid = -1;
        for (int m = prism.topology.numVertices; m < splitQuads.GetNumVertices(); ++m) {
            if (splitQuads.FindEdge(a, m) >= 0 && splitQuads.FindEdge(m, b) >= 0) {
                mid = m;
            }
        }
        ASSERT_GE(mid, 0);
        split.topology.tags.creases.push_back({a, mid, 2.5, 0});
        split.topology.tags.creases.push_back({mid, b, 2.5, 0});
    }
    auto fromPolygons =
        Refiner::Create(kobbelt, prism.topology, nullptr, isubd::far::SplitRule::Linear);
    auto fromQuads = Refiner::Create(kobbelt, split.topology);
    ASSERT_EQ(RefinerAccess::GetLevel(*fromPolygons, 0).GetFaceVertexIndices(),
              RefinerAccess::GetLevel(*fromQuads, 0).GetFaceVertexIndices());
    const QuadTopology& level0 = RefinerAccess::GetLevel(*fromPolygons, 0);
    for (int e = 0; e < level0.GetNumEdges(); ++e) {
        const auto ev = level0.GetEdgeVertices(e);
        EXPECT_EQ(
            level0.GetEdgeSharpness(e),
            RefinerAccess::GetLevel(*fromQuads, 0)
                .GetEdgeSharpness(RefinerAccess::GetLevel(*fromQuads, 0).FindEdge(ev[0], ev[1])))
            << "edge " << e;
    }
    const int levels = 3;
    fromPolygons->RefineUniform(levels);
    fromQuads->RefineUniform(levels);
    const std::vector<Point3d> level0Points = RefineDirect(*fromPolygons, prism.points, 0);
    EXPECT_EQ(MaxDifference(RefineDirect(*fromPolygons, prism.points, levels),
                            RefineDirect(*fromQuads, level0Points, levels)),
              0.0);
    // Not vacuous: 2.5 differs from infinite after level 2.
    for (auto& t : prism.topology.tags.creases) {
        t.sharpness = 10;
    }
    EXPECT_GT(
        MaxDifference(RefineDirect(*fromPolygons, prism.points, levels), Refined(prism, levels)),
        1e-3);
}

TEST(SemiSharp, ObjHoleTagMarksFacesThatAreNotEmitted) {
    const PolygonMesh mesh = isubd::io::ReadMesh(Asset("hole.obj"));
    ASSERT_EQ(mesh.topology.holes, std::vector<int>{4});
    const Kobbelt kobbelt(1.0);
    auto refiner = Refiner::Create(kobbelt, mesh.topology);
    refiner->RefineUniform(2);
    EXPECT_TRUE(RefinerAccess::GetLevel(*refiner, 0).IsFaceHole(4));
    EXPECT_EQ(RefinerAccess::GetLevel(*refiner, 2).GetEmittedFaceVertices().size(), 4u * 8 * 16);
    // The hole takes part in its neighbours' rules: the points equal the whole grid's.
    PolygonMesh whole = mesh;
    whole.topology.holes.clear();
    EXPECT_EQ(MaxDifference(RefineDirect(*refiner, mesh.points, 2), Refined(whole, 2)), 0.0);
}

namespace {

const char* kQuad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

std::string ReadError(const std::string& text) {
    std::istringstream in(text);
    try {
        isubd::io::ReadMesh(in, "obj", "mem");
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "accepted";
}

} // namespace

TEST(SemiSharp, ObjHoleTagOutOfRangeIsRefused) {
    EXPECT_EQ(ReadError(std::string(kQuad) + "t hole 1/0/0 1\n"),
              "mem:6: tag 'hole' names face 1, out of range (1 faces; tags are 0-based)");
    EXPECT_EQ(ReadError(std::string(kQuad) + "t hole 1/0/0 -1\n"),
              "mem:6: tag 'hole' names face -1, out of range (1 faces; tags are 0-based)");
    EXPECT_EQ(ReadError(std::string(kQuad) + "t hole 1/1/0 0 1\n"),
              "mem:6: tag 'hole 1/1/0': expected k/0/0 (k face indices)");
    // Before the faces is fine: tags are read once the whole file is.
    std::istringstream early("t hole 1/0/0 0\n" + std::string(kQuad));
    EXPECT_EQ(isubd::io::ReadMesh(early, "obj", "mem").topology.holes, std::vector<int>{0});
}

TEST(SemiSharp, ObjCreasemethodTagSelectsChaikin) {
    std::vector<std::string> warnings;
    std::istringstream chaikin(std::string(kQuad) + "t creasemethod 0/0/1 chaikin\n");
    const PolygonMesh mesh = isubd::io::ReadMesh(chaikin, "obj", "mem", &warnings);
    EXPECT_TRUE(mesh.topology.tags.chaikin);
    EXPECT_TRUE(warnings.empty());
    std::istringstream normal(std::string(kQuad) + "t creasemethod 0/0/1 chaikin\n" +
                              "t creasemethod 0/0/1 normal\n");
    EXPECT_FALSE(isubd::io::ReadMesh(normal, "obj", "mem").topology.tags.chaikin); // last wins
    EXPECT_EQ(ReadError(std::string(kQuad) + "t creasemethod 0/0/1 smooth\n"),
              "mem:6: tag 'creasemethod' takes chaikin or normal, not 'smooth'");
    EXPECT_EQ(ReadError(std::string(kQuad) + "t creasemethod 0/0/0\n"),
              "mem:6: tag 'creasemethod' needs counts of the form ints/floats/1, got '0/0/0'");
    // Refiner::Create gives level 0 the method.
    PolygonMesh tagged = WithMethod(SemiSharp(), true);
    auto refiner = Refiner::Create(Kobbelt(1.0), tagged.topology);
    EXPECT_TRUE(RefinerAccess::GetLevel(*refiner, 0).IsChaikin());
    // Other tags are still ignored with a warning.
    warnings.clear();
    std::istringstream other(std::string(kQuad) + "t interpolateboundary 1/0/0 1\n");
    isubd::io::ReadMesh(other, "obj", "mem", &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], "mem:6: tag 'interpolateboundary' is ignored (isubd models crease, "
                           "corner, hole and creasemethod)");
}

namespace {

// An open n x n grid, vertex (i, j) = j (n + 1) + i at (i, j, a height).
PolygonMesh Grid(int n) {
    PolygonMesh m;
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            m.points.push_back({{double(i), double(j), 0.1 * i * i - 0.05 * j * j + 0.02 * i * j}});
        }
    }
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const int v = j * (n + 1) + i;
            m.topology.faceVertices.insert(m.topology.faceVertices.end(),
                                           {v, v + 1, v + n + 2, v + n + 1});
        }
    }
    m.topology.numVertices = static_cast<int>(m.points.size());
    m.topology.faceSizes.assign(n * n, 4);
    return m;
}

} // namespace

TEST(SemiSharp, MixedFractionalSharpnessTakesTheLargestAmongWhatARuleReads) {
    // Two neighbouring crease columns, x = 2 at 0.25 and x = 3 at 0.75, and a corner of
    // 0.5 at (2, 3): one level is each edge point (1 - s) smooth + s sharp, s the largest
    // fractional sharpness at its two ends (edges and corners), and each face point with a
    // fractional edge the same with s the largest of its four edges. "Smooth" is the level
    // without tags, "sharp" the level with those elements at sharpness 1.
    const int n = 6;
    PolygonMesh mesh = Grid(n);
    auto id = [&](int i, int j) { return j * (n + 1) + i; };
    for (int j = 1; j < 5; ++j) {
        mesh.topology.tags.creases.push_back({id(2, j), id(2, j + 1), 0.25, 0});
        mesh.topology.tags.creases.push_back({id(3, j), id(3, j + 1), 0.75, 0});
    }
    mesh.topology.tags.corners.push_back({id(2, 3), 0.5, 0});
    const std::vector<Point3d> mixed = Refined(mesh, 1);
    const std::vector<Point3d> smooth = Refined(WithSharpness(mesh, 0), 1);
    const std::vector<Point3d> sharp = Refined(WithSharpness(mesh, 1), 1);

    const Kobbelt kobbelt(1.0);
    auto refiner = Refiner::Create(kobbelt, mesh.topology);
    refiner->RefineUniform(1);
    const QuadTopology& level0 = RefinerAccess::GetLevel(*refiner, 0);
    const int firstEdgeChild =
        RefinerAccess::GetRefinement(*refiner, 1).GetFirstChildVertexFromEdges();
    std::vector<double> atVertex(level0.GetNumVertices(), 0.0);
    for (const auto& t : mesh.topology.tags.creases) {
        atVertex[t.a] = std::max(atVertex[t.a], t.sharpness);
        atVertex[t.b] = std::max(atVertex[t.b], t.sharpness);
    }
    atVertex[id(2, 3)] = std::max(atVertex[id(2, 3)], 0.5);
    auto expectBlend = [&](int point, double s) {
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(mixed[point][c], (1 - s) * smooth[point][c] + s * sharp[point][c], 1e-12)
                << "point " << point << " s " << s;
        }
    };
    int mixedEdges = 0, blendedFaces = 0;
    for (int e = 0; e < level0.GetNumEdges(); ++e) {
        const auto ev = level0.GetEdgeVertices(e);
        const double s = std::max(atVertex[ev[0]], atVertex[ev[1]]);
        expectBlend(firstEdgeChild + e, s);
        mixedEdges += atVertex[ev[0]] != atVertex[ev[1]] && s > 0;
    }
    for (int f = 0; f < level0.GetNumFaces(); ++f) {
        double s = 0;
        for (int k = 0; k < 4; ++k) {
            s = std::max(s, double(level0.GetEdgeSharpness(level0.GetFaceEdges(f)[k])));
        }
        if (s > 0) {
            expectBlend(level0.GetNumVertices() + f, s);
            ++blendedFaces;
        }
    }
    EXPECT_GT(mixedEdges, 0);
    EXPECT_EQ(blendedFaces, 2 * 4 + 2 * 4 - 4); // the faces beside either column, shared
    // The point differs from both evaluations: not vacuous.
    EXPECT_GT(MaxDifference(mixed, smooth), 1e-3);
    EXPECT_GT(MaxDifference(mixed, sharp), 1e-3);
}
