#include "isubd/analysis/subdivisionMatrix.h"

#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/stencils/starPatch.h"
#include "isubd/topology/quadTopology.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace isubd {
namespace analysis {

using stencils::StarPatch;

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
    const int n = scheme.GetArity(0);
    if (scheme.GetArity(1) != n) {
        throw std::invalid_argument("the local subdivision matrix is built for schemes of one "
                                    "arity");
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
    const topology::QuadRefinement& refinement =
        far::internal::RefinerAccess::GetRefinement(*refiner, 1);
    const int coarseRings = coarse.GetRings();
    for (int v = 0; v < table.GetNumStencils(); ++v) {
        const topology::QuadRefinement::Home home = refinement.GetChildVertexHome(v);
        const int s = home.face / (coarseRings * coarseRings);
        const int a0 = (home.face / coarseRings) % coarseRings, b0 = home.face % coarseRings;
        const auto it = row.find(labels.Label(s, n * a0 + home.a, n * b0 + home.b));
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

std::vector<std::string> GetValenceWarnings(const stencils::Scheme& scheme,
                                            const topology::QuadTopology& mesh) {
    std::vector<std::string> warnings;
    if (scheme.GetArity(0) != scheme.GetArity(1)) {
        return warnings;
    }
    std::map<int, int> firstVertex; // valence -> its first smooth interior vertex
    for (int v = 0; v < mesh.GetNumVertices(); ++v) {
        const int valence = mesh.GetNumVertexFaces(v);
        if (valence < 3 || valence == 4 || mesh.IsVertexBoundary(v)) {
            continue;
        }
        bool smooth = true;
        for (int i = 0; i < mesh.GetNumVertexEdges(v); ++i) {
            smooth = smooth && !(mesh.GetEdgeSharpness(mesh.GetVertexEdge(v, i)) > 0.0f);
        }
        if (smooth) {
            firstVertex.emplace(valence, v);
        }
    }
    for (const auto& [valence, v] : firstVertex) {
        std::string why;
        if (!ComputeLocalSpectrum(scheme, valence).SatisfiesC1Condition(&why)) {
            warnings.push_back("vertex " + std::to_string(v) + " of valence " +
                               std::to_string(valence) + ": " + scheme.GetName() +
                               " fails the necessary C^1 condition there (" + why + ")");
        }
    }
    return warnings;
}

} // namespace analysis
} // namespace isubd
