#ifndef ISUBD_FAR_FAR_TOPOLOGY_H
#define ISUBD_FAR_FAR_TOPOLOGY_H

#include "isubd/topology/meshTopology.h"

#include <opensubdiv/far/topologyRefiner.h>
#include <opensubdiv/sdc/options.h>
#include <opensubdiv/sdc/types.h>

#include <memory>

namespace isubd {
namespace far {

/// An OpenSubdiv Far::TopologyRefiner for the same polygon mesh topology (e.g. to compare isubd's
/// tables with OpenSubdiv's own schemes, or to refine with Catmull-Clark side by side).
/// Tags are not passed on. Returns null if Far refuses the mesh.
std::unique_ptr<OpenSubdiv::Far::TopologyRefiner>
CreateFarTopologyRefiner(const topology::MeshTopology& mesh, OpenSubdiv::Sdc::SchemeType scheme,
                         OpenSubdiv::Sdc::Options options = OpenSubdiv::Sdc::Options());

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_FAR_TOPOLOGY_H
