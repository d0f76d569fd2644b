// The split level of meshes with faces other than quads (stencils/polygonSplit.h,
// docs/schemes.md "Triangles and n-gons"): each rule against an independent derivation
// (polynomial reproduction, the published weights), spheres against their quad version,
// symmetry, creases and boundaries, and the level count against OpenSubdiv's.

#include "testHelpers.h"

#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/shapes.h"
#include "isubd/stencils/kobbelt.h"
#include "isubd/stencils/polygonSplit.h"

#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>

using isubd::far::internal::RefinerAccess;

using isubd::far::Refiner;
using isubd::io::PolygonMesh;
using isubd::stencils::Kobbelt;
using isubd::stencils::Point3d;
using isubd::stencils::SplitPolygons;
using isubd::topology::MeshTopology;
using isubd::topology::SplitMesh;

constexpr double kPi = 3.14159265358979323846;

static std::vector<Point3d> ApplyRows(const SplitMesh& s, const std::vector<Point3d>& points) {
    std::vector<Point3d> out(s.rows.offsets.size() - 1);
    for (std::size_t r = 0; r + 1 < s.rows.offsets.size(); ++r) {
        for (int k = s.rows.offsets[r]; k < s.rows.offsets[r + 1]; ++k) {
            out[r].AddWithWeight(points[s.rows.indices[k]], s.rows.weights[k]);
        }
    }
    return out;
}

static std::map<int, double> RowOf(const SplitMesh& s, int r) {
    std::map<int, double> row;
    for (int k = s.rows.offsets[r]; k < s.rows.offsets[r + 1]; ++k) {
        row[s.rows.indices[k]] += s.rows.weights[k];
    }
    return row;
}

// The split vertex of corner i's edge (to the next corner) and of its face: quad i of the
// split starts at corner i (its vertices: the corner, the edge point, the face point, ...).
static int EdgePointOf(const SplitMesh& s, int corner) {
    return s.mesh.faceVertices[4 * corner + 1];
}
static int FacePointOf(const SplitMesh& s, int corner) {
    return s.mesh.faceVertices[4 * corner + 2];
}

// Where each split vertex belongs on the control polygon: the old vertices, the centroid of
// each face, the midpoint of each edge (x and y; what linear reproduction puts them at).
static std::vector<Point3d> SplitLocations(const PolygonMesh& mesh, const SplitMesh& s) {
    std::vector<Point3d> at(s.rows.offsets.size() - 1);
    const std::vector<int>& fv = mesh.topology.faceVertices;
    for (int v = 0; v < mesh.topology.numVertices; ++v) {
        at[v] = mesh.points[v];
    }
    int begin = 0;
    for (int size : mesh.topology.faceSizes) {
        for (int k = 0; k < size; ++k) {
            const int c = begin + k;
            Point3d mid;
            mid.AddWithWeight(mesh.points[fv[c]], 0.5);
            mid.AddWithWeight(mesh.points[fv[begin + (k + 1) % size]], 0.5);
            at[EdgePointOf(s, c)] = mid;
            Point3d& centroid = at[FacePointOf(s, c)];
            if (k == 0) {
                centroid = Point3d{};
            }
            centroid.AddWithWeight(mesh.points[fv[c]], 1.0 / size);
        }
        begin += size;
    }
    return at;
}

// Grid (i, j), 0 <= i, j <= n, each square cut by its diagonal from (i, j) to (i+1, j+1):
// an affine image of the regular triangle lattice.
static PolygonMesh TriangleGrid(int n, const std::function<double(double, double)>& f) {
    PolygonMesh mesh;
    auto id = [&](int i, int j) { return j * (n + 1) + i; };
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            mesh.points.push_back({{double(i), double(j), f(i, j)}});
        }
    }
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            for (const std::array<int, 3>& t :
                 {std::array<int, 3>{id(i, j), id(i + 1, j), id(i + 1, j + 1)},
                  std::array<int, 3>{id(i, j), id(i + 1, j + 1), id(i, j + 1)}}) {
                mesh.topology.faceSizes.push_back(3);
                mesh.topology.faceVertices.insert(mesh.topology.faceVertices.end(), t.begin(),
                                                  t.end());
            }
        }
    }
    mesh.topology.numVertices = static_cast<int>(mesh.points.size());
    return mesh;
}

static double Cubic(double x, double y) {
    return 0.3 * x * x * x - 0.2 * x * x * y + 0.1 * x * y * y + 0.05 * y * y * y + x * x -
           3 * x * y + 2 * y - 1;
}

static double Quadratic(double x, double y) {
    return 0.7 * x * x - 1.3 * x * y + 0.4 * y * y + x - 2;
}

TEST(PolygonSplit, ButterflyAndTriangleFaceRuleReproduceCubics) {
    // The 8-point butterfly and the triangle face rule with its third-harmonic term, on a
    // regular lattice away from the boundary: every edge and face point lies on the cubic.
    const PolygonMesh mesh = TriangleGrid(8, Cubic);
    const SplitMesh split = SplitPolygons(mesh.topology, 1.0);
    const std::vector<Point3d> p = ApplyRows(split, mesh.points);
    const std::vector<Point3d> at = SplitLocations(mesh, split);
    const std::vector<int>& fv = mesh.topology.faceVertices;
    int checked = 0;
    for (std::size_t c = 0; c < fv.size(); ++c) {
        const int f = static_cast<int>(c / 3);
        bool inside = true;
        for (int k = 0; k < 3; ++k) {
            const Point3d& v = mesh.points[fv[3 * f + k]];
            inside = inside && v[0] >= 3 && v[0] <= 5 && v[1] >= 3 && v[1] <= 5;
        }
        if (!inside) {
            continue;
        }
        const int corner = static_cast<int>(c);
        const std::array<int, 2> points = {EdgePointOf(split, corner), FacePointOf(split, corner)};
        for (int point : points) {
            EXPECT_NEAR(p[point][0], at[point][0], 1e-12) << "point " << point;
            EXPECT_NEAR(p[point][1], at[point][1], 1e-12) << "point " << point;
            EXPECT_NEAR(p[point][2], Cubic(at[point][0], at[point][1]), 1e-11) << "point " << point;
            ++checked;
        }
    }
    EXPECT_GT(checked, 20);
    // And the weights are the published ones: 1/2, 1/8, -1/16 (exact in binary).
    const int middle = 3 * (2 * (4 * 8 + 4)); // face (4, 4)'s first triangle, edge (4,4)-(5,4)
    const std::map<int, double> row = RowOf(split, EdgePointOf(split, middle));
    std::map<double, int> counts;
    for (const auto& t : row) {
        ++counts[t.second];
    }
    EXPECT_EQ(counts, (std::map<double, int>{{0.5, 2}, {0.125, 2}, {-0.0625, 4}}));
}

// A fan of k triangles around vertex 0 (ring 1 on the unit circle, every ring vertex
// interior of valence 6 through an outer ring): the modified butterfly's one-sided domain.
static PolygonMesh Fan(int k, const std::function<double(double, double)>& f) {
    PolygonMesh mesh;
    auto add = [&](double x, double y) {
        mesh.points.push_back({{x, y, f(x, y)}});
        return static_cast<int>(mesh.points.size()) - 1;
    };
    add(0, 0);
    std::vector<int> q(k), s(k), t(k);
    for (int j = 0; j < k; ++j) {
        q[j] = add(std::cos(2 * kPi * j / k), std::sin(2 * kPi * j / k));
    }
    for (int j = 0; j < k; ++j) {
        s[j] = add(2 * std::cos(2 * kPi * j / k), 2 * std::sin(2 * kPi * j / k));
        t[j] = add(2 * std::cos(2 * kPi * (j + 0.5) / k), 2 * std::sin(2 * kPi * (j + 0.5) / k));
    }
    auto tri = [&](int a, int b, int c) {
        mesh.topology.faceSizes.push_back(3);
        mesh.topology.faceVertices.insert(mesh.topology.faceVertices.end(), {a, b, c});
    };
    for (int j = 0; j < k; ++j) {
        const int n = (j + 1) % k;
        tri(0, q[j], q[n]);
        tri(q[j], t[j], q[n]);
        tri(q[j], s[j], t[j]);
        tri(q[n], t[j], s[n]);
    }
    mesh.topology.numVertices = static_cast<int>(mesh.points.size());
    return mesh;
}

TEST(PolygonSplit, IrregularTriangleVerticesTakeZorinsWeights) {
    for (int k : {3, 4, 5, 7, 9}) {
        const PolygonMesh mesh = Fan(k, Quadratic);
        const SplitMesh split = SplitPolygons(mesh.topology, 1.0);
        // Edge (0, q_0) is corner 0 of face 0; q_0 is regular, so vertex 0's rule alone.
        const std::map<int, double> row = RowOf(split, EdgePointOf(split, 0));
        std::map<int, double> zorin{{0, 0.75}};
        for (int j = 0; j < k; ++j) {
            double s = (0.25 + std::cos(2 * kPi * j / k) + 0.5 * std::cos(4 * kPi * j / k)) / k;
            if (k == 3) {
                s = j == 0 ? 5.0 / 12 : -1.0 / 12;
            } else if (k == 4) {
                s = j == 0 ? 3.0 / 8 : (j == 2 ? -1.0 / 8 : 0);
            }
            if (s != 0) {
                zorin[1 + j] = s;
            }
        }
        ASSERT_EQ(row.size(), zorin.size()) << "valence " << k;
        for (const auto& w : zorin) {
            EXPECT_NEAR(row.at(w.first), w.second, 1e-15) << "valence " << k;
        }
        if (k >= 4) {
            // For k >= 4 the rule is the least-squares quadratic of the ring: exact on it.
            const Point3d e = ApplyRows(split, mesh.points)[EdgePointOf(split, 0)];
            EXPECT_NEAR(e[0], 0.5, 1e-14);
            EXPECT_NEAR(e[1], 0.0, 1e-14);
            EXPECT_NEAR(e[2], Quadratic(e[0], e[1]), 1e-13) << "valence " << k;
        }
    }
}

// The elongated triangular tiling: rows of unit squares above and below a row of
// equilateral triangles (quads meet triangles along straight lines).
static PolygonMesh MixedTiling(const std::function<double(double, double)>& f) {
    PolygonMesh mesh;
    const int w = 10, rows = 4;
    const double h = std::sqrt(3.0) / 2;
    std::map<std::pair<int, int>, int> ids; // (2 x, row) -> vertex
    auto vertex = [&](double x, int row, double y) {
        const auto key = std::make_pair(int(std::lround(2 * x)), row);
        auto it = ids.find(key);
        if (it != ids.end()) {
            return it->second;
        }
        mesh.points.push_back({{x, y, f(x, y)}});
        return ids[key] = static_cast<int>(mesh.points.size()) - 1;
    };
    auto face = [&](std::vector<int> v) {
        mesh.topology.faceSizes.push_back(int(v.size()));
        mesh.topology.faceVertices.insert(mesh.topology.faceVertices.end(), v.begin(), v.end());
    };
    // Rows 0..rows above y = 0 (x integer), rows -1..-rows-1 below y = -h (x half-integer).
    for (int r = 0; r < rows; ++r) {
        for (int i = 0; i < w; ++i) {
            face({vertex(i, r, r), vertex(i + 1, r, r), vertex(i + 1, r + 1, r + 1),
                  vertex(i, r + 1, r + 1)});
            const double x = i + 0.5, y0 = -h - r - 1, y1 = -h - r;
            face({vertex(x, -r - 2, y0), vertex(x + 1, -r - 2, y0), vertex(x + 1, -r - 1, y1),
                  vertex(x, -r - 1, y1)});
        }
    }
    for (int i = 0; i < w; ++i) {
        face({vertex(i + 0.5, -1, -h), vertex(i + 1, 0, 0), vertex(i, 0, 0)});
        if (i + 1 < w) {
            face({vertex(i + 0.5, -1, -h), vertex(i + 1.5, -1, -h), vertex(i + 1, 0, 0)});
        }
    }
    mesh.topology.numVertices = static_cast<int>(mesh.points.size());
    return mesh;
}

TEST(PolygonSplit, MixedRegularTilingReproducesQuadratics) {
    // Every rule between quads and triangles (fitted points behind mixed vertices, the
    // polygon face rule) and Kobbelt's beside them, on a tiling whose layout is exact.
    const PolygonMesh mesh = MixedTiling(Quadratic);
    const SplitMesh split = SplitPolygons(mesh.topology, 1.0);
    const std::vector<Point3d> p = ApplyRows(split, mesh.points);
    const std::vector<Point3d> at = SplitLocations(mesh, split);
    int checked = 0;
    for (int v = mesh.topology.numVertices; v < static_cast<int>(p.size()); ++v) {
        const double x = at[v][0], y = at[v][1];
        if (x < 3.5 || x > 6.5 || y < -2.5 || y > 1.6) {
            continue; // the boundary's rules read further
        }
        EXPECT_NEAR(p[v][0], x, 1e-12) << "split vertex " << v << " at " << x << ", " << y;
        EXPECT_NEAR(p[v][1], y, 1e-12) << "split vertex " << v << " at " << x << ", " << y;
        EXPECT_NEAR(p[v][2], Quadratic(x, y), 1e-12)
            << "split vertex " << v << " at " << x << ", " << y;
        ++checked;
    }
    EXPECT_GT(checked, 40);
}

TEST(PolygonSplit, QuadsAwayFromOtherPolygonsTakeKobbeltsRules) {
    // An 8 x 8 open grid with its corner quad cut into two triangles: far from that corner
    // the split level is Kobbelt's level 1 of the all-quad grid.
    PolygonMesh quads = isubd::io::CreateGrid(8, 8);
    for (std::size_t v = 0; v < quads.points.size(); ++v) {
        quads.points[v][2] = std::sin(1.7 * double(v)) + 0.1 * quads.points[v][0];
    }
    PolygonMesh mixed = quads;
    std::vector<int>& fv = mixed.topology.faceVertices;
    const std::vector<int> first(fv.begin(), fv.begin() + 4);
    fv.erase(fv.begin(), fv.begin() + 4);
    mixed.topology.faceSizes.erase(mixed.topology.faceSizes.begin());
    fv.insert(fv.end(), {first[0], first[1], first[2], first[0], first[2], first[3]});
    mixed.topology.faceSizes.insert(mixed.topology.faceSizes.end(), {3, 3});
    const Kobbelt kobbelt(1.0);
    auto reference = Refiner::Create(kobbelt, quads.topology);
    reference->RefineUniform(1, true);
    const std::vector<Point3d> level1 = isubd::test::RefineDirect(*reference, quads.points, 1);
    const SplitMesh split = SplitPolygons(mixed.topology, 1.0);
    const std::vector<Point3d> p = ApplyRows(split, mixed.points);
    auto key = [](const Point3d& q) {
        return std::make_pair(std::lround(q[0] * 1e6), std::lround(q[1] * 1e6));
    };
    std::map<std::pair<long, long>, double> expected;
    for (const Point3d& q : level1) {
        expected[key(q)] = q[2];
    }
    const double spacing = quads.points[1][0] - quads.points[0][0];
    const double x0 = quads.points[0][0], y0 = quads.points[0][1];
    int checked = 0;
    for (int v = mixed.topology.numVertices; v < static_cast<int>(p.size()); ++v) {
        if ((p[v][0] - x0) / spacing < 4 || (p[v][1] - y0) / spacing < 4) {
            continue;
        }
        ASSERT_TRUE(expected.count(key(p[v])));
        EXPECT_NEAR(p[v][2], expected[key(p[v])], 1e-14);
        ++checked;
    }
    EXPECT_GT(checked, 30);
}

// Cube sphere of 6 n^2 quads, and its triangulation; the 80-triangle icosphere.
static PolygonMesh CubeSphere(int n, bool triangles) {
    PolygonMesh mesh;
    std::map<std::array<long, 3>, int> ids;
    auto vertex = [&](std::array<double, 3> p) {
        const std::array<long, 3> key{std::lround(p[0] * 1e6), std::lround(p[1] * 1e6),
                                      std::lround(p[2] * 1e6)};
        auto it = ids.find(key);
        if (it != ids.end()) {
            return it->second;
        }
        const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        mesh.points.push_back({{p[0] / r, p[1] / r, p[2] / r}});
        return ids[key] = static_cast<int>(mesh.points.size()) - 1;
    };
    for (int axis = 0; axis < 3; ++axis) {
        for (int sign : {-1, 1}) {
            for (int i = 0; i < n; ++i) {
                for (int j = 0; j < n; ++j) {
                    auto at = [&](int a, int b) {
                        std::array<double, 3> p{};
                        p[axis] = sign;
                        p[(axis + 1) % 3] = -1 + 2.0 * a / n;
                        p[(axis + 2) % 3] = -1 + 2.0 * b / n;
                        return vertex(p);
                    };
                    std::vector<int> q = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
                    if (sign < 0) {
                        std::reverse(q.begin(), q.end());
                    }
                    std::vector<int>& fv = mesh.topology.faceVertices;
                    if (triangles) {
                        fv.insert(fv.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
                        mesh.topology.faceSizes.insert(mesh.topology.faceSizes.end(), {3, 3});
                    } else {
                        fv.insert(fv.end(), q.begin(), q.end());
                        mesh.topology.faceSizes.push_back(4);
                    }
                }
            }
        }
    }
    mesh.topology.numVertices = static_cast<int>(mesh.points.size());
    return mesh;
}

static PolygonMesh Icosphere() {
    const double t = (1 + std::sqrt(5.0)) / 2;
    PolygonMesh mesh;
    mesh.points = {{{-1, t, 0}}, {{1, t, 0}}, {{-1, -t, 0}}, {{1, -t, 0}},
                   {{0, -1, t}}, {{0, 1, t}}, {{0, -1, -t}}, {{0, 1, -t}},
                   {{t, 0, -1}}, {{t, 0, 1}}, {{-t, 0, -1}}, {{-t, 0, 1}}};
    const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                              {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                              {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                              {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    std::map<std::pair<int, int>, int> mid;
    auto m = [&](int a, int b) {
        const auto key = std::minmax(a, b);
        auto it = mid.find(key);
        if (it != mid.end()) {
            return it->second;
        }
        Point3d p;
        p.AddWithWeight(mesh.points[a], 0.5);
        p.AddWithWeight(mesh.points[b], 0.5);
        mesh.points.push_back(p);
        return mid[key] = static_cast<int>(mesh.points.size()) - 1;
    };
    for (const auto& f : faces) {
        const int ab = m(f[0], f[1]), bc = m(f[1], f[2]), ca = m(f[2], f[0]);
        for (const std::array<int, 3>& t3 :
             {std::array<int, 3>{f[0], ab, ca}, std::array<int, 3>{f[1], bc, ab},
              std::array<int, 3>{f[2], ca, bc}, std::array<int, 3>{ab, bc, ca}}) {
            mesh.topology.faceVertices.insert(mesh.topology.faceVertices.end(), t3.begin(),
                                              t3.end());
            mesh.topology.faceSizes.push_back(3);
        }
    }
    for (Point3d& p : mesh.points) {
        const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        p = {{p[0] / r, p[1] / r, p[2] / r}};
    }
    mesh.topology.numVertices = static_cast<int>(mesh.points.size());
    return mesh;
}

struct Radii {
    double min, max, std;
};

// The distance of a point from the centre the true surface keeps at a constant radius: the
// origin for the unit sphere, and the torus's core circle (radius 1 in z = 0) for the torus.
static double SphereRadius(const Point3d& q) {
    return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
}
static double TubeRadius(const Point3d& q) {
    const double rho = std::sqrt(q[0] * q[0] + q[1] * q[1]) - 1.0;
    return std::sqrt(rho * rho + q[2] * q[2]);
}

static Radii Refined(const PolygonMesh& mesh, int levels, isubd::far::SplitRule rule,
                     double (*radius)(const Point3d&) = SphereRadius) {
    auto refiner = Refiner::Create(Kobbelt(1.0), mesh.topology, nullptr, rule);
    isubd::far::OneShotOptions options;
    options.maxLevel = levels - refiner->GetNumSplitLevels();
    const std::vector<Point3d> p = isubd::far::RefineOneShot(*refiner, mesh.points, options);
    Radii r{1e9, 0, 0};
    double sum = 0, sum2 = 0;
    for (const Point3d& q : p) {
        const double x = radius(q);
        r.min = std::min(r.min, x);
        r.max = std::max(r.max, x);
        sum += x;
        sum2 += x * x;
    }
    const double n = double(p.size());
    r.std = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    return r;
}

TEST(PolygonSplit, TriangulatedSpheresComeCloseToTheQuadSphere) {
    // 98 points on the unit sphere as 96 quads and as 192 triangles, and the 80-triangle
    // icosphere, at level 3 (for triangles: the split and two Kobbelt levels). Measured:
    // quads std 0.0037; triangles 0.0057 (min 0.985), linear split 0.0112 (min 0.948);
    // icosphere 0.0027 (min 0.992), linear split 0.0152.
    const isubd::far::SplitRule smooth = isubd::far::SplitRule::Smooth;
    const isubd::far::SplitRule linear = isubd::far::SplitRule::Linear;
    const Radii quads = Refined(CubeSphere(4, false), 3, smooth);
    const Radii triangles = Refined(CubeSphere(4, true), 3, smooth);
    const Radii trianglesLinear = Refined(CubeSphere(4, true), 2, linear);
    const Radii ico = Refined(Icosphere(), 3, smooth);
    const Radii icoLinear = Refined(Icosphere(), 2, linear);
    EXPECT_LT(triangles.std, 1.6 * quads.std);
    EXPECT_GT(triangles.min, 0.98);
    EXPECT_LT(std::max(1 - triangles.min, triangles.max - 1),
              1.4 * std::max(1 - quads.min, quads.max - 1));
    EXPECT_LT(triangles.std, 0.55 * trianglesLinear.std);
    EXPECT_LT(ico.std, quads.std);
    EXPECT_GT(ico.min, 0.99);
    EXPECT_LT(ico.std, 0.25 * icoLinear.std);
}

// Each quad of a mesh cut along one diagonal into two triangles.
static PolygonMesh Triangulated(PolygonMesh mesh) {
    std::vector<int> fv;
    for (std::size_t f = 0; f < mesh.topology.faceSizes.size(); ++f) {
        const int* q = &mesh.topology.faceVertices[4 * f];
        fv.insert(fv.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
    }
    mesh.topology.faceVertices = fv;
    mesh.topology.faceSizes.assign(2 * mesh.topology.faceSizes.size(), 3);
    return mesh;
}

TEST(PolygonSplit, TriangulatedTorusComesCloseToTheQuadTorus) {
    // A 12 x 8 torus (core radius 1, tube 0.4) as quads and cut into triangles, at level 3.
    // The deviation is the refined points' distance from the core circle against 0.4.
    // Measured: quads std 0.00138, max |dev| 0.00556; triangles std 0.00222 (1.61x), max
    // 0.00876 (1.58x); the linear split std 0.01922, max 0.0727 (8.7x and 13x the quads').
    const PolygonMesh quad = isubd::io::CreateTorus(12, 8);
    const PolygonMesh tri = Triangulated(quad);
    const Radii quads = Refined(quad, 3, isubd::far::SplitRule::Smooth, TubeRadius);
    const Radii triangles = Refined(tri, 3, isubd::far::SplitRule::Smooth, TubeRadius);
    const Radii linear = Refined(tri, 2, isubd::far::SplitRule::Linear, TubeRadius);
    auto maxDev = [](const Radii& r) { return std::max(0.4 - r.min, r.max - 0.4); };
    EXPECT_LT(triangles.std, 1.7 * quads.std);
    EXPECT_LT(maxDev(triangles), 1.7 * maxDev(quads));
    EXPECT_LT(triangles.std, 0.15 * linear.std);
}

// The refined points of a mesh at level 2, sorted, for comparison up to numbering.
static std::vector<Point3d> SortedLevel2(const PolygonMesh& mesh) {
    auto refiner = Refiner::Create(Kobbelt(1.0), mesh.topology);
    isubd::far::OneShotOptions options;
    options.maxLevel = 1;
    std::vector<Point3d> p = isubd::far::RefineOneShot(*refiner, mesh.points, options);
    std::sort(p.begin(), p.end(), [](const Point3d& a, const Point3d& b) {
        return std::make_tuple(std::lround(a[0] * 1e8), std::lround(a[1] * 1e8), a[2]) <
               std::make_tuple(std::lround(b[0] * 1e8), std::lround(b[1] * 1e8), b[2]);
    });
    return p;
}

static double MaxDistance(const std::vector<Point3d>& a, const std::vector<Point3d>& b) {
    double d = a.size() == b.size() ? 0 : 1e9;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            d = std::max(d, std::abs(a[i][k] - b[i][k]));
        }
    }
    return d;
}

TEST(PolygonSplit, ResultsDoNotDependOnFaceOrderStartOrMirror) {
    PolygonMesh mesh = Icosphere();
    for (Point3d& p : mesh.points) {
        p[0] *= 1.3; // not symmetric under the mirror by itself
        p[1] += 0.2 * p[2] * p[2];
    }
    const std::vector<Point3d> reference = SortedLevel2(mesh);
    PolygonMesh shuffled = mesh;
    std::vector<int>& fv = shuffled.topology.faceVertices;
    const int numFaces = shuffled.topology.GetNumFaces();
    std::vector<int> reordered;
    for (int f = numFaces - 1; f >= 0; --f) { // faces reversed, each starting elsewhere
        for (int k = 0; k < 3; ++k) {
            reordered.push_back(mesh.topology.faceVertices[3 * f + (k + f) % 3]);
        }
    }
    fv = reordered;
    EXPECT_LT(MaxDistance(SortedLevel2(shuffled), reference), 1e-13);
    PolygonMesh mirrored = mesh;
    for (Point3d& p : mirrored.points) {
        p[0] = -p[0];
    }
    for (int f = 0; f < numFaces; ++f) {
        std::swap(mirrored.topology.faceVertices[3 * f + 1],
                  mirrored.topology.faceVertices[3 * f + 2]);
    }
    std::vector<Point3d> back = SortedLevel2(mirrored);
    for (Point3d& p : back) {
        p[0] = -p[0];
    }
    std::sort(back.begin(), back.end(), [](const Point3d& a, const Point3d& b) {
        return std::make_tuple(std::lround(a[0] * 1e8), std::lround(a[1] * 1e8), a[2]) <
               std::make_tuple(std::lround(b[0] * 1e8), std::lround(b[1] * 1e8), b[2]);
    });
    EXPECT_LT(MaxDistance(back, reference), 1e-13);
}

TEST(PolygonSplit, CreasesAndBoundariesOfTriangleMeshesAreFourPointCurves) {
    // A crease along row j = 4 of the triangle grid, and the grid's boundary: their edge
    // points read curve vertices alone, with the 4-point weights, and 2 f0 - f1 at the
    // ends (where the crease meets the boundary, and at the corner (8, 0) of one face).
    PolygonMesh mesh = TriangleGrid(8, Cubic);
    auto id = [](int i, int j) { return j * 9 + i; };
    for (int i = 0; i < 8; ++i) {
        mesh.topology.tags.creases.push_back({id(i, 4), id(i + 1, 4), 10.0, 0});
    }
    const SplitMesh split = SplitPolygons(mesh.topology, 1.0);
    const std::vector<int>& fv = mesh.topology.faceVertices;
    int checked = 0;
    for (int j : {0, 4}) {
        for (std::size_t c = 0; c < fv.size(); ++c) {
            const int a = fv[c], b = fv[c % 3 == 2 ? c - 2 : c + 1];
            const int i = std::min(a, b) % 9;
            if (std::min(a, b) != id(i, j) || std::max(a, b) != id(i + 1, j)) {
                continue;
            }
            std::map<int, double> expected;
            auto add = [&](int ii, double w) {
                if (ii < 0 && j == 0) { // (0, 0) has two faces: the boundary turns there
                    expected[id(0, 1)] += w;
                } else if (ii < 0) { // the end's auxiliary point 2 f_0 - f_1
                    expected[id(0, j)] += 2 * w;
                    expected[id(1, j)] -= w;
                } else if (ii > 8) {
                    expected[id(8, j)] += 2 * w;
                    expected[id(7, j)] -= w;
                } else {
                    expected[id(ii, j)] += w;
                }
            };
            add(i - 1, -1.0 / 16);
            add(i, 9.0 / 16);
            add(i + 1, 9.0 / 16);
            add(i + 2, -1.0 / 16);
            EXPECT_EQ(RowOf(split, EdgePointOf(split, static_cast<int>(c))), expected)
                << "row " << j << " edge " << i;
            ++checked;
        }
    }
    EXPECT_EQ(checked, 8 + 2 * 8); // the boundary's 8 half-edges, both sides of the crease's
}

TEST(PolygonSplit, FittedPointsAtBoundariesAndCreasesReproduceLinearData) {
    // Boundary and crease vertices of the triangle grid have 3 triangles on each side, laid
    // out over pi as the lattice has them: their fitted points, and every rule, are exact
    // for linear data. The corners (0, 0) and (8, 8) have 2 triangles (120 degrees in the
    // lattice) laid out over pi, so the points next to them are left out.
    auto linear = [](double x, double y) { return 2 * x - 3 * y + 1; };
    PolygonMesh mesh = TriangleGrid(8, linear);
    for (int i = 0; i < 8; ++i) {
        mesh.topology.tags.creases.push_back({4 * 9 + i, 4 * 9 + i + 1, 10.0, 0});
    }
    const SplitMesh split = SplitPolygons(mesh.topology, 1.0);
    const std::vector<Point3d> p = ApplyRows(split, mesh.points);
    const std::vector<Point3d> at = SplitLocations(mesh, split);
    int checked = 0;
    for (int v = mesh.topology.numVertices; v < static_cast<int>(p.size()); ++v) {
        const double x = at[v][0], y = at[v][1];
        if (std::hypot(x, y) < 1.2 || std::hypot(x - 8, y - 8) < 1.2) {
            continue;
        }
        // Points are (x, y, f(x, y)) with f linear, so z follows x and y: x and y must be
        // the edge midpoints and centroids themselves.
        EXPECT_NEAR(p[v][0], x, 1e-12) << "split vertex " << v << " at " << x << ", " << y;
        EXPECT_NEAR(p[v][1], y, 1e-12) << "split vertex " << v << " at " << x << ", " << y;
        EXPECT_NEAR(p[v][2], linear(x, y), 1e-12);
        ++checked;
    }
    EXPECT_GT(checked, 300);
}

TEST(PolygonSplit, SharpnessCountsTheSplitAsALevel) {
    // 2.5 on the prism's rim: halves of 1.5 after the split; a corner of 3 gets 2; at 0.5
    // the split's points are the mean of the smooth and the sharp split (section 8).
    PolygonMesh prism = isubd::io::ReadMesh(isubd::test::Asset("prism-mixed.obj"));
    MeshTopology tagged = prism.topology;
    for (int i = 0; i < 10; ++i) {
        tagged.tags.creases.push_back({i, (i + 1) % 10, 2.5, 0});
    }
    tagged.tags.corners.push_back({0, 3.0, 0});
    const SplitMesh split = SplitPolygons(tagged, 1.0);
    ASSERT_EQ(split.mesh.tags.creases.size(), 20u);
    for (const auto& t : split.mesh.tags.creases) {
        EXPECT_EQ(t.sharpness, 1.5);
    }
    EXPECT_EQ(split.mesh.tags.corners.at(0).sharpness, 2.0);
    auto withSharpness = [&](double s) {
        MeshTopology m = prism.topology;
        for (int i = 0; i < 10; ++i) {
            m.tags.creases.push_back({i, (i + 1) % 10, s, 0});
        }
        return ApplyRows(SplitPolygons(m, 1.0), prism.points);
    };
    const std::vector<Point3d> half = withSharpness(0.5), smooth = withSharpness(0),
                               sharp = withSharpness(1);
    double differs = 0;
    for (std::size_t v = 0; v < half.size(); ++v) {
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(half[v][k], 0.5 * (smooth[v][k] + sharp[v][k]), 1e-14);
            differs = std::max(differs, std::abs(smooth[v][k] - sharp[v][k]));
        }
    }
    EXPECT_GT(differs, 1e-3);
}

// Faces at OpenSubdiv's levels 1..3 (Catmull-Clark, any polygon) of a mesh.
static int OsdFaces(const MeshTopology& mesh, int level) {
    using namespace OpenSubdiv::Far;
    TopologyDescriptor d;
    d.numVertices = mesh.numVertices;
    d.numFaces = mesh.GetNumFaces();
    d.numVertsPerFace = mesh.faceSizes.data();
    d.vertIndicesPerFace = mesh.faceVertices.data();
    using Factory = TopologyRefinerFactory<TopologyDescriptor>;
    OpenSubdiv::Sdc::Options sdc;
    std::unique_ptr<TopologyRefiner> r(
        Factory::Create(d, Factory::Options(OpenSubdiv::Sdc::SCHEME_CATMARK, sdc)));
    r->RefineUniform(TopologyRefiner::UniformOptions(level));
    return r->GetLevel(level).GetNumFaces();
}

TEST(PolygonSplit, LevelsCountFacesAsOpenSubdivDoes) {
    MeshTopology tetrahedron;
    tetrahedron.numVertices = 4;
    tetrahedron.faceSizes = {3, 3, 3, 3};
    tetrahedron.faceVertices = {0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3};
    MeshTopology pyramid;
    pyramid.numVertices = 5;
    pyramid.faceSizes = {4, 3, 3, 3, 3};
    pyramid.faceVertices = {0, 3, 2, 1, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
    const std::vector<MeshTopology> meshes = {
        tetrahedron, pyramid, Icosphere().topology,
        isubd::io::ReadMesh(isubd::test::Asset("prism-mixed.obj")).topology};
    for (const MeshTopology& mesh : meshes) {
        auto refiner = Refiner::Create(Kobbelt(1.0), mesh);
        ASSERT_EQ(refiner->GetNumSplitLevels(), 1);
        for (int level = 1; level <= 3; ++level) {
            refiner->RefineUniform(level - 1);
            EXPECT_EQ(RefinerAccess::GetLevel(*refiner, level - 1).GetNumFaces(),
                      OsdFaces(mesh, level))
                << mesh.GetNumFaces() << " faces, level " << level;
        }
    }
    // All quads: no split level.
    EXPECT_EQ(Refiner::Create(Kobbelt(1.0), isubd::test::Cube().topology)->GetNumSplitLevels(), 0);
}

TEST(PolygonSplit, LevelOneIsTheSplitInTablesOneShotAndLimitTables) {
    // --levels 1 on triangles is the refiner's level 0: its table is the split's rows, a
    // one-shot run emits 3 quads per triangle at those points, a limit table has a stencil
    // per vertex; an all-quad refiner has no such level.
    const PolygonMesh ico = Icosphere();
    const std::vector<Point3d> expected = ApplyRows(SplitPolygons(ico.topology, 1.0), ico.points);
    auto refiner = Refiner::Create(Kobbelt(1.0), ico.topology);
    ASSERT_EQ(refiner->GetFirstRefinedLevel(), 0);
    const auto tables = isubd::test::BuildTables(*refiner, isubd::test::LastLevel(0));
    EXPECT_EQ(MaxDistance(isubd::test::Apply(*tables.tableDouble, ico.points), expected), 0.0);
    auto oneShot = Refiner::Create(Kobbelt(1.0), ico.topology);
    const isubd::test::Emitted e = isubd::test::RefineAndEmit(*oneShot, ico.points, 0);
    EXPECT_EQ(e.faces.size(), 4u * 3 * 80);
    EXPECT_EQ(MaxDistance(e.points, expected), 0.0);
    auto limit = Refiner::Create(Kobbelt(1.0), ico.topology);
    isubd::far::LimitStencilTableFactory::Options options;
    options.maxLevel = 0;
    EXPECT_EQ(isubd::far::LimitStencilTableFactory::Create(*limit, options).table->GetNumStencils(),
              int(expected.size()));
    auto cube = Refiner::Create(Kobbelt(1.0), isubd::test::Cube().topology);
    EXPECT_EQ(cube->GetFirstRefinedLevel(), 1);
    EXPECT_THROW(isubd::far::StencilTableFactory::Create(*cube, isubd::test::LastLevel(0)),
                 std::invalid_argument);
    EXPECT_THROW(RefinerAccess::TakeLastLevelMesh(*cube), std::out_of_range);
}

TEST(PolygonSplit, OmegaZeroIsTheLinearSplit) {
    // Every rule is linear in omega with the midpoint (centroid) at 0: the split then is
    // SplitLinear's, row for row (what --fvar-linear all relies on), tags aside.
    const MeshTopology prism = isubd::io::ReadMesh(isubd::test::Asset("prism-mixed.obj")).topology;
    const SplitMesh smooth = SplitPolygons(prism, 0.0);
    const SplitMesh linear = isubd::topology::SplitLinear(prism);
    ASSERT_EQ(smooth.rows.offsets.size(), linear.rows.offsets.size());
    EXPECT_EQ(smooth.mesh.faceVertices, linear.mesh.faceVertices);
    for (std::size_t r = 0; r + 1 < linear.rows.offsets.size(); ++r) {
        const std::map<int, double> a = RowOf(smooth, int(r)), b = RowOf(linear, int(r));
        ASSERT_EQ(a.size(), b.size()) << "row " << r;
        for (const auto& t : b) {
            EXPECT_NEAR(a.at(t.first), t.second, 1e-15) << "row " << r;
        }
    }
}
