#include "isubd/far/farTopology.h"

#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

namespace isubd {
namespace far {

std::unique_ptr<OpenSubdiv::Far::TopologyRefiner>
CreateFarTopologyRefiner(const topology::MeshTopology& mesh, OpenSubdiv::Sdc::SchemeType scheme,
                         OpenSubdiv::Sdc::Options options) {
    OpenSubdiv::Far::TopologyDescriptor desc;
    desc.numVertices = mesh.numVertices;
    desc.numFaces = mesh.GetNumFaces();
    desc.numVertsPerFace = mesh.faceSizes.data();
    desc.vertIndicesPerFace = mesh.faceVertices.data();
    using Factory = OpenSubdiv::Far::TopologyRefinerFactory<OpenSubdiv::Far::TopologyDescriptor>;
    return std::unique_ptr<OpenSubdiv::Far::TopologyRefiner>(
        Factory::Create(desc, Factory::Options(scheme, options)));
}

} // namespace far
} // namespace isubd
