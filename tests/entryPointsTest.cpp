// The entry points a renderer uses (a Far::TopologyDescriptor in, a primvar refiner for
// any vertex data) and the defects found when the library was tried as a new user would:
// deep levels, non-finite parameters, non-finite output.

#include "isubd/far/primvarRefiner.h"
#include "isubd/far/refiner.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/shapes.h"
#include "isubd/io/stencilFile.h"
#include "isubd/stencils/kobbelt.h"
#include "isubd/stencils/lagrangeGrid.h"

#include "testHelpers.h"

#include <opensubdiv/far/topologyDescriptor.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

using isubd::far::PrimvarRefiner;
using isubd::far::Refiner;
using isubd::far::StencilTableFactory;
using isubd::stencils::Kobbelt;
using isubd::test::BuildTables;
using isubd::test::LastLevel;

namespace {

// A cube, counter-clockwise faces seen from outside.
const int kCubeSizes[6] = {4, 4, 4, 4, 4, 4};
const int kCubeVerts[24] = {0, 1, 3, 2, 2, 3, 5, 4, 4, 5, 7, 6, 6, 7, 1, 0, 1, 7, 5, 3, 6, 0, 2, 4};

isubd::topology::MeshTopology CubeTopology() {
    isubd::topology::MeshTopology t;
    t.numVertices = 8;
    t.faceSizes.assign(kCubeSizes, kCubeSizes + 6);
    t.faceVertices.assign(kCubeVerts, kCubeVerts + 24);
    return t;
}

// The cube as a renderer hands it to Far: faces only (tests add tags and holes).
OpenSubdiv::Far::TopologyDescriptor CubeDescriptor(const int* faceVerts = kCubeVerts) {
    OpenSubdiv::Far::TopologyDescriptor d;
    d.numVertices = 8;
    d.numFaces = 6;
    d.numVertsPerFace = kCubeSizes;
    d.vertIndicesPerFace = faceVerts;
    return d;
}

// Every stencil of the last level, as (index, weight) rows, for comparing tables.
std::vector<std::vector<std::pair<int, float>>> Rows(const OpenSubdiv::Far::StencilTable& t) {
    std::vector<std::vector<std::pair<int, float>>> rows(t.GetNumStencils());
    for (int s = 0; s < t.GetNumStencils(); ++s) {
        for (int k = 0; k < t.GetSizes()[s]; ++k) {
            const int at = t.GetOffsets()[s] + k;
            rows[s].emplace_back(t.GetControlIndices()[at], t.GetWeights()[at]);
        }
    }
    return rows;
}

// A vertex primvar of five floats (position and a colour pair): not a type the schemes
// are instantiated for.
struct Primvar5 {
    std::array<float, 5> v{};
    void Clear() { v.fill(0.0f); }
    void AddWithWeight(const Primvar5& src, double w) {
        for (int i = 0; i < 5; ++i) {
            v[i] += static_cast<float>(w) * src.v[i];
        }
    }
};

} // namespace

TEST(TopologyDescriptor, GivesTheSameTablesAsTheSameMeshTopology) {
    // Creases on the top face's edges and one corner, as a renderer describes them to Far.
    const int creases[8] = {2, 3, 3, 5, 5, 4, 4, 2};
    const float creaseWeights[4] = {10, 10, 10, 2.5f};
    const int corners[1] = {7};
    const float cornerWeights[1] = {1};
    OpenSubdiv::Far::TopologyDescriptor d = CubeDescriptor();
    d.numCreases = 4;
    d.creaseVertexIndexPairs = creases;
    d.creaseWeights = creaseWeights;
    d.numCorners = 1;
    d.cornerVertexIndices = corners;
    d.cornerWeights = cornerWeights;
    const Kobbelt kobbelt(1.0);
    auto fromDescriptor = Refiner::Create(kobbelt, d);

    isubd::topology::MeshTopology t = CubeTopology();
    for (int i = 0; i < 4; ++i) {
        t.tags.creases.push_back({creases[2 * i], creases[2 * i + 1], creaseWeights[i], 0});
    }
    t.tags.corners.push_back({7, 1.0, 0});
    auto fromArrays = Refiner::Create(kobbelt, t);
    EXPECT_EQ(Rows(*BuildTables(*fromDescriptor, LastLevel(2)).table),
              Rows(*BuildTables(*fromArrays, LastLevel(2)).table));
    // The tags took effect: without them the table differs.
    auto untagged = Refiner::Create(kobbelt, CubeTopology());
    EXPECT_NE(Rows(*BuildTables(*untagged, LastLevel(2)).table),
              Rows(*BuildTables(*fromArrays, LastLevel(2)).table));
    const isubd::far::TopologyLevel level0 = fromDescriptor->GetLevel(0);
    EXPECT_EQ(level0.GetEdgeSharpness(level0.FindEdge(2, 3)), creaseWeights[0]);
    EXPECT_EQ(level0.GetEdgeSharpness(level0.FindEdge(0, 1)), 0.0f);
    EXPECT_EQ(level0.GetVertexSharpness(7), 1.0f);
}

TEST(TopologyDescriptor, LeftHandedFacesAreReversedAsFarDoesIt) {
    std::vector<int> clockwise(kCubeVerts, kCubeVerts + 24);
    for (int f = 0; f < 6; ++f) {
        std::swap(clockwise[4 * f + 1], clockwise[4 * f + 3]); // 0 1 2 3 -> 0 3 2 1
    }
    OpenSubdiv::Far::TopologyDescriptor d = CubeDescriptor(clockwise.data());
    d.isLeftHanded = true;
    const Kobbelt kobbelt(1.0);
    auto left = Refiner::Create(kobbelt, d);
    auto right = Refiner::Create(kobbelt, CubeTopology());
    EXPECT_EQ(left->GetLevel(0).GetFaceVertexIndices(), right->GetLevel(0).GetFaceVertexIndices());
}

TEST(TopologyDescriptor, HolesAreRefinedButNotEmitted) {
    const int holes[1] = {1};
    OpenSubdiv::Far::TopologyDescriptor d = CubeDescriptor();
    d.numHoles = 1;
    d.holeIndices = holes;
    const Kobbelt kobbelt(1.0);
    auto holed = Refiner::Create(kobbelt, d);
    auto whole = Refiner::Create(kobbelt, CubeTopology());
    const int levels = 2;
    // The rules do not see holes: every stencil is the closed cube's.
    EXPECT_EQ(Rows(*BuildTables(*holed, LastLevel(levels)).table),
              Rows(*BuildTables(*whole, LastLevel(levels)).table));
    // The 16 children of face 1 are the faces left out; the others are the cube's, in order.
    const isubd::far::TopologyLevel last = holed->GetLevel(levels);
    const std::vector<int> emitted = last.GetEmittedFaceVertices();
    ASSERT_EQ(emitted.size(), 4u * (6 * 16 - 16));
    const std::vector<int>& all = whole->GetLevel(levels).GetFaceVertexIndices();
    std::vector<int> expected(all.begin(), all.begin() + 4 * 16);
    expected.insert(expected.end(), all.begin() + 4 * 32, all.end());
    EXPECT_EQ(emitted, expected);
    // The level view: the hole's children are flagged, every face's corners are its four
    // indices, and without non-manifold copies both emitted numberings are the level's.
    ASSERT_EQ(last.GetNumFaces(), 6 * 16);
    for (int f = 0; f < last.GetNumFaces(); ++f) {
        EXPECT_EQ(last.IsFaceHole(f), f >= 16 && f < 32) << f;
        const std::array<int, 4> corners = last.GetFaceVertices(f);
        EXPECT_TRUE(std::equal(corners.begin(), corners.end(), all.begin() + 4 * f)) << f;
    }
    const isubd::far::TopologyLevel::EmittedMesh mesh = last.GetEmittedMesh();
    EXPECT_TRUE(mesh.vertices.empty());
    EXPECT_EQ(mesh.faceVertices, emitted);
    EXPECT_EQ(last.GetNumVertices(), whole->GetLevel(levels).GetNumVertices());
}

TEST(TopologyDescriptor, BadDescriptorsAreRefusedNamingTheElement) {
    const Kobbelt kobbelt(1.0);
    OpenSubdiv::Far::TopologyDescriptor d = CubeDescriptor(nullptr);
    EXPECT_THROW(Refiner::Create(kobbelt, d), std::invalid_argument);
    d.vertIndicesPerFace = kCubeVerts;
    d.numVertices = 7; // vertex 7 is used
    try {
        Refiner::Create(kobbelt, d);
        FAIL() << "an index out of range was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("face"), std::string::npos) << e.what();
    }
    d.numVertices = 8;
    const int holes[1] = {6};
    d.numHoles = 1;
    d.holeIndices = holes;
    try {
        Refiner::Create(kobbelt, d);
        FAIL() << "a hole naming no face was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), "hole 6 names no face (the mesh has 6)");
    }
    d.numHoles = 0;
    const int creases[2] = {0, 9};
    const float weights[1] = {1};
    d.numCreases = 1;
    d.creaseVertexIndexPairs = creases;
    d.creaseWeights = weights;
    try {
        Refiner::Create(kobbelt, d);
        FAIL() << "a crease on a missing vertex was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), "crease 0 names vertex 9, which does not exist");
    }
}

TEST(PrimvarRefiner, InterpolatesAnyPointTypeAsTheRulesDo) {
    // Non-quad input (a split), an irregular closed mesh: lagrange on a grid and kobbelt.
    const isubd::io::PolygonMesh grid = isubd::io::CreateGrid(5, 4);
    const isubd::stencils::LagrangeGrid ternary(3, 3, 4, 4);
    const Kobbelt kobbelt(1.0);
    const isubd::io::PolygonMesh prism = isubd::io::ReadMesh(isubd::test::Asset("prism-mixed.obj"));
    const std::pair<const isubd::stencils::Scheme*, const isubd::io::PolygonMesh*> cases[] = {
        {&ternary, &grid}, {&kobbelt, &prism}};
    for (const auto& c : cases) {
        auto refiner = Refiner::Create(*c.first, c.second->topology);
        refiner->RefineUniform(2);
        const PrimvarRefiner primvar(*refiner);
        const int numControl = refiner->GetNumControlVertices();
        std::vector<isubd::stencils::Point3d> p(refiner->GetLevel(0).GetNumVertices());
        std::vector<Primvar5> q(p.size()), control(numControl);
        for (int v = 0; v < numControl; ++v) {
            const auto& x = c.second->points[v];
            control[v].v = {float(x[0]), float(x[1]), float(x[2]), float(v), 1.0f};
        }
        primvar.InterpolateControl(c.second->points.data(), p.data());
        primvar.InterpolateControl(control.data(), q.data());
        for (int level = 1; level <= 2; ++level) {
            std::vector<isubd::stencils::Point3d> pn(refiner->GetLevel(level).GetNumVertices());
            std::vector<Primvar5> qn(pn.size());
            primvar.Interpolate(level, p.data(), pn.data()); // the rules on positions
            primvar.Interpolate(level, q.data(), qn.data()); // through the level's stencils
            p.swap(pn);
            q.swap(qn);
        }
        for (std::size_t v = 0; v < p.size(); ++v) {
            for (int i = 0; i < 3; ++i) {
                ASSERT_NEAR(q[v].v[i], p[v][i], 1e-5) << c.first->GetName() << " vertex " << v;
            }
            ASSERT_NEAR(q[v].v[4], 1.0f, 1e-5) << "weights sum to 1, vertex " << v;
        }
    }
}

TEST(Defects, DeepLevelsAreRefusedAtOnceAndTheEstimateSaturates) {
    const Kobbelt kobbelt(1.0);
    auto refiner = Refiner::Create(kobbelt, CubeTopology());
    StencilTableFactory::Options o;
    o.generateIntermediateLevels = false;
    // Every level from 1 to 60 gives a finite, non-decreasing estimate (it used to wrap
    // around from about level 23 and let the request through).
    std::uint64_t previous = 0;
    for (int level = 1; level <= 60; ++level) {
        o.maxLevel = level;
        const std::uint64_t estimate = StencilTableFactory::EstimateMemory(*refiner, o);
        EXPECT_GE(estimate, previous) << "level " << level;
        previous = estimate;
    }
    EXPECT_EQ(previous, std::numeric_limits<std::uint64_t>::max());
    o.maxLevel = 25;
    o.memoryLimit = std::numeric_limits<std::uint64_t>::max();
    EXPECT_THROW(StencilTableFactory::CheckMemory(*refiner, o), std::length_error);
    EXPECT_THROW(refiner->RefineUniform(25), std::length_error);
    EXPECT_EQ(refiner->GetMaxLevel(), 0); // refused before any work
    EXPECT_EQ(refiner->GetDeepestLevelAllowed(), 15);
    EXPECT_EQ(isubd::far::GetDeepestLevelAllowed(3, 3), 9);  // 9^9 < 2^31 < 9^10
    EXPECT_EQ(isubd::far::GetDeepestLevelAllowed(2, 3), 11); // 6^11 < 2^31 < 6^12
}

TEST(Defects, KobbeltRefusesNonFiniteOmegaBeforeUsingIt) {
    // NaN used to reach GMP first, which dies with SIGFPE.
    for (double omega : {std::nan(""), std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity(), -8.0, -9.0}) {
        try {
            const Kobbelt k(omega);
            FAIL() << "omega " << omega << " was accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("Kobbelt's omega = "), std::string::npos)
                << e.what();
        }
    }
    EXPECT_NO_THROW(Kobbelt(1e308)); // finite: its weights are finite too
}

TEST(Defects, WritersRefuseNonFiniteValuesAndWriteNothing) {
    const std::string dir = ::testing::TempDir();
    isubd::io::PolygonMesh mesh = isubd::io::CreateGrid(2, 2);
    mesh.points[4][1] = std::numeric_limits<double>::infinity();
    for (const char* ext : {"obj", "ply", "off"}) {
        const std::string path = dir + "/nonfinite-" + std::to_string(getpid()) + "." + ext;
        try {
            isubd::io::WriteMesh(path, mesh);
            FAIL() << "a non-finite coordinate was written to ." << ext;
        } catch (const std::runtime_error& e) {
            EXPECT_EQ(std::string(e.what()),
                      path + ": not written: vertex 4 of the mesh has a coordinate that is not "
                             "finite");
        }
        EXPECT_NE(access(path.c_str(), F_OK), 0) << path << " exists";
    }
    // A table whose weights overflowed float: omega = 1e308 gives weights of about 6e306.
    const Kobbelt huge(1e308);
    auto refiner = Refiner::Create(huge, CubeTopology());
    const auto tables = BuildTables(*refiner, LastLevel(1));
    const std::string table = dir + "/nonfinite-" + std::to_string(getpid()) + ".isst";
    isubd::io::StencilFileContents contents;
    EXPECT_THROW(isubd::io::WriteStencilFile(table, *tables.table, contents), std::runtime_error);
    EXPECT_THROW(isubd::io::WriteStencilJson(table, *tables.table, contents), std::runtime_error);
    EXPECT_NE(access(table.c_str(), F_OK), 0);
}
