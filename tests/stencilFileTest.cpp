// The stencil file format: round trips to the last bit, and a clear error (never a crash
// or a huge allocation) for every kind of damage.

#include "isubd/io/stencilFile.h"
#include "isubd/far/refiner.h"
#include "isubd/far/stencilTableFactory.h"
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

namespace {

using isubd::far::StencilTableFactory;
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
    Written w{
        isubd::test::BuildTables(*refiner, o), refiner->GetLevel(2).GetFaceVertexIndices(), {}};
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
    Put32(b, 8, 2); // a future version, with valid checksums
    Reseal(b);
    ExpectError(b, "format version 2 is not supported");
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
