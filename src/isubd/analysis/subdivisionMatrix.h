#ifndef ISUBD_ANALYSIS_SUBDIVISION_MATRIX_H
#define ISUBD_ANALYSIS_SUBDIVISION_MATRIX_H

#include "isubd/stencils/scheme.h"

#include <complex>
#include <string>
#include <vector>

namespace isubd {
namespace analysis {

/// The spectrum of a scheme's local subdivision matrix around an interior vertex.
struct LocalSpectrum {
    int valence = 0;
    int rings = 0; ///< size of the neighbourhood: all vertices within `rings` quad rings
    /// Eigenvalues by decreasing modulus.
    std::vector<std::complex<double>> eigenvalues;

    /// Reif's necessary condition for C^1: 1 = lambda0 > lambda1 = lambda2 (real) >
    /// |lambda_k| for k > 2. Returns false and says why in `why` otherwise.
    bool SatisfiesC1Condition(std::string* why = nullptr, double tolerance = 1e-9) const;
};

/// The eigenvalues of a square matrix (row-major, size x size) by decreasing modulus
/// (Eigen's EigenSolver, double precision).
std::vector<std::complex<double>> GetEigenvaluesByModulus(const std::vector<double>& rowMajor,
                                                          int size);

/// \brief Builds the local subdivision matrix of an n x n-ary scheme around an interior vertex
/// of the given valence: the map from the vertices within `rings` quad rings of it to the
/// vertices at the same places one level finer, taken from the scheme's own stencils on a
/// larger patch (so boundary effects cannot reach it), and returns its eigenvalues
/// (Eigen's EigenSolver, double precision).
/// Throws std::invalid_argument if the two arities differ or the stencils of the
/// neighbourhood reach outside it (then `rings` is too small for the scheme).
LocalSpectrum ComputeLocalSpectrum(const stencils::Scheme& scheme, int valence, int rings = 4);

/// One warning per interior valence of the mesh (off boundaries and sharp edges, other
/// than 4) at which the scheme's local subdivision matrix fails Reif's necessary C^1
/// condition, naming the first such vertex and why; empty where every valence passes.
/// For schemes of one arity (else empty). Each distinct valence costs one local matrix.
std::vector<std::string> GetValenceWarnings(const stencils::Scheme& scheme,
                                            const topology::QuadTopology& mesh);

} // namespace analysis
} // namespace isubd

#endif // ISUBD_ANALYSIS_SUBDIVISION_MATRIX_H
