#include "isubd/analysis/subdivisionMatrix.h"

#include "isubd/far/refiner.h"
#include "isubd/far/stencilTableFactory.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace isubd {
namespace analysis {

namespace {

// The vertices of n quad sectors around one vertex, sector s spanning the spokes s and
// s + 1; a vertex is labelled by (sector, a, b) on the sector's grid, a along spoke s.
class StarPatch {
public:
    StarPatch(int valence, int rings)
        : _n(valence)
        , _rings(rings) {}

    // The canonical label of grid point (a, b) of sector s: the centre, a spoke, or inside.
    std::tuple<int, int, int> Label(int s, int a, int b) const {
        if (a == 0 && b == 0) {
            return {0, 0, 0};
        }
        if (a == 0) {
            return {(s + 1) % _n, b, 0};
        }
        return {s % _n, a, b};
    }

    int Id(int s, int a, int b) {
        auto key = Label(s, a, b);
        auto it = _ids.find(key);
        if (it != _ids.end()) {
            return it->second;
        }
        const int id = static_cast<int>(_ids.size());
        _ids.emplace(key, id);
        return id;
    }

    // The patch's topology (its stencils do not depend on positions).
    topology::MeshTopology Build() {
        topology::MeshTopology mesh;
        for (int s = 0; s < _n; ++s) {
            for (int a = 0; a < _rings; ++a) {
                for (int b = 0; b < _rings; ++b) {
                    mesh.faceSizes.push_back(4);
                    mesh.faceVertices.insert(
                        mesh.faceVertices.end(),
                        {Id(s, a, b), Id(s, a + 1, b), Id(s, a + 1, b + 1), Id(s, a, b + 1)});
                }
            }
        }
        mesh.numVertices = static_cast<int>(_ids.size());
        return mesh;
    }

    int GetRings() const { return _rings; }

private:
    int _n, _rings;
    std::map<std::tuple<int, int, int>, int> _ids;
};

} // namespace

std::vector<std::complex<double>> GetEigenvaluesByModulus(const std::vector<double>& rowMajor,
                                                          int size) {
    Eigen::MatrixXd matrix(size, size);
    for (int r = 0; r < size; ++r) {
        for (int c = 0; c < size; ++c) {
            matrix(r, c) = rowMajor[static_cast<std::size_t>(r) * size + c];
        }
    }
    Eigen::EigenSolver<Eigen::MatrixXd> solver(matrix, false);
    std::vector<std::complex<double>> eigenvalues;
    eigenvalues.reserve(std::size_t(size));
    for (int i = 0; i < size; ++i) {
        eigenvalues.push_back(solver.eigenvalues()[i]);
    }
    std::sort(eigenvalues.begin(), eigenvalues.end(),
              [](const std::complex<double>& x, const std::complex<double>& y) {
                  return std::abs(x) > std::abs(y);
              });
    return eigenvalues;
}

bool LocalSpectrum::SatisfiesC1Condition(std::string* why, double tolerance) const {
    auto fail = [&](const std::string& reason) {
        if (why) {
            *why = reason;
        }
        return false;
    };
    const auto& e = eigenvalues;
    if (e.size() < 4) {
        return fail("too few eigenvalues");
    }
    if (std::abs(e[0] - 1.0) > tolerance) {
        return fail("the dominant eigenvalue is not 1");
    }
    const double lambda = e[1].real();
    if (std::abs(e[1].imag()) > tolerance || std::abs(e[2].imag()) > tolerance ||
        std::abs(e[1] - e[2]) > tolerance) {
        return fail("the subdominant eigenvalue is not a real double one");
    }
    if (!(lambda < 1 - tolerance)) {
        return fail("the subdominant eigenvalue is not below 1");
    }
    if (!(std::abs(e[3]) < lambda - tolerance)) {
        std::ostringstream s;
        s << "|lambda_3| = " << std::abs(e[3]) << " is not below lambda = " << lambda;
        return fail(s.str());
    }
    return true;
}

LocalSpectrum ComputeLocalSpectrum(const stencils::Scheme& scheme, int valence, int rings) {
    if (scheme.GetArity(0) != 2 || scheme.GetArity(1) != 2) {
        throw std::invalid_argument("the local subdivision matrix is built for binary schemes");
    }
    if (valence < 3 || rings < 1) {
        throw std::invalid_argument("valence must be at least 3 and rings at least 1");
    }
    // A patch wide enough that the boundary cannot influence the neighbourhood.
    StarPatch coarse(valence, rings + 4);
    const topology::MeshTopology mesh = coarse.Build();
    std::unique_ptr<far::Refiner> refiner = far::Refiner::Create(scheme, mesh);
    refiner->RefineUniform(1);
    far::StencilTableFactory::Options options;
    options.maxLevel = 1;
    options.generateIntermediateLevels = false;
    options.generateDoubleTable = true;
    auto tables = far::StencilTableFactory::Create(*refiner, options);
    const far::StencilTableDouble& table = *tables.tableDouble;

    // The neighbourhood's vertices at both levels, indexed alike.
    StarPatch labels(valence, rings);
    std::map<std::tuple<int, int, int>, int> row;
    for (int s = 0; s < valence; ++s) {
        for (int a = 0; a <= rings; ++a) {
            for (int b = 0; b <= rings; ++b) {
                row.emplace(labels.Label(s, a, b), static_cast<int>(row.size()));
            }
        }
    }
    const int size = static_cast<int>(row.size());
    std::vector<int> coarseIndex(mesh.numVertices, -1);
    StarPatch& c = coarse; // its ids were assigned by Build()
    for (const auto& entry : row) {
        const auto [s, a, b] = entry.first;
        coarseIndex[c.Id(s, a, b)] = entry.second;
    }
    // Level-1 vertices: their home (parent face, a, b) gives their sector grid point.
    std::vector<double> matrix(static_cast<std::size_t>(size) * size, 0.0);
    const topology::QuadRefinement& refinement = refiner->GetRefinement(1);
    const int coarseRings = coarse.GetRings();
    for (int v = 0; v < table.GetNumStencils(); ++v) {
        const topology::QuadRefinement::Home& home = refinement.GetChildVertexHome(v);
        const int s = home.face / (coarseRings * coarseRings);
        const int a0 = (home.face / coarseRings) % coarseRings, b0 = home.face % coarseRings;
        const auto it = row.find(labels.Label(s, 2 * a0 + home.a, 2 * b0 + home.b));
        if (it == row.end()) {
            continue; // outside the neighbourhood
        }
        for (int k = 0; k < table.GetSizes()[v]; ++k) {
            const int offset = table.GetOffsets()[v] + k;
            const int column = coarseIndex[table.GetControlIndices()[offset]];
            if (column < 0) {
                throw std::invalid_argument(
                    "the scheme's stencils reach beyond " + std::to_string(rings) +
                    " rings; use more rings for the local subdivision matrix");
            }
            matrix[static_cast<std::size_t>(it->second) * size + column] +=
                table.GetWeights()[offset];
        }
    }
    LocalSpectrum spectrum;
    spectrum.valence = valence;
    spectrum.rings = rings;
    spectrum.eigenvalues = GetEigenvaluesByModulus(matrix, size);
    return spectrum;
}

} // namespace analysis
} // namespace isubd
