// Kobbelt's rules and the ternary 4-point rules from the renderer headers alone: a cube
// refined through a stencil table and Osd::CpuEvaluator. Exits non-zero when a count or an
// interpolated vertex is wrong (independent facts: Euler's formula on the refined sphere,
// and the old vertices staying where they are).
#include <isubd/far/refiner.h>
#include <isubd/far/stencilTableFactory.h>
#include <isubd/stencils/kobbelt.h>
#include <isubd/stencils/lagrangeFourPoint.h>

#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/osd/cpuEvaluator.h>
#include <opensubdiv/osd/cpuVertexBuffer.h>

#include <memory>

#include <cstdio>

using namespace OpenSubdiv;

namespace {

const float kCube[8][3] = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1},
                           {0, 1, 0}, {1, 1, 0}, {0, 0, 0}, {1, 0, 0}};
const int kVertsPerFace[6] = {4, 4, 4, 4, 4, 4};
const int kFaceVerts[24] = {0, 1, 3, 2, 2, 3, 5, 4, 4, 5, 7, 6, 6, 7, 1, 0, 1, 7, 5, 3, 6, 0, 2, 4};

// Refines the cube `levels` times with `scheme`; 0 when the result has `faces` faces, as many
// vertices as Euler's formula gives for a closed quad mesh (F + 2), and vertices 0..7 equal to
// the control points.
int Check(const isubd::stencils::Scheme& scheme, int levels, int faces) {
    Far::TopologyDescriptor desc;
    desc.numVertices = 8;
    desc.numFaces = 6;
    desc.numVertsPerFace = kVertsPerFace;
    desc.vertIndicesPerFace = kFaceVerts;
    auto refiner = isubd::far::Refiner::Create(scheme, desc);
    refiner->RefineUniform(levels); // for the faces; the table factory takes it const
    isubd::far::StencilTableFactory::Options options;
    options.maxLevel = levels;
    options.generateIntermediateLevels = false;
    auto tables = isubd::far::StencilTableFactory::Create(*refiner, options);
    const int n = tables.table->GetNumStencils();
    std::unique_ptr<Osd::CpuVertexBuffer> src(Osd::CpuVertexBuffer::Create(3, 8)),
        dst(Osd::CpuVertexBuffer::Create(3, n));
    src->UpdateData(&kCube[0][0], 0, 8);
    const Osd::BufferDescriptor desc3(0, 3, 3);
    Osd::CpuEvaluator::EvalStencils(src.get(), desc3, dst.get(), desc3, tables.table.get());
    const float* out = dst->BindCpuBuffer();
    const int emitted = static_cast<int>(refiner->GetLevel(levels).GetEmittedFaceVertices().size());
    if (emitted != 4 * faces || n != faces + 2) {
        std::printf("%s: %d stencils and %d face corners, expected %d and %d\n",
                    scheme.GetName().c_str(), n, emitted, faces + 2, 4 * faces);
        return 1;
    }
    for (int v = 0; v < 8; ++v) {
        for (int k = 0; k < 3; ++k) {
            if (out[3 * v + k] != kCube[v][k]) {
                std::printf("%s: vertex %d moved\n", scheme.GetName().c_str(), v);
                return 1;
            }
        }
    }
    std::printf("%s: %d vertices, %d faces\n", scheme.GetName().c_str(), n, faces);
    return 0;
}

} // namespace

int main() {
    // Kobbelt: 4 faces per face per level; the ternary rules: 9.
    return Check(isubd::stencils::Kobbelt(1.0), 2, 6 * 16) |
           Check(isubd::stencils::LagrangeFourPoint(3, 3), 1, 6 * 9);
}
