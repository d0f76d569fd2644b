// Mesh reading from memory, and the header checks that keep OpenMesh from hanging on or
// over-allocating for a malformed PLY or OFF file (inputs the mesh fuzzer found).

#include "isubd/io/meshIO.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace {

isubd::io::PolygonMesh Read(const std::string& bytes, const std::string& format) {
    std::istringstream in(bytes);
    return isubd::io::ReadMesh(in, format, "mem");
}

// The message of the error reading `bytes` raises ("" if none).
std::string ReadError(const std::string& bytes, const std::string& format) {
    try {
        Read(bytes, format);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

const char* const kTrianglePly = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                 "property float y\nproperty float z\nelement face 1\n"
                                 "property list uchar int vertex_indices\nend_header\n"
                                 "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

// A binary little-endian PLY triangle (0,0,0), (1,0,0), (0,1,0), with `beforeEnd` before
// its end_header line and every header line ended by `newline`.
std::string BinaryTrianglePly(const std::string& beforeEnd, const std::string& newline) {
    std::string ply = "ply" + newline + "format binary_little_endian 1.0" + newline +
                      "element vertex 3" + newline + "property float x" + newline +
                      "property float y" + newline + "property float z" + newline +
                      "element face 1" + newline + "property list uchar int vertex_indices" +
                      newline + beforeEnd + "end_header" + newline;
    const float coords[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    ply.append(reinterpret_cast<const char*>(coords), sizeof coords); // little endian here
    const std::int32_t face[3] = {0, 1, 2};
    ply += char(3);
    ply.append(reinterpret_cast<const char*>(face), sizeof face);
    return ply;
}

// The triangle (0,0,0), (0.25,0,0), (0,1,0) with double coordinates and a uint16 list count.
std::string BinaryDoublePly() {
    std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                      "property double x\nproperty double y\nproperty double z\n"
                      "element face 1\nproperty list uint16 uint vertex_indices\nend_header\n";
    const double coords[9] = {0, 0, 0, 0.25, 0, 0, 0, 1, 0};
    ply.append(reinterpret_cast<const char*>(coords), sizeof coords);
    const std::uint16_t three = 3;
    const std::uint32_t face[3] = {0, 1, 2};
    ply.append(reinterpret_cast<const char*>(&three), sizeof three);
    ply.append(reinterpret_cast<const char*>(face), sizeof face);
    return ply;
}

// kTrianglePly with a double `red` on each vertex, 0.5.
std::string AsciiDoubleColourPly() {
    std::string ply = kTrianglePly;
    ply.replace(ply.find("element face"), 0, "property double red\n");
    for (const char* row : {"0 0 0\n", "1 0 0\n", "0 1 0\n"}) {
        ply.replace(ply.find(row), 5, std::string(row, 5) + " 0.5");
    }
    return ply;
}

} // namespace

TEST(MeshReader, ReadsEachFormatFromMemory) {
    const auto obj = Read("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt crease 2/1/0 0 1 2.5\n", "obj");
    EXPECT_EQ(obj.points.size(), 3u);
    EXPECT_EQ(obj.topology.numVertices, 3);
    ASSERT_EQ(obj.topology.tags.creases.size(), 1u);
    EXPECT_EQ(obj.topology.tags.creases[0].sharpness, 2.5);
    const auto ply = Read(kTrianglePly, "ply");
    EXPECT_EQ(ply.points.size(), 3u);
    EXPECT_EQ(ply.topology.numVertices, 3);
    EXPECT_EQ(ply.topology.faceVertices, (std::vector<int>{0, 1, 2}));
    const auto off = Read("OFF\n\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "off");
    EXPECT_EQ(off.points[1][0], 1.0);
    EXPECT_EQ(off.topology.numVertices, 3);
    EXPECT_EQ(off.topology.faceSizes, (std::vector<int>{3}));
    // OpenMesh reads the counts from the line after "OFF": the second line's are checked.
    EXPECT_EQ(ReadError("OFF 3 1 0\n3000000000 1 0\n0 0 0\n", "off"),
              "mem:2: the OFF header announces 3000000000 vertices and 1 faces, but only 6 bytes "
              "follow it");
}

TEST(MeshReader, RefusesMalformedPlyHeaderNamingTheLine) {
    // OpenMesh 9 loops for ever on this element line (fuzzer input).
    std::string bad = kTrianglePly;
    bad.replace(bad.find("element vertex 3"), 16, "element v: value 3");
    EXPECT_EQ(ReadError(bad, "ply"), "mem:3: not a PLY header line: 'element v: value 3'");
    EXPECT_EQ(ReadError("ply\nformat ascii 1.0\nelement vertex 3\n", "ply"),
              "mem:4: the header ends before 'end_header'");
}

TEST(MeshReader, RefusesCountsTheFileCannotHold) {
    std::string big = kTrianglePly;
    big.replace(big.find("vertex 3"), 8, "vertex 3000000000");
    EXPECT_EQ(ReadError(big, "ply"),
              "mem:9: the PLY header announces 3000000001 elements, but only 26 bytes follow it");
    EXPECT_EQ(ReadError("OFF\n2000000000 1 0\n0 0 0\n", "off"),
              "mem:2: the OFF header announces 2000000000 vertices and 1 faces, but only 6 bytes "
              "follow it");
    EXPECT_EQ(ReadError("OFF\n# comment\n3 1 0\n", "off"), "mem:2: bad OFF count '#'");
    EXPECT_EQ(ReadError("OFF BINARY\n", "off"),
              "mem:1: binary OFF is not supported; write ASCII OFF, or PLY");
}

TEST(MeshReader, RefusesTagCountsBeyondTheLine) {
    // Claimed 2e8 vertex indices on a 30-byte line: sized 1.6 GB and took 8 s before.
    EXPECT_EQ(
        ReadError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt crease 200000000/1/0 0 1 1\n", "obj"),
        "mem:5: tag 'crease 200000000/1/0' has 3 values, fewer than its counts say");
}

TEST(MeshReader, RefusesMalformedOffBodyNamingTheLine) {
    // Fuzzer input: a number with two points made OpenMesh read a stray token as a face's
    // vertex count and then hundreds of millions of indices (seconds under ASan).
    EXPECT_EQ(ReadError("OFF\n3 1 0\n0 0 0\n1 0 0.090.03\n0 1 0\n3 0 1 2\n", "off"),
              "mem:4: vertex 1: expected 3 numbers (coordinates)");
    EXPECT_EQ(ReadError("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n300000 0 1 2\n", "off"),
              "mem:6: face 0: expected its vertex count and that many vertex indices on one line");
    EXPECT_EQ(ReadError("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "off"),
              "mem:6: face 0: vertex index '3' is not one of the 3 vertices");
    EXPECT_EQ(ReadError("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "off"),
              "mem:6: the file ends before the last face");
    // Blank lines and colours after the indices are fine.
    const auto off = Read("COFF\n3 1 0\n\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n"
                          "3 0 1 2 255 0 0\n",
                          "off");
    EXPECT_EQ(off.topology.faceVertices, (std::vector<int>{0, 1, 2}));
}

TEST(MeshReader, RefusesMalformedPlyBodyNamingTheLine) {
    // Fuzzer input: a vertex row with two coordinates shifted every later row, and OpenMesh
    // took a coordinate for a face's vertex count.
    std::string bad = kTrianglePly;
    bad.replace(bad.find("1 0 0\n"), 6, "1 0\n");
    EXPECT_EQ(ReadError(bad, "ply"), "mem:11: vertex 1: expected more values on this line");
    std::string shortList = kTrianglePly;
    shortList.replace(shortList.find("3 0 1 2"), 7, "9 0 1 2");
    EXPECT_EQ(ReadError(shortList, "ply"), "mem:13: face 0: expected more values on this line");
    // Binary: a list count past the end of the file.
    std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
                         "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                         "property list uchar int vertex_indices\nend_header\n";
    binary += std::string(12, '\0') + std::string(1, char(200)) + std::string(8, '\0');
    EXPECT_EQ(ReadError(binary, "ply"),
              "mem:9: binary PLY element 'face' runs past the end of the file");
}

TEST(MeshReader, ReadsBinaryPlyAndRefusesHugeListCounts) {
    const std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                               "property float x\nproperty float y\nproperty float z\n"
                               "element face 1\nproperty list int int vertex_indices\n"
                               "end_header\n";
    auto le32 = [](std::uint32_t v) {
        return std::string{char(v & 0xff), char((v >> 8) & 0xff), char((v >> 16) & 0xff),
                           char(v >> 24)};
    };
    const float one = 1.0f;
    std::uint32_t oneBits = 0;
    std::memcpy(&oneBits, &one, 4);
    std::string body;
    for (int v = 0; v < 3; ++v) {
        for (int c = 0; c < 3; ++c) {
            body += le32(v == c + 1 ? oneBits : 0); // (0,0,0), (1,0,0), (0,1,0)
        }
    }
    const auto mesh = Read(header + body + le32(3) + le32(0) + le32(1) + le32(2), "ply");
    EXPECT_EQ(mesh.points[1][0], 1.0);
    EXPECT_EQ(mesh.points[2][1], 1.0);
    EXPECT_EQ(mesh.topology.faceVertices, (std::vector<int>{0, 1, 2}));
    // A list count of 2^31 - 1 four-byte indices cannot fit in what follows, nor a negative one.
    EXPECT_EQ(ReadError(header + body + le32(0x7fffffff) + le32(0), "ply"),
              "mem:9: binary PLY element 'face' runs past the end of the file");
    EXPECT_EQ(ReadError(header + body + le32(0xffffffff) + le32(0), "ply"),
              "mem:9: binary PLY element 'face' has a negative list count");
}

// OpenMesh reads PLY and OFF bodies as streams of tokens and trusts their counts: wherever
// it would take a different token for a count than isubd's check does, it can be made to
// read 2^32 indices for one face (the fuzzer's timeouts; 15 s and a 16 GB allocation from
// 100 bytes). Each case here is one way the two could disagree, refused before OpenMesh reads.
TEST(MeshReader, RefusesWhatOpenMeshWouldMisread) {
    auto withBody = [](const std::string& from, const std::string& to) {
        std::string ply = kTrianglePly;
        ply.replace(ply.find(from), from.size(), to);
        return ply;
    };
    // A value more on a row: OpenMesh took the "-1" for the face's count, 4294967295.
    EXPECT_EQ(ReadError(withBody("0 1 0\n", "0 1 0 -1\n"), "ply"),
              "mem:12: vertex 2: 1 value(s) more than the header declares");
    EXPECT_EQ(ReadError("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 -1\n3 0 1 2\n", "off"),
              "mem:6: face 0: 1 value(s) after its indices (only a COFF file has face colours)");
    // Tokens the stream extractors would split or fail on.
    EXPECT_EQ(ReadError(withBody("1 0 0\n", "nan 0 0\n"), "ply"),
              "mem:11: vertex 1: 'nan' is not a float value for 'x'");
    EXPECT_EQ(ReadError(withBody("1 0 0\n", "1e39 0 0\n"), "ply"),
              "mem:11: vertex 1: '1e39' is not a float value for 'x'");
    EXPECT_EQ(ReadError(withBody("3 0 1 2\n", "3 0 1 -2\n"), "ply"),
              "mem:13: face 0: vertex index '-2' is not one of the 3 vertices");
    std::string red = withBody("element face 1\n", "property uchar red\nelement face 1\n");
    red.replace(red.find("0 0 0\n"), 6, "0 0 0 1.5\n");
    EXPECT_EQ(ReadError(red, "ply"), "mem:11: vertex 0: '1.5' is not a uchar value for 'red'");
    // A double colour: OpenMesh reads it as an integer, "0.5" as 0 and ".5".
    EXPECT_EQ(ReadError(AsciiDoubleColourPly(), "ply"),
              "mem:7: PLY property 'red' is double: a colour must be float or an integer");
    // Header lines OpenMesh reads otherwise than the PLY grammar says.
    EXPECT_EQ(ReadError(withBody("element vertex", "obj_info end_header\nelement vertex"), "ply"),
              "mem:3: an obj_info line with the word 'end_header' in it");
    EXPECT_EQ(ReadError("ply\ncomment a\n" + std::string(kTrianglePly).substr(4), "ply"),
              "mem:2: the second line of a PLY file is 'format ascii 1.0' (or "
              "binary_little_endian, binary_big_endian)");
    EXPECT_EQ(
        ReadError(withBody("element face 1\n", "property list uchar float w\nelement face 1\n"),
                  "ply"),
        "mem:7: list property 'w' of element 'vertex': only the vertex_indices list of "
        "faces can be read");
    EXPECT_EQ(ReadError(withBody("element face 1\n", "element face 1\nproperty uchar k\n"), "ply"),
              "mem:9: vertex_indices must be the first property of a face (OpenMesh drops the "
              "ones before it)");
    EXPECT_EQ(ReadError(withBody("element face 1\n", "element vertex 0\nproperty float x\n"
                                                     "element face 1\n"),
                        "ply"),
              "mem:7: a second 'vertex' element");
    EXPECT_EQ(
        ReadError(withBody("end_header", "element face 0\nproperty uchar k\nend_header"), "ply"),
        "mem:9: a second 'face' element");
    // OFF keywords OpenMesh reads in a fixed order, and NOFF vertices with their normals.
    EXPECT_EQ(ReadError("4OFF\n1 0 0\n0 0 0 1\n", "off"),
              "mem:1: 4OFF and nOFF are not supported: only 3D vertices can be read");
    EXPECT_EQ(ReadError("NOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "off"),
              "mem:3: vertex 0: expected 6 numbers (coordinates and normal)");
}

// The element after the faces is not read by OpenMesh, so it may hold anything; colours of
// the types OpenMesh converts are read, and a binary body after a comment line (where
// OpenMesh 9 starts one byte late) is refused unless its lines end in "\r\n".
TEST(MeshReader, ReadsColoursAndLaterElementsButNotShiftedBinaryBodies) {
    std::string coloured = kTrianglePly;
    coloured.replace(coloured.find("element face"), 0,
                     "property uchar red\nproperty uchar green\nproperty uchar blue\n");
    coloured.replace(coloured.find("end_header"), 0,
                     "element material 1\nproperty list uchar float c\n");
    for (const char* row : {"0 0 0", "1 0 0", "0 1 0"}) {
        coloured.replace(coloured.find(std::string(row) + "\n") + 5, 0, " 255 0 7");
    }
    coloured += "2 0.5 x\n";
    const auto mesh = Read(coloured, "ply");
    EXPECT_EQ(mesh.points[1][0], 1.0);
    EXPECT_EQ(mesh.topology.faceVertices, (std::vector<int>{0, 1, 2}));

    EXPECT_EQ(Read(BinaryTrianglePly("", "\n"), "ply").points[1][0], 1.0);
    EXPECT_EQ(ReadError(BinaryTrianglePly("comment last\n", "\n"), "ply"),
              "mem:10: blanks or a comment before end_header: OpenMesh would read the binary "
              "body from another byte");
    EXPECT_EQ(Read(BinaryTrianglePly("comment last\r\n", "\r\n"), "ply").topology.faceVertices,
              (std::vector<int>{0, 1, 2}));
    // Double coordinates and 16-bit list counts are read (OpenMesh 9 converts them).
    const auto fromDoubles = Read(BinaryDoublePly(), "ply");
    EXPECT_EQ(fromDoubles.points[1][0], 0.25);
    EXPECT_EQ(fromDoubles.topology.faceVertices, (std::vector<int>{0, 1, 2}));
    // Integer coordinates are not: OpenMesh would consume nothing for them.
    std::string integers = BinaryTrianglePly("", "\n");
    integers.replace(integers.find("float x"), 7, "int x");
    EXPECT_EQ(ReadError(integers, "ply"),
              "mem:4: binary PLY property 'x' is int: it must be float or double");
}

// PLY and OFF are written by OpenMesh 9 as floats: every bit of the float must survive (it
// wrote 6 digits before), and a face its halfedge mesh cannot hold is an error, not dropped.
TEST(MeshReader, WritesPlyAndOffFloatsExactlyAndRefusesWhatOpenMeshDrops) {
    isubd::io::PolygonMesh mesh;
    mesh.points = {{{1.0 / 3, 2.0 / 7, 0.1}},
                   {{1e-7 / 3, 12345.678901, -5.0 / 9}},
                   {{1, 1, 1.0 / 11}},
                   {{0, 1, 3.14159265358979}}};
    mesh.topology.numVertices = static_cast<int>(mesh.points.size());
    mesh.topology.faceSizes = {4};
    mesh.topology.faceVertices = {0, 1, 2, 3};
    for (const char* ext : {"ply", "off"}) {
        const std::string path = ::testing::TempDir() + "isubd-exact." + ext;
        isubd::io::WriteMesh(path, mesh);
        const auto back = isubd::io::ReadMesh(path);
        ASSERT_EQ(back.points.size(), 4u) << ext;
        for (std::size_t v = 0; v < 4; ++v) {
            for (int c = 0; c < 3; ++c) {
                EXPECT_EQ(back.points[v][c], double(float(mesh.points[v][c]))) << ext << " " << v;
            }
        }
        EXPECT_EQ(back.topology.faceVertices, mesh.topology.faceVertices);
        std::remove(path.c_str());
    }
    // The edge 0 -> 1 in two faces of the same orientation: not a manifold OpenMesh can hold.
    mesh.points.push_back({{2, 0, 0}});
    mesh.points.push_back({{2, 1, 0}});
    mesh.topology.numVertices = static_cast<int>(mesh.points.size());
    mesh.topology.faceSizes = {4, 4};
    mesh.topology.faceVertices = {0, 1, 2, 3, 0, 1, 4, 5};
    const std::string path = ::testing::TempDir() + "isubd-nonmanifold.off";
    try {
        isubd::io::WriteMesh(path, mesh);
        ADD_FAILURE() << "a face was dropped silently";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()),
                  path +
                      ": face 1 cannot be written as .off by OpenMesh (not manifold); write .obj");
    }
    std::ifstream left(path);
    EXPECT_FALSE(left.good()) << "nothing is left behind";
}

// Every input the fuzzer found is refused by isubd's checks, naming its line: were a check
// to regress, the input would reach OpenMesh again and fail otherwise (std::bad_alloc from
// the face-count bombs) or be read.
TEST(MeshReader, EveryFuzzerRegressionIsRefusedNamingItsLine) {
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(ISUBD_FUZZ_REGRESSIONS)) {
        const std::string path = entry.path().string();
        ++count;
        try {
            isubd::io::ReadMesh(path);
            ADD_FAILURE() << path << " was read";
        } catch (const std::runtime_error& e) {
            const std::string what = e.what();
            const std::size_t digits = what.find_first_not_of("0123456789", path.size() + 1);
            EXPECT_TRUE(what.compare(0, path.size() + 1, path + ":") == 0 &&
                        digits > path.size() + 1 && digits != std::string::npos &&
                        what[digits] == ':')
                << what;
        }
    }
    EXPECT_GE(count, 10);
}

// The checks guard against OpenMesh 9's own behaviour: read by OpenMesh directly, without
// them, the refused files come out wrong, and the accepted double / uint16 file comes out
// right. (The face-count bombs are not fed to it: each asks for 16 GB.) If an OpenMesh
// update changes this, the model in plyCheck.cpp and docs/reliability.md must follow.
TEST(MeshReader, OpenMeshReadsTheRefusedFilesWrongAndTheAcceptedOnesRight) {
    using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<>;
    auto readByOpenMesh = [](const std::string& bytes, OmMesh& om) {
        std::istringstream in(bytes);
        OpenMesh::IO::Options options;
        return OpenMesh::IO::read_mesh(om, in, "ply", options);
    };
    OmMesh shifted; // a comment line before end_header: the body is read one byte late
    ASSERT_TRUE(readByOpenMesh(BinaryTrianglePly("comment last\n", "\n"), shifted));
    EXPECT_EQ(shifted.n_faces(), 0u);
    EXPECT_NE(shifted.point(OmMesh::VertexHandle(1))[0], 1.0f);
    OmMesh doubleColour; // "0.5" read as an integer leaves ".5" for the next coordinate
    ASSERT_TRUE(readByOpenMesh(AsciiDoubleColourPly(), doubleColour));
    EXPECT_EQ(doubleColour.n_faces(), 0u);
    EXPECT_EQ(doubleColour.point(OmMesh::VertexHandle(1))[0], 0.5f);
    OmMesh doubles;
    ASSERT_TRUE(readByOpenMesh(BinaryDoublePly(), doubles));
    EXPECT_EQ(doubles.n_faces(), 1u);
    EXPECT_EQ(doubles.point(OmMesh::VertexHandle(1))[0], 0.25f);
}

namespace {

// A unit quad (0,0,0) (1,0,0) (1,1,0) (0,1,0) whose vertex i has texture coordinates
// (0.125 + i / 4, 1 - i / 8) as its file writes them.
const char* const kQuadUvs[4] = {"0.125 1", "0.375 0.875", "0.625 0.75", "0.875 0.625"};
const char* const kQuadPoints[4] = {"0 0 0", "1 0 0", "1 1 0", "0 1 0"};

std::string QuadPly(const std::string& u, const std::string& v) {
    std::string ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                      "property float y\nproperty float z\nproperty float " +
                      u + "\nproperty float " + v +
                      "\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < 4; ++i) {
        ply += std::string(kQuadPoints[i]) + " " + kQuadUvs[i] + "\n";
    }
    return ply + "4 0 1 2 3\n";
}

// `keyword` (STOFF, STCOFF, ...) with `between` after each vertex's coordinates.
std::string QuadOff(const std::string& keyword, const std::string& between) {
    std::string off = keyword + "\n4 1 0\n";
    for (int i = 0; i < 4; ++i) {
        off += std::string(kQuadPoints[i]) + between + " " + kQuadUvs[i] + "\n";
    }
    return off + "4 0 1 2 3\n";
}

void ExpectQuadUvs(const isubd::io::PolygonMesh& mesh, const std::string& what) {
    ASSERT_EQ(mesh.uvs.size(), 4u) << what;
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(mesh.uvs[i][0], 0.125 + i / 4.0) << what << " " << i;
        EXPECT_EQ(mesh.uvs[i][1], 1 - i / 8.0) << what << " " << i;
    }
    ASSERT_EQ(mesh.topology.fvarChannels.size(), 1u) << what;
    EXPECT_EQ(mesh.topology.fvarChannels[0].numValues, 4);
    EXPECT_EQ(mesh.topology.fvarChannels[0].valueIndices, mesh.topology.faceVertices);
    EXPECT_EQ(mesh.points[2][1], 1.0) << what;
}

} // namespace

// OpenMesh 9 delivers texture coordinates of PLY and OFF files per vertex only (PLY `u v`
// or `s t`, OFF `ST`; it has no per-corner ones for these formats): they become a channel
// with the vertices' topology. OFF's need isubd to hand the keyword to OpenMesh's reader.
TEST(MeshReader, ReadsPerVertexTextureCoordinatesOfPlyAndOff) {
    ExpectQuadUvs(Read(QuadPly("u", "v"), "ply"), "ply u v");
    ExpectQuadUvs(Read(QuadPly("s", "t"), "ply"), "ply s t");
    ExpectQuadUvs(Read(QuadOff("STOFF", ""), "off"), "STOFF");
    ExpectQuadUvs(Read(QuadOff("STCOFF", " 255 0 7"), "off"), "STCOFF");
    ExpectQuadUvs(Read(QuadOff("STCOFF", " 0.5 0.25 1"), "off"), "STCOFF float colour");
    ExpectQuadUvs(Read(QuadOff("STNOFF", " 0 0 1"), "off"), "STNOFF");
    // Names OpenMesh does not know are other properties: no texture coordinates.
    const auto unknown = Read(QuadPly("texture_u", "texture_v"), "ply");
    EXPECT_TRUE(unknown.uvs.empty());
    EXPECT_TRUE(unknown.topology.fvarChannels.empty());
    EXPECT_TRUE(Read(kTrianglePly, "ply").uvs.empty());
    // A COFF file's face colours are its faces' (both triangles read).
    const auto coloured = Read("COFF\n4 2 0\n0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n"
                               "0 1 0 9 9 9\n3 0 1 2 255 0 0\n3 0 2 3 0 255 0\n",
                               "off");
    EXPECT_EQ(coloured.topology.faceVertices, (std::vector<int>{0, 1, 2, 0, 2, 3}));
    EXPECT_TRUE(coloured.uvs.empty());
    // What OpenMesh would misread is refused, naming the line.
    EXPECT_EQ(ReadError("STOFF\n3 1 0\n0 0 0 0.5\n1 0 0 1 1\n0 1 0 0 1\n3 0 1 2\n", "off"),
              "mem:3: vertex 0: expected its two texture coordinates last on its line (STOFF)");
    EXPECT_EQ(
        ReadError("STCOFF\n3 1 0\n0 0 0 1 0.5 0.5 0 0\n1 0 0 1 1\n0 1 0 0 1\n3 0 1 2\n", "off"),
        "mem:3: vertex 0: a colour is 3 or 4 integers, or 3 or 4 decimals (COFF)");
    EXPECT_EQ(ReadError("COFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1 2 3 4 5\n", "off"),
              "mem:6: face 0: a colour has at most 4 values");
}

// PLY and OFF hold texture coordinates per vertex: written so when the channel has no
// seams (read back to the float), left out with a warning when it has.
TEST(MeshReader, WritesTextureCoordinatesPerVertexWithoutSeams) {
    isubd::io::PolygonMesh mesh = Read(QuadOff("STOFF", ""), "off");
    for (const char* ext : {"ply", "off"}) {
        const std::string path = ::testing::TempDir() + "isubd-uv." + ext;
        std::vector<std::string> warnings;
        isubd::io::WriteMesh(path, mesh, isubd::io::Precision::Double, &warnings);
        EXPECT_TRUE(warnings.empty());
        ExpectQuadUvs(isubd::io::ReadMesh(path), ext);
        std::remove(path.c_str());
    }
    // A seam: vertex 1's corners in two faces with different values.
    isubd::io::PolygonMesh seam;
    seam.points = {{{0, 0, 0}}, {{1, 0, 0}}, {{1, 1, 0}}, {{0, 1, 0}}, {{2, 0, 0}}, {{2, 1, 0}}};
    seam.topology.numVertices = 6;
    seam.topology.faceSizes = {4, 4};
    seam.topology.faceVertices = {0, 1, 2, 3, 1, 4, 5, 2};
    seam.uvs = {{{0, 0}},   {{0.5, 0}}, {{0.5, 1}}, {{0, 1}},
                {{0.6, 0}}, {{1, 0}},   {{1, 1}},   {{0.6, 1}}};
    isubd::topology::FVarChannel uv;
    uv.numValues = 8;
    uv.valueIndices = {0, 1, 2, 3, 4, 5, 6, 7};
    seam.topology.fvarChannels.push_back(uv);
    const std::string path = ::testing::TempDir() + "isubd-seam.ply";
    std::vector<std::string> warnings;
    isubd::io::WriteMesh(path, seam, isubd::io::Precision::Double, &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], path + ": texture coordinates not written: they have seams, and .ply "
                                  "holds one per vertex (write .obj to keep them)");
    const auto back = isubd::io::ReadMesh(path);
    EXPECT_TRUE(back.uvs.empty());
    EXPECT_EQ(back.topology.faceVertices, seam.topology.faceVertices);
    std::remove(path.c_str());
}
