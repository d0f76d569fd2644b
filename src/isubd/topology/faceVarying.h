#ifndef ISUBD_TOPOLOGY_FACE_VARYING_H
#define ISUBD_TOPOLOGY_FACE_VARYING_H

#include "isubd/topology/fvarLinear.h"
#include "isubd/topology/meshTopology.h"

namespace isubd {
namespace topology {

/// The topology a channel is refined on: the mesh's faces over the channel's values. Crease
/// tags carry over to every value edge of a tagged edge, corner tags to every value of a
/// tagged vertex, holes stay; with FVarLinear::Boundaries every value on a boundary of the
/// channel is a corner, so that its boundary curves are polylines. A value that repeats in a
/// face whose vertices do not (a face collapsed in UV space, e.g. every corner on one value)
/// gets a copy per repeat, so that the channel keeps the vertices' faces: copy i is value
/// channel.numValues + i, and (*copyOf)[i] the value it copies. \pre ValidateTopology and
/// CollapseRepeatedVertices passed, and `channel` names one of mesh.fvarChannels.
MeshTopology GetChannelTopology(const MeshTopology& mesh, int channel, FVarLinear mode,
                                std::vector<int>* copyOf = nullptr);

} // namespace topology
} // namespace isubd

#endif // ISUBD_TOPOLOGY_FACE_VARYING_H
