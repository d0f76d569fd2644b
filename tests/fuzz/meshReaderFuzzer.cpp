// libFuzzer target for the mesh path a user's file takes: the bytes are read as a mesh
// (OBJ with `t crease`/`t corner` tags through isubd's reader, OFF and PLY through
// OpenMesh, picked by the first bytes as a file's extension would), validated, and handed
// to each scheme's refiner; small meshes are also refined one level into a stencil table.
// Any input must give a mesh or a one-line error (std::exception), never a crash, a hang or
// a huge allocation. Run by scripts/fuzz.sh; tests/fuzz/regressionDriver.cpp replays the
// checked-in inputs through this same function in the ordinary builds.

#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/stencils/scheme.h"
#include "isubd/stencils/schemeRegistry.h"

#include "../testHelpers.h"

#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <sstream>
#include <string>

using isubd::far::internal::RefinerAccess;

namespace {

// OFF and PLY files open with their format's name; anything else is read as OBJ.
std::string SniffFormat(const std::string& bytes) {
    const std::string head = bytes.substr(0, 8);
    if (head.compare(0, 3, "ply") == 0) {
        return "ply";
    }
    if (head.find("OFF") != std::string::npos) {
        return "off";
    }
    return "obj";
}

// Refines one level; kept to small meshes so that each input stays fast.
void TryScheme(const isubd::stencils::SchemeOptions& options, const isubd::io::PolygonMesh& mesh) {
    std::unique_ptr<isubd::stencils::Scheme> scheme = isubd::stencils::CreateScheme(options);
    std::vector<std::string> warnings;
    std::unique_ptr<isubd::far::Refiner> refiner =
        isubd::far::Refiner::Create(*scheme, mesh.topology, &warnings);
    if (RefinerAccess::GetLevel(*refiner, 0).GetNumFaces() > 256) {
        return;
    }
    isubd::far::StencilTableFactory::Options factory;
    factory.maxLevel = 1;
    factory.memoryLimit = std::uint64_t(64) << 20;
    isubd::test::BuildTables(*refiner, factory);
    // Texture coordinates: refined on their own topology, one level.
    if (!mesh.topology.fvarChannels.empty()) {
        auto uvs = isubd::far::Refiner::CreateFaceVarying(*scheme, mesh.topology, 0,
                                                          isubd::topology::FVarLinear::None);
        isubd::test::BuildTables(*uvs, factory);
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    isubd::io::PolygonMesh mesh;
    try {
        std::istringstream in(bytes);
        std::vector<std::string> warnings;
        mesh = isubd::io::ReadMesh(in, SniffFormat(bytes), "fuzz-input", &warnings);
    } catch (const std::exception&) {
        return 0; // refused with a message: the expected outcome for most inputs
    }
    isubd::stencils::SchemeOptions kobbelt;
    kobbelt.name = "kobbelt";
    isubd::stencils::SchemeOptions lagrange; // binary 4-point, on regular grids only
    for (const isubd::stencils::SchemeOptions* options : {&kobbelt, &lagrange}) {
        try {
            TryScheme(*options, mesh);
        } catch (const std::exception&) {
        }
    }
    return 0;
}
