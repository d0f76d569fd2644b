#ifndef ISUBD_TOPOLOGY_FVAR_LINEAR_H
#define ISUBD_TOPOLOGY_FVAR_LINEAR_H

namespace isubd {
namespace topology {

/// How a face-varying channel is refined where it has seams and boundaries: the modes of
/// OpenSubdiv's Sdc::Options::FVarLinearInterpolation that mean something for an
/// interpolatory scheme (docs/embedding.md).
enum class FVarLinear {
    None,        ///< the scheme everywhere: seams are boundaries of the channel (Far's default)
    CornersOnly, ///< the same for isubd's schemes: a channel's corners already end its curves
    Boundaries,  ///< linear along seams and boundaries (each boundary value a corner)
    All,         ///< linear everywhere (bilinear)
};

} // namespace topology
} // namespace isubd

#endif // ISUBD_TOPOLOGY_FVAR_LINEAR_H
