// The stencil file format: round trips to the last bit, and a clear error (never a crash
// or a huge allocation) for every kind of damage.

#include "isubd/io/stencilFile.h"
#include "isubd/far/refiner.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/polygonMesh.h"
#include "isubd/io/shapes.h"
#include "isubd/osd/evaluator.h"
#include "isubd/stencils/kobbelt.h"
#include "isubd/stencils/scheme.h"

#include "testHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

using isubd::far::internal::RefinerAccess;

namespace {

using isubd::far::Refiner;
using isubd::far::StencilTableFactory;
using isubd::test::Asset;
using isubd::test::Point3d;
using isubd_reader::StencilFile;

std::vector<unsigned char> Slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), {});
}

std::string Temp(const std::string& name) {
    return ::testing::TempDir() + "isubd-stencil-" + std::to_string(getpid()) + "-" + name;
}

// A small table of each layout, written and read back as bytes.
struct Written {
    StencilTableFactory::Result tables;
    std::vector<int> faces;
    std::vector<unsigned char> bytes;
};

Written Write(bool perLevel, bool controlVerts, bool isDouble, const std::string& scheme) {
    auto s = isubd::test::CreateScheme(scheme, scheme == "lagrange" ? 3 : 2);
    auto refiner = isubd::far::Refiner::Create(
        *s, (scheme == "lagrange" ? isubd::io::CreateGrid(3, 2) : isubd::io::CreateTorus(4, 3))
                .topology);
    StencilTableFactory::Options o;
    o.maxLevel = 2;
    o.generateIntermediateLevels = perLevel;
    o.factorizeIntermediateLevels = !perLevel;
    o.generateControlVerts = controlVerts;
    o.generateDoubleTable = true;
    Written w{isubd::test::BuildTables(*refiner, o),
              RefinerAccess::GetLevel(*refiner, 2).GetFaceVertexIndices(),
              {}};
    isubd::io::StencilFileContents contents;
    contents.metadataJson = "{\"scheme\": \"" + s->GetName() + "\"}";
    contents.lastLevelFaces = &w.faces;
    const std::string path = Temp("t.isst");
    if (isDouble) {
        isubd::io::WriteStencilFile(path, *w.tables.tableDouble, contents);
    } else {
        isubd::io::WriteStencilFile(path, *w.tables.table, contents);
    }
    w.bytes = Slurp(path);
    std::remove(path.c_str());
    return w;
}

// A table with a uv channel: assets/uv-seam.obj (a seam down the middle, a crease), Kobbelt,
// 2 levels, every vertex and value of the last level (no twins here).
struct WrittenUv {
    StencilTableFactory::Result vertices, uvs;
    std::vector<int> faces, faceValues;
    std::vector<Point3d> uvControl;
    std::vector<unsigned char> bytes;
};

StencilTableFactory::Options Layout(bool perLevel) {
    StencilTableFactory::Options o;
    o.maxLevel = 2;
    o.generateIntermediateLevels = perLevel;
    o.factorizeIntermediateLevels = !perLevel;
    o.generateDoubleTable = true;
    return o;
}

WrittenUv WriteUv(bool perLevel, bool isDouble) {
    const isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset("uv-seam.obj"));
    const isubd::stencils::Kobbelt scheme(1.0);
    auto refiner = Refiner::Create(scheme, mesh.topology);
    auto uvRefiner =
        Refiner::CreateFaceVarying(scheme, mesh.topology, 0, isubd::topology::FVarLinear::None);
    WrittenUv w;
    w.vertices = isubd::test::BuildTables(*refiner, Layout(perLevel));
    w.uvs = isubd::test::BuildTables(*uvRefiner, Layout(perLevel));
    w.faces = RefinerAccess::GetLevel(*refiner, 2).GetFaceVertexIndices();
    w.faceValues = RefinerAccess::GetLevel(*uvRefiner, 2).GetFaceVertexIndices();
    for (const auto& uv : mesh.uvs) {
        w.uvControl.push_back({{uv[0], uv[1], 0.0}});
    }
    isubd::io::StencilFileContents contents;
    contents.lastLevelFaces = &w.faces;
    const std::string path = Temp("uv.isst");
    if (isDouble) {
        isubd::io::WriteStencilFile(path, *w.vertices.tableDouble, contents,
                                    {{"uv", w.uvs.tableDouble.get(), &w.faceValues}});
    } else {
        isubd::io::WriteStencilFile(path, *w.vertices.table, contents,
                                    {{"uv", w.uvs.table.get(), &w.faceValues}});
    }
    w.bytes = Slurp(path);
    std::remove(path.c_str());
    return w;
}

// Where the channels section starts: after the version-1 sections of `f`.
std::size_t ChannelsAt(const StencilFile& f) {
    const std::size_t weightBytes = f.IsDouble() ? 8 : 4;
    return 64 + 4 + f.metadata.size() + 12 * f.levels.size() + 8 * std::size_t(f.numStencils) +
           (4 + weightBytes) * std::size_t(f.numWeights) +
           (f.faceVertices.empty() ? 0 : 4 + 4 * f.faceVertices.size());
}

bool Read(const std::vector<unsigned char>& bytes, StencilFile& f, std::string& error) {
    return isubd_reader::ReadStencilMemory(bytes.data(), bytes.size(), f, error);
}

// Makes both checksums right again after a deliberate change, so that the reader's other
// checks are what is tested.
void Reseal(std::vector<unsigned char>& b) {
    const std::uint64_t payload = isubd_reader::Fnv1a64(b.data() + 64, b.size() - 64);
    for (int i = 0; i < 8; ++i) {
        b[32 + i] = static_cast<unsigned char>(payload >> (8 * i));
    }
    const std::uint32_t header = isubd_reader::Fnv1a32(b.data(), 60);
    for (int i = 0; i < 4; ++i) {
        b[60 + i] = static_cast<unsigned char>(header >> (8 * i));
    }
}

void Put32(std::vector<unsigned char>& b, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) {
        b[at + i] = static_cast<unsigned char>(v >> (8 * i));
    }
}

void ExpectError(const std::vector<unsigned char>& bytes, const std::string& needle) {
    StencilFile f;
    std::string error;
    EXPECT_FALSE(Read(bytes, f, error)) << needle;
    EXPECT_NE(error.find(needle), std::string::npos) << error;
}

} // namespace

TEST(StencilFile, RoundTripsToTheLastBit) {
    for (const char* scheme : {"lagrange", "kobbelt"}) {
        for (bool perLevel : {false, true}) {
            for (bool controlVerts : {false, true}) {
                for (bool isDouble : {false, true}) {
                    Written w = Write(perLevel, controlVerts, isDouble, scheme);
                    StencilFile f;
                    std::string error;
                    ASSERT_TRUE(Read(w.bytes, f, error)) << error;
                    EXPECT_EQ(f.faceVertices,
                              std::vector<std::uint32_t>(w.faces.begin(), w.faces.end()));
                    EXPECT_NE(f.metadata.find(scheme), std::string::npos);
                    auto loaded = isubd::io::ToStencilTables(f);
                    const auto& original = *w.tables.table;
                    const auto& table = *loaded.table;
                    ASSERT_EQ(table.GetNumStencils(), original.GetNumStencils());
                    EXPECT_EQ(table.GetSizes(), original.GetSizes());
                    EXPECT_EQ(table.GetOffsets(), original.GetOffsets());
                    EXPECT_EQ(table.GetControlIndices(), original.GetControlIndices());
                    EXPECT_EQ(table.GetLayout().levelBegin, original.GetLayout().levelBegin);
                    EXPECT_EQ(table.GetLayout().factorized, original.GetLayout().factorized);
                    if (isDouble) {
                        EXPECT_EQ(loaded.tableDouble->GetWeights(),
                                  w.tables.tableDouble->GetWeights());
                    } else {
                        EXPECT_EQ(table.GetWeights(),
                                  std::vector<float>(original.GetWeights().begin(),
                                                     original.GetWeights().begin() +
                                                         original.GetNumWeights()));
                    }
                    // Evaluating the rebuilt table gives the same bits as the original.
                    std::vector<float> control(3 * original.GetNumControlVertices());
                    for (std::size_t i = 0; i < control.size(); ++i) {
                        control[i] = static_cast<float>(std::sin(0.37 * i));
                    }
                    const isubd::far::StencilTable& same = isDouble ? *loaded.table : table;
                    auto a = isubd::osd::EvaluateStencils(
                        original, isubd::osd::EvaluatorKind::OsdCpu, control);
                    auto b = isubd::osd::EvaluateStencils(same, isubd::osd::EvaluatorKind::OsdCpu,
                                                          control);
                    EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(float)))
                        << scheme << perLevel << controlVerts << isDouble;
                    // The reader's own loop agrees with Osd.
                    std::vector<float> c(3 * static_cast<std::size_t>(f.numStencils));
                    isubd_reader::ApplyStencils(f, control.data(), 3, c.data());
                    for (std::size_t i = 0; i < c.size(); ++i) {
                        ASSERT_NEAR(c[i], a[i], 1e-5) << i;
                    }
                }
            }
        }
    }
}

TEST(StencilFile, TruncationsAreReportedNeverCrash) {
    Written w = Write(true, true, false, "kobbelt");
    for (std::size_t n = 0; n < w.bytes.size(); n += (n < 200 ? 1 : 97)) {
        std::vector<unsigned char> cut(w.bytes.begin(), w.bytes.begin() + n);
        StencilFile f;
        std::string error;
        ASSERT_FALSE(Read(cut, f, error)) << n;
        EXPECT_FALSE(error.empty());
    }
    ExpectError(std::vector<unsigned char>(w.bytes.begin(), w.bytes.begin() + 10), "truncated");
    std::vector<unsigned char> longer = w.bytes;
    longer.push_back(0);
    ExpectError(longer, "trailing bytes");
}

TEST(StencilFile, EverySingleByteCorruptionOfTheHeaderIsCaught) {
    Written w = Write(false, false, false, "lagrange");
    for (std::size_t i = 0; i < isubd_reader::kHeaderSize; ++i) {
        for (unsigned char flip : {0x01, 0x80, 0xFF}) {
            std::vector<unsigned char> bad = w.bytes;
            bad[i] ^= flip;
            StencilFile f;
            std::string error;
            ASSERT_FALSE(Read(bad, f, error)) << "byte " << i;
            EXPECT_FALSE(error.empty());
        }
    }
    // And in the payload, the checksum.
    std::vector<unsigned char> bad = w.bytes;
    bad[bad.size() / 2] ^= 0x10;
    ExpectError(bad, "payload checksum mismatch");
}

TEST(StencilFile, MagicVersionIndicesAndAbsurdCounts) {
    Written w = Write(false, false, false, "lagrange");
    std::vector<unsigned char> b = w.bytes;
    b[0] = 'X';
    ExpectError(b, "bad magic");
    b = w.bytes;
    Put32(b, 8, 3); // a future version, with valid checksums
    Reseal(b);
    ExpectError(b, "format version 3 is not supported");
    // An index out of range: the first index of the first stencil.
    StencilFile f;
    std::string error;
    ASSERT_TRUE(Read(w.bytes, f, error));
    const std::size_t firstIndex = 64 + 4 + f.metadata.size() + 12 * f.levels.size() +
                                   8 * static_cast<std::size_t>(f.numStencils);
    b = w.bytes;
    Put32(b, firstIndex, f.numControlVertices + 5);
    Reseal(b);
    ExpectError(b, "source index");
    // Counts that would ask for absurd memory or overflow.
    b = w.bytes;
    Put32(b, 48, 0xFFFFFFFFu); // numWeights low word
    Put32(b, 52, 0x0FFFFFFFu); // numWeights high word
    Reseal(b);
    ExpectError(b, "counts exceed the file's size");
    b = w.bytes;
    Put32(b, 44, 0xFFFFFFF0u); // numStencils
    Reseal(b);
    ExpectError(b, "counts exceed the file's size");
    b = w.bytes;
    Put32(b, 56, 0x7FFFFFFFu); // numLevels
    Reseal(b);
    ExpectError(b, "counts exceed the file's size");
}

TEST(StencilFile, RoundTripsAUvChannelInBothPrecisionsAndLayouts) {
    for (bool perLevel : {false, true}) {
        for (bool isDouble : {false, true}) {
            WrittenUv w = WriteUv(perLevel, isDouble);
            StencilFile f;
            std::string error;
            ASSERT_TRUE(Read(w.bytes, f, error)) << error;
            EXPECT_EQ(f.version, 2u);
            ASSERT_EQ(f.channels.size(), 1u);
            const isubd_reader::FVarChannel* c = f.FindChannel("uv");
            ASSERT_EQ(c, &f.channels[0]);
            EXPECT_EQ(f.FindChannel("normal"), nullptr);
            // uv-seam.obj: 11 texture coordinates on two islands of 1 x 2 faces, so 2 levels
            // hold two 5 x 9 grids of values (value 9, where the islands touch at a point,
            // is in both: a twin, which a mesh emits once).
            EXPECT_EQ(c->numControlVertices, 11u);
            EXPECT_EQ(c->GetNumLastLevel(), 2u * 5 * 9) << perLevel;
            EXPECT_EQ(c->faceValues,
                      std::vector<std::uint32_t>(w.faceValues.begin(), w.faceValues.end()));
            EXPECT_EQ(c->faceValues.size(), f.faceVertices.size());
            // The channel's table, as the factory built it, to the last bit.
            auto loaded = isubd::io::ToStencilTables(*c);
            const auto& original = *w.uvs.table;
            EXPECT_EQ(loaded.table->GetSizes(), original.GetSizes());
            EXPECT_EQ(loaded.table->GetOffsets(), original.GetOffsets());
            EXPECT_EQ(loaded.table->GetControlIndices(), original.GetControlIndices());
            EXPECT_EQ(loaded.table->GetLayout().levelBegin, original.GetLayout().levelBegin);
            if (isDouble) {
                EXPECT_EQ(c->weightsDouble,
                          std::vector<double>(w.uvs.tableDouble->GetWeights().begin(),
                                              w.uvs.tableDouble->GetWeights().begin() +
                                                  w.uvs.tableDouble->GetNumWeights()));
            } else {
                EXPECT_EQ(c->weightsFloat, std::vector<float>(original.GetWeights().begin(),
                                                              original.GetWeights().begin() +
                                                                  original.GetNumWeights()));
            }
            // Applied by the reader's loop, the channel gives the values the scheme's rules
            // give the texture coordinates directly (no table).
            const isubd::io::PolygonMesh mesh = isubd::io::ReadMesh(Asset("uv-seam.obj"));
            auto direct = Refiner::CreateFaceVarying(isubd::stencils::Kobbelt(1.0), mesh.topology,
                                                     0, isubd::topology::FVarLinear::None);
            direct->RefineUniform(2);
            const std::vector<Point3d> expected =
                isubd::test::RefineDirect(*direct, w.uvControl, 2);
            std::vector<float> control;
            for (const Point3d& p : w.uvControl) {
                control.insert(control.end(), {float(p[0]), float(p[1])});
            }
            std::vector<float> values(2 * std::size_t(c->numStencils));
            isubd_reader::ApplyStencils(*c, control.data(), 2, values.data());
            ASSERT_EQ(expected.size(), c->GetNumLastLevel());
            for (std::size_t i = 0; i < expected.size(); ++i) {
                const std::size_t at = 2 * (c->GetLastLevelBegin() + i);
                ASSERT_NEAR(values[at], expected[i][0], 2e-7) << i;
                ASSERT_NEAR(values[at + 1], expected[i][1], 2e-7) << i;
            }
            // The islands' corners are kept (interpolation): vt 5, (0.6, 0), among them.
            bool found = false;
            for (const Point3d& value : expected) {
                found = found || (value[0] == 0.6 && value[1] == 0.0);
            }
            EXPECT_TRUE(found);
        }
    }
}

// Files written by the version-1 writer (tests/data/README.md) read as they did, and hold the
// tables the factory builds today.
TEST(StencilFile, ReadsVersionOneFilesOfTheOldWriter) {
    struct Case {
        const char* file;
        bool perLevel, isDouble;
    };
    for (const Case& k : {Case{"v1-grid-factorized-float.isst", false, false},
                          Case{"v1-cube-per-level-double.isst", true, true}}) {
        const std::string path = std::string(ISUBD_TEST_DATA) + "/" + k.file;
        StencilFile f;
        std::string error;
        ASSERT_TRUE(isubd_reader::ReadStencilFile(path.c_str(), f, error)) << error;
        EXPECT_EQ(f.version, 1u);
        EXPECT_TRUE(f.channels.empty());
        const isubd::io::PolygonMesh mesh =
            k.perLevel ? isubd::io::ReadMesh(Asset("cube.obj")) : isubd::io::CreateGrid(2, 1);
        auto scheme = isubd::test::CreateScheme(k.perLevel ? "kobbelt" : "lagrange");
        auto refiner = Refiner::Create(*scheme, mesh.topology);
        StencilTableFactory::Options o = Layout(k.perLevel);
        o.maxLevel = 1;
        const auto tables = isubd::test::BuildTables(*refiner, o);
        const auto& table = *tables.tableDouble;
        EXPECT_EQ(f.numControlVertices, mesh.points.size());
        ASSERT_EQ(f.numStencils, std::uint32_t(table.GetNumStencils())) << k.file;
        EXPECT_EQ(std::vector<int>(f.sizes.begin(), f.sizes.end()), table.GetSizes());
        EXPECT_EQ(std::vector<int>(f.offsets.begin(), f.offsets.end()), table.GetOffsets());
        EXPECT_EQ(isubd::io::ToStencilTables(f).table->GetControlIndices(),
                  table.GetControlIndices());
        for (std::size_t i = 0; i < f.numWeights; ++i) {
            const double w = table.GetWeights()[i];
            ASSERT_EQ(f.GetWeight(i), k.isDouble ? w : double(float(w))) << i;
        }
        EXPECT_EQ(std::vector<int>(f.faceVertices.begin(), f.faceVertices.end()),
                  RefinerAccess::GetLevel(*refiner, 1).GetEmittedFaceVertices());
        // A version-1 file has no channels section: bytes after its faces are refused.
        std::vector<unsigned char> longer = Slurp(path);
        longer.insert(longer.end(), 4, 0);
        Put32(longer, 24, std::uint32_t(longer.size() - 64)); // payload size, low word
        Reseal(longer);
        ExpectError(longer, "unexpected bytes after the last section");
    }
}

TEST(StencilFile, ChannelTruncationsAndCorruptionsAreReported) {
    WrittenUv w = WriteUv(false, false);
    StencilFile f;
    std::string error;
    ASSERT_TRUE(Read(w.bytes, f, error)) << error;
    const std::size_t at = ChannelsAt(f);
    ASSERT_LT(at, w.bytes.size());
    // Every cut inside the channels section, the header made to agree with it.
    for (std::size_t n = at; n < w.bytes.size(); n += (n < at + 200 ? 1 : 13)) {
        std::vector<unsigned char> cut(w.bytes.begin(), w.bytes.begin() + n);
        Put32(cut, 24, std::uint32_t(n - 64));
        Reseal(cut);
        StencilFile g;
        ASSERT_FALSE(Read(cut, g, error)) << n;
        EXPECT_FALSE(error.empty());
    }
    // The section: u32 count, u32 name size, "uv", u32 numControlValues, u32 numStencils,
    // u64 numWeights, u32 numLevels, then the arrays.
    const isubd_reader::FVarChannel& c = f.channels[0];
    const std::size_t counts = at + 4 + 4 + 2, levels = counts + 20;
    const std::size_t offsets = levels + 12 * c.levels.size() + 4 * std::size_t(c.numStencils);
    const std::size_t indices = offsets + 4 * std::size_t(c.numStencils);
    const std::size_t faceValues = indices + 8 * std::size_t(c.numWeights);
    auto corrupt = [&](std::size_t byte, std::uint32_t value, const std::string& needle) {
        std::vector<unsigned char> b = w.bytes;
        Put32(b, byte, value);
        Reseal(b);
        ExpectError(b, needle);
    };
    corrupt(at, 0x7FFFFFFFu, "truncated or corrupted channel count");
    corrupt(at, 2u, "channel 1: truncated name or counts");
    corrupt(at + 4, 0u, "channel 0: no name");
    corrupt(at + 4, 0xFFFFu, "channel 0: truncated name or counts");
    corrupt(counts + 4, 0xFFFFFFF0u, "channel 0 ('uv'): counts exceed the file's size");
    corrupt(counts + 8, 0xFFFFFFFFu, "channel 0 ('uv'): counts exceed the file's size");
    corrupt(counts + 16, 5u, "channel 0 ('uv'): level range");
    corrupt(levels + 8, c.numStencils + 1, "channel 0 ('uv'): level range 0 is out of order");
    corrupt(offsets + 4, 7u, "channel 0 ('uv'): stencil 1 has a bad offset");
    corrupt(indices, c.numControlVertices, "channel 0 ('uv'): stencil 0: source index 11");
    corrupt(faceValues + 8, c.GetNumLastLevel(),
            "channel 0 ('uv'): a face names value " + std::to_string(c.GetNumLastLevel()));
    // A future version is refused with its number.
    corrupt(8, 3u, "format version 3 is not supported (this reader reads versions 1 to 2)");
}
