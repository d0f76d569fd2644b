// Quad topology and n x m refinement: adjacency, validation, and the numbering against
// OpenSubdiv's own Far::TopologyRefiner (Bilinear, uniform).

#include "isubd/far/farTopology.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/io/polygonMesh.h"
#include "isubd/io/shapes.h"
#include "isubd/topology/quadRefinement.h"
#include "isubd/topology/quadTopology.h"

#include "testHelpers.h"

#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>

using isubd::far::internal::RefinerAccess;

using isubd::io::CreateGrid;
using isubd::io::CreateTorus;
using isubd::io::PolygonMesh;
using isubd::test::Cube;
using isubd::topology::QuadRefinement;
using isubd::topology::QuadTopology;
namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

namespace {

QuadTopology Topology(const PolygonMesh& m) {
    QuadTopology t = QuadTopology::Create(m.topology.numVertices, m.topology.faceVertices);
    t.AssignDirections();
    return t;
}

std::unique_ptr<Far::TopologyRefiner> FarBilinear(const PolygonMesh& m, int levels) {
    std::unique_ptr<Far::TopologyRefiner> refiner =
        isubd::far::CreateFarTopologyRefiner(m.topology, Sdc::SCHEME_BILINEAR);
    Far::TopologyRefiner::UniformOptions options(levels);
    options.fullTopologyInLastLevel = true;
    refiner->RefineUniform(options);
    return refiner;
}

} // namespace

TEST(QuadTopology, GridAdjacencyAndOrderedRings) {
    QuadTopology t = Topology(CreateGrid(3, 2)); // 4 x 3 vertices
    EXPECT_EQ(t.GetNumVertices(), 12);
    EXPECT_EQ(t.GetNumFaces(), 6);
    EXPECT_EQ(t.GetNumEdges(), 17);
    // Corner 0: one face, two edges; boundary vertex 1: valence 3; interior vertex 5: 4.
    EXPECT_TRUE(t.IsVertexBoundary(0));
    EXPECT_EQ(t.GetNumVertexFaces(0), 1);
    EXPECT_EQ(t.GetNumVertexEdges(0), 2);
    EXPECT_EQ(t.GetNumVertexEdges(1), 3);
    EXPECT_FALSE(t.IsVertexBoundary(5));
    EXPECT_EQ(t.GetNumVertexEdges(5), 4);
    // Faces around interior vertex 5 (x = 1, y = 1), counter-clockwise: 4, 3, 0, 1 starting
    // anywhere; check each step turns by a quarter counter-clockwise.
    std::vector<int> faces;
    faces.reserve(4);
    for (int i = 0; i < 4; ++i) {
        faces.push_back(t.GetVertexFace(5, i));
    }
    const std::vector<int> ccw = {4, 3, 0, 1}; // quadrants (+,+), (-,+), (-,-), (+,-)
    auto start = std::find(ccw.begin(), ccw.end(), faces[0]) - ccw.begin();
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(faces[i], ccw[(start + i) % 4]);
    }
    // A boundary vertex's fan starts at the face whose outgoing edge is on the boundary:
    // vertex 1 (x = 1, y = 0) has faces 0 (left) and 1 (right); counter-clockwise from the
    // boundary on the right: 1 then 0.
    EXPECT_EQ(t.GetVertexFace(1, 0), 1);
    EXPECT_EQ(t.GetVertexFace(1, 1), 0);
    // Directions: edge 0 of face 0 runs along x; all x edges share its class.
    const int dir = t.GetEdgeDirection(t.GetFaceEdges(0)[0]);
    for (int f = 0; f < t.GetNumFaces(); ++f) {
        EXPECT_EQ(t.GetEdgeDirection(t.GetFaceEdges(f)[0]), dir);
        EXPECT_EQ(t.GetEdgeDirection(t.GetFaceEdges(f)[1]), 1 - dir);
    }
    // Neighbours: face 0's edge 1 is shared with face 1's edge 3.
    EXPECT_EQ(t.GetFaceNeighbor(0, 1), 1);
    EXPECT_EQ(t.GetFaceNeighborEdge(0, 1), 3);
    EXPECT_FALSE(t.HasFaceNeighbor(0, 0));
}

TEST(QuadTopology, TorusIsClosedWithValenceFour) {
    QuadTopology t = Topology(CreateTorus(5, 4));
    EXPECT_EQ(t.GetNumEdges(), 40);
    for (int v = 0; v < t.GetNumVertices(); ++v) {
        EXPECT_FALSE(t.IsVertexBoundary(v));
        EXPECT_EQ(t.GetNumVertexEdges(v), 4);
    }
}

TEST(QuadTopology, RefusesBadMeshesNamingTheElement) {
    auto expectError = [](int numVertices, const std::vector<int>& faces,
                          const std::string& needle) {
        try {
            QuadTopology::Create(numVertices, faces);
            ADD_FAILURE() << "accepted: " << needle;
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    expectError(4, {0, 1, 2, 7}, "face 0: vertex index 7 is out of range");
    expectError(4, {0, 1, 1, 2}, "face 0 repeats vertex 1");
    // Three faces on edge (0, 1).
    expectError(8, {0, 1, 2, 3, 1, 0, 4, 5, 0, 1, 6, 7}, "non-manifold edge (0, 1)");
    // Two faces that traverse edge (0, 1) the same way.
    expectError(6, {0, 1, 2, 3, 0, 1, 4, 5}, "same direction");
    // Two quads that share only vertex 0: a bowtie.
    expectError(7, {0, 1, 2, 3, 0, 4, 5, 6}, "non-manifold vertex 0");
}

TEST(QuadRefinement, BinaryEqualsFarBilinearUniformRefinement) {
    for (const PolygonMesh& mesh : {CreateGrid(3, 2), CreateTorus(4, 3), Cube()}) {
        const int levels = 3;
        std::unique_ptr<Far::TopologyRefiner> far = FarBilinear(mesh, levels);
        std::vector<std::unique_ptr<QuadRefinement>> ours;
        QuadTopology level0 = Topology(mesh);
        const QuadTopology* parent = &level0;
        for (int level = 1; level <= levels; ++level) {
            ours.push_back(std::make_unique<QuadRefinement>(*parent, 2, 2));
            const QuadTopology& child = ours.back()->GetChild();
            const Far::TopologyLevel& farLevel = far->GetLevel(level);
            ASSERT_EQ(child.GetNumVertices(), farLevel.GetNumVertices()) << level;
            ASSERT_EQ(child.GetNumFaces(), farLevel.GetNumFaces()) << level;
            ASSERT_EQ(child.GetNumEdges(), farLevel.GetNumEdges()) << level;
            for (int f = 0; f < child.GetNumFaces(); ++f) {
                Far::ConstIndexArray fv = farLevel.GetFaceVertices(f);
                for (int k = 0; k < 4; ++k) {
                    ASSERT_EQ(child.GetFaceVertices(f)[k], fv[k])
                        << "level " << level << " face " << f;
                }
            }
            for (int e = 0; e < child.GetNumEdges(); ++e) {
                Far::ConstIndexArray ev = farLevel.GetEdgeVertices(e);
                ASSERT_EQ(child.GetEdgeVertices(e)[0], ev[0]) << "level " << level << " edge " << e;
                ASSERT_EQ(child.GetEdgeVertices(e)[1], ev[1]) << "level " << level << " edge " << e;
            }
            parent = &child;
        }
    }
}

TEST(QuadRefinement, ChildCountsAndGeometryForEveryArity) {
    // A planar grid refined n x m: each child vertex's home is a point of its parent face's
    // local grid; bilinear positions of the homes must give a planar grid of spacing
    // (1/n, 1/m), which checks the numbering geometrically.
    for (int n = 2; n <= 4; ++n) {
        for (int m = 2; m <= 4; ++m) {
            PolygonMesh mesh = CreateGrid(3, 2);
            QuadTopology t = Topology(mesh);
            QuadRefinement r(t, n, m);
            const QuadTopology& c = r.GetChild();
            auto counts = isubd::topology::CountRefined(t, n, m);
            EXPECT_EQ(c.GetNumVertices(), counts.vertices);
            EXPECT_EQ(c.GetNumFaces(), counts.faces);
            EXPECT_EQ(c.GetNumEdges(), counts.edges);
            EXPECT_EQ(c.GetNumVertices(), (3 * n + 1) * (2 * m + 1));
            EXPECT_EQ(c.GetNumFaces(), 6 * n * m);
            // Euler characteristic of a disk.
            EXPECT_EQ(c.GetNumVertices() - c.GetNumEdges() + c.GetNumFaces(), 1);
            std::vector<std::array<double, 2>> pos(c.GetNumVertices());
            std::set<std::pair<long, long>> seen;
            for (int v = 0; v < c.GetNumVertices(); ++v) {
                const QuadRefinement::Home h = r.GetChildVertexHome(v);
                const int* fv = t.GetFaceVertices(h.face);
                const double a = double(h.a) / r.GetFaceArityA(h.face);
                const double b = double(h.b) / r.GetFaceArityB(h.face);
                for (int i = 0; i < 2; ++i) {
                    pos[v][i] = mesh.points[fv[0]][i] +
                                a * (mesh.points[fv[1]][i] - mesh.points[fv[0]][i]) +
                                b * (mesh.points[fv[3]][i] - mesh.points[fv[0]][i]);
                }
                seen.insert({std::lround(pos[v][0] * n), std::lround(pos[v][1] * m)});
            }
            EXPECT_EQ(seen.size(), static_cast<std::size_t>(c.GetNumVertices())); // distinct
            for (int f = 0; f < c.GetNumFaces(); ++f) {
                const int* fv = c.GetFaceVertices(f);
                // Counter-clockwise unit cells: right, up, left.
                EXPECT_NEAR(pos[fv[1]][0] - pos[fv[0]][0], 1.0 / n, 1e-12);
                EXPECT_NEAR(pos[fv[2]][1] - pos[fv[1]][1], 1.0 / m, 1e-12);
                EXPECT_NEAR(pos[fv[3]][0] - pos[fv[2]][0], -1.0 / n, 1e-12);
            }
            // Child edges carry the direction of the parent lines they lie on.
            for (int e = 0; e < c.GetNumEdges(); ++e) {
                auto ev = c.GetEdgeVertices(e);
                const bool alongX = std::abs(pos[ev[0]][1] - pos[ev[1]][1]) < 1e-12;
                EXPECT_EQ(c.GetEdgeDirection(e), alongX ? 0 : 1);
            }
        }
    }
}

TEST(ValidateTopology, IsolatedVerticesGetOneWarningCountingThem) {
    isubd::topology::MeshTopology mesh;
    mesh.numVertices = 7;
    mesh.faceSizes = {4};
    mesh.faceVertices = {1, 2, 4, 3};
    const std::vector<std::string> warnings = isubd::topology::ValidateTopology(mesh);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0],
              "3 vertices belong to no face (the first: vertex 0); they are kept as they are");
    mesh.numVertices = 5;
    EXPECT_EQ(isubd::topology::ValidateTopology(mesh),
              std::vector<std::string>{"vertex 0 belongs to no face; it is kept as it is"});
}
