#include "isubd/io/plyCheck.h"

#include "isubd/io/meshCheck.h"

#include <algorithm>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

// The model of OpenMesh 9's PLY reader (PLYReader.cc): what it reads of the header, and
// the rows it then reads, ASCII or binary.

namespace isubd {
namespace io {
namespace internal {

namespace {

struct PlyProperty {
    bool list = false;
    std::string countType, type, name;
    int line = 0; // of its 'property' line
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
    int line = 0; // of its 'element' line
};

int GetPlyTypeSize(const std::string& type) {
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") {
        return 1;
    }
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") {
        return 2;
    }
    if (type == "double" || type == "float64") {
        return 8;
    }
    return 4;
}

bool IsFloatPlyType(const std::string& type) {
    return type == "float" || type == "float32" || type == "double" || type == "float64";
}

bool IsSignedPlyType(const std::string& type) {
    return type == "char" || type == "short" || type == "int" || type == "int8" ||
           type == "int16" || type == "int32";
}

bool IsColorName(const std::string& element, const std::string& name) {
    static const std::set<std::string> vertexColors = {
        "red", "green", "blue", "alpha", "diffuse_red", "diffuse_green", "diffuse_blue"};
    static const std::set<std::string> faceColors = {"red", "green", "blue", "alpha"};
    return element == "vertex" ? vertexColors.count(name) > 0 : faceColors.count(name) > 0;
}

bool IsVertexIndices(const PlyProperty& p) {
    return p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

// The types OpenMesh 9 converts. Binary: coordinates, normals and texture coordinates only
// as floats or doubles, face indices only as integers (it consumes nothing for other types,
// which shifts every later value). Both: colours only as floats or integers (it reads a
// double colour as an integer, so "0.5" would leave ".5" for the next value). Returns what
// is wrong, or "".
std::string CheckPlyType(const PlyElement& e, const PlyProperty& p, bool binary) {
    static const std::set<std::string> vectorNames = {"x",  "y", "z", "nx", "ny",
                                                      "nz", "u", "v", "s",  "t"};
    if (IsColorName(e.name, p.name) && (p.type == "double" || p.type == "float64")) {
        return "a colour must be float or an integer";
    }
    if (!binary) {
        return "";
    }
    if (IsVertexIndices(p)) {
        return IsFloatPlyType(p.type) ? "its indices must be integers" : "";
    }
    if (e.name == "vertex" && vectorNames.count(p.name) && !IsFloatPlyType(p.type)) {
        return "it must be float or double";
    }
    return "";
}

// OpenMesh reads every face element with the count of the last one: a second 'vertex' or
// 'face' element is refused.
void CheckPlyElementNames(LineReader& r, const std::vector<PlyElement>& elements) {
    bool haveVertex = false, haveFace = false;
    for (const PlyElement& e : elements) {
        r.line = e.line;
        if ((e.name == "vertex" && std::exchange(haveVertex, true)) ||
            (e.name == "face" && std::exchange(haveFace, true))) {
            r.Fail("a second '" + e.name + "' element");
        }
    }
}

// Property k of element e: a list only as a face's first, vertex_indices, with a count type
// OpenMesh reads; a type it converts.
void CheckPlyProperty(LineReader& r, const PlyElement& e, std::size_t k, bool binary) {
    const PlyProperty& p = e.properties[k];
    r.line = p.line;
    if (p.list && !(e.name == "face" && IsVertexIndices(p))) {
        r.Fail("list property '" + p.name + "' of element '" + e.name +
               "': only the vertex_indices list of faces can be read");
    }
    if (p.list && k != 0) {
        r.Fail("vertex_indices must be the first property of a face (OpenMesh drops "
               "the ones before it)");
    }
    if (p.list && p.countType != "uchar" && p.countType != "uint8" && p.countType != "uint16" &&
        p.countType != "int") {
        r.Fail("list count type '" + p.countType + "': uchar, uint8, uint16 or int");
    }
    const std::string wrong = CheckPlyType(e, p, binary);
    if (!wrong.empty()) {
        r.Fail(std::string(binary ? "binary " : "") + "PLY property '" + p.name + "' is " + p.type +
               ": " + wrong);
    }
}

// Checks the elements OpenMesh reads, those up to the first 'face' (it stops there), and
// returns how many they are. Each must be read the way isubd reads it, or the counts of
// later rows land on other values.
std::size_t CheckPlyElements(LineReader& r, const std::vector<PlyElement>& elements, bool binary) {
    CheckPlyElementNames(r, elements);
    for (std::size_t i = 0; i < elements.size(); ++i) {
        const PlyElement& e = elements[i];
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
            CheckPlyProperty(r, e, k, binary);
        }
        if (e.name == "face") {
            return i + 1;
        }
    }
    return elements.size();
}

bool IsPlyToken(const std::string& token, const std::string& type) {
    return IsFloatPlyType(type) ? IsDecimal(token) : IsInteger(token, IsSignedPlyType(type));
}

// Row i of an element in an ASCII body: exactly its values, on one line.
void CheckPlyAsciiRow(LineReader& r, const PlyElement& element, std::uint64_t i,
                      std::uint64_t vertices) {
    const std::vector<std::string>& tokens = r.tokens;
    // The row's name is made only for a message: rows are millions.
    auto fail = [&](const std::string& why) {
        r.Fail(element.name + " " + std::to_string(i) + ": " + why);
    };
    if (!r.NextTokens()) {
        fail("the file ends before it");
    }
    std::size_t at = 0;
    for (const PlyProperty& p : element.properties) {
        std::uint64_t size = 1;
        if (p.list && (at >= tokens.size() || !ParseCount(tokens[at++], size))) {
            fail("expected the count of its '" + p.name + "' list");
        }
        for (std::uint64_t k = 0; k < size; ++k, ++at) {
            if (at >= tokens.size()) {
                fail("expected more values on this line");
            }
            if (IsVertexIndices(p)) {
                r.CheckVertexIndex(element.name, i, tokens[at], vertices);
            } else if (!IsPlyToken(tokens[at], p.type)) {
                fail("'" + tokens[at].substr(0, 20) + "' is not a " + p.type + " value for '" +
                     p.name + "'");
            }
        }
    }
    if (at != tokens.size()) {
        fail(std::to_string(tokens.size() - at) + " value(s) more than the header declares");
    }
}

// The body of an ASCII PLY file, one element per line, each with exactly its values.
void CheckPlyAsciiBody(LineReader& r, const std::vector<PlyElement>& elements, std::size_t read,
                       std::uint64_t vertices) {
    for (std::size_t e = 0; e < read; ++e) {
        for (std::uint64_t i = 0; i < elements[e].count; ++i) {
            CheckPlyAsciiRow(r, elements[e], i, vertices);
        }
    }
}

// A binary PLY body walked by its layout, with the bytes that remain after each value.
struct PlyBinaryBody {
    LineReader& r;
    bool bigEndian;
    std::uint64_t remaining;

    [[noreturn]] void RunsPast(const PlyElement& e) const {
        r.Fail("binary PLY element '" + e.name + "' runs past the end of the file");
    }
    // Skips count values of unit bytes (compared by division: count may be any 64 bits).
    void Skip(std::uint64_t count, std::uint64_t unit, const PlyElement& e) {
        if (unit > 0 && count > remaining / unit) {
            RunsPast(e);
        }
        remaining -= count * unit;
        r.in.seekg(static_cast<std::streamoff>(count * unit), std::ios::cur);
    }
    // The count of a list of element e, read in its count type.
    std::uint64_t ReadListCount(const PlyProperty& p, const PlyElement& e) {
        const int bytes = GetPlyTypeSize(p.countType);
        unsigned char raw[8] = {};
        if (remaining < std::uint64_t(bytes) || !r.in.read(reinterpret_cast<char*>(raw), bytes)) {
            RunsPast(e);
        }
        remaining -= std::uint64_t(bytes);
        std::uint64_t size = 0;
        for (int k = 0; k < bytes; ++k) {
            size = (size << 8) | raw[bigEndian ? k : bytes - 1 - k];
        }
        if (IsSignedPlyType(p.countType) && (size >> (8 * bytes - 1)) != 0) {
            r.Fail("binary PLY element '" + e.name + "' has a negative list count");
        }
        return size;
    }
    // The rows of an element: skipped by arithmetic when they hold scalars alone, else value
    // by value, reading each list count.
    void CheckElement(const PlyElement& e) {
        std::uint64_t scalarBytes = 0;
        bool hasList = false;
        for (const PlyProperty& p : e.properties) {
            hasList = hasList || p.list;
            scalarBytes += p.list ? 0 : std::uint64_t(GetPlyTypeSize(p.type));
        }
        if (!hasList) {
            Skip(e.count, scalarBytes, e);
            return;
        }
        for (std::uint64_t i = 0; i < e.count; ++i) {
            for (const PlyProperty& p : e.properties) {
                if (!p.list) {
                    Skip(1, std::uint64_t(GetPlyTypeSize(p.type)), e);
                    continue;
                }
                Skip(ReadListCount(p, e), std::uint64_t(GetPlyTypeSize(p.type)), e);
            }
        }
    }
};

// The body of a binary PLY file: every list count must fit in the bytes that remain.
// Rows of scalars alone are skipped by arithmetic; only list counts are read.
void CheckPlyBinaryBody(LineReader& r, bool bigEndian, const std::vector<PlyElement>& elements,
                        std::size_t read) {
    PlyBinaryBody body{r, bigEndian, RemainingBytes(r.in)};
    for (std::size_t e = 0; e < read; ++e) {
        body.CheckElement(elements[e]);
    }
}

// What a PLY header declares.
struct PlyHeader {
    std::string format; // ascii, binary_little_endian or binary_big_endian
    std::vector<PlyElement> elements;
    // Where the last header token ends, as OpenMesh reads tokens: it finds a binary body
    // from there.
    std::streamoff tokenEnd = 0;

    bool IsBinary() const { return format != "ascii"; }
};

// Where the last token of the header line just read ends.
std::streamoff LastTokenEnd(const LineReader& r, const std::string& text) {
    return r.lineStart + std::streamoff(text.find_last_not_of(" \t\r\v\f") + 1);
}

// The first two lines: 'ply' and the format.
void ParsePlyFormat(LineReader& r, PlyHeader& header) {
    if (r.NextHeaderLine("'ply'") != "ply") {
        r.Fail("a PLY file starts with a line 'ply'");
    }
    // OpenMesh takes the three words after 'ply' for the format, whatever their line says.
    const std::string formatLine = r.NextHeaderLine("'format'");
    const std::vector<std::string> format = Split(formatLine);
    if (format.size() != 3 || format[0] != "format" ||
        (format[1] != "ascii" && format[1] != "binary_little_endian" &&
         format[1] != "binary_big_endian") ||
        format[2] != "1.0") {
        r.Fail("the second line of a PLY file is 'format ascii 1.0' (or binary_little_endian, "
               "binary_big_endian)");
    }
    header.format = format[1];
    header.tokenEnd = LastTokenEnd(r, formatLine);
}

// An obj_info line: OpenMesh does not know obj_info, it reads its words as keywords.
void CheckPlyObjInfo(const LineReader& r, const std::vector<std::string>& words) {
    for (const char* word : {"element", "property", "end_header", "comment"}) {
        if (std::find(words.begin(), words.end(), word) != words.end()) {
            r.Fail(std::string("an obj_info line with the word '") + word + "' in it");
        }
    }
}

// An 'element NAME COUNT' line, appended to `elements`; false if the line is not one.
bool AddPlyElement(const LineReader& r, const std::vector<std::string>& words,
                   std::vector<PlyElement>& elements) {
    std::uint64_t count = 0;
    if (words[0] == "element" && words.size() == 3 && ParseCount(words[2], count)) {
        elements.push_back({words[1], count, {}, r.line});
        return true;
    }
    return false;
}

// A 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME' line, appended to the last
// element; false if the line is not one, or there is no element yet.
bool AddPlyProperty(const LineReader& r, const std::vector<std::string>& words,
                    std::vector<PlyElement>& elements) {
    static const std::set<std::string> types = {
        "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
        "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
    const bool scalar = words.size() == 3 && types.count(words[1]);
    const bool list =
        words.size() == 5 && words[1] == "list" && types.count(words[2]) && types.count(words[3]);
    if (words[0] == "property" && !elements.empty() && (scalar || list)) {
        PlyProperty property;
        property.list = list;
        property.countType = list ? words[2] : "";
        property.type = list ? words[3] : words[1];
        property.name = words.back();
        property.line = r.line;
        elements.back().properties.push_back(property);
        return true;
    }
    return false;
}

// The header lines after the format, up to end_header: elements and their properties,
// comments and obj_info.
void ParsePlyHeaderLines(LineReader& r, PlyHeader& header) {
    for (;;) {
        const std::string text = r.NextHeaderLine("'end_header'");
        const std::vector<std::string> words = Split(text);
        const std::string keyword = words.empty() ? "" : words[0];
        if (keyword == "end_header" && words.size() == 1) {
            return;
        }
        header.tokenEnd = LastTokenEnd(r, text);
        if (keyword == "comment") {
            header.tokenEnd = r.in.tellg(); // OpenMesh reads a comment to the end of its line
            continue;
        }
        if (keyword == "obj_info") {
            CheckPlyObjInfo(r, words);
            continue;
        }
        if (words.empty() || (!AddPlyElement(r, words, header.elements) &&
                              !AddPlyProperty(r, words, header.elements))) {
            r.Fail("not a PLY header line: '" + text.substr(0, 60) + "'");
        }
    }
}

// The element counts against the bytes after the header, and elements without properties;
// returns the number of vertices.
std::uint64_t CheckPlyCounts(LineReader& r, const std::vector<PlyElement>& elements) {
    const std::uint64_t bytes = RemainingBytes(r.in);
    std::uint64_t total = 0, vertices = 0;
    for (const PlyElement& e : elements) {
        if (e.count > 0 && e.properties.empty()) {
            r.Fail("PLY element '" + e.name + "' has no properties");
        }
        total += e.count;
        vertices = e.name == "vertex" ? e.count : vertices;
    }
    if (total > bytes) {
        r.Fail("the PLY header announces " + std::to_string(total) + " elements, but only " +
               std::to_string(bytes) + " bytes follow it");
    }
    return vertices;
}

// A binary body must start where OpenMesh will read it: 12 bytes after the last header
// token before end_header ("\nend_header\n"), or 14 after a "\r\n".
void CheckPlyBinaryStart(LineReader& r, std::streamoff tokenEnd, std::streamoff bodyStart) {
    auto crlfAfter = [&](std::streamoff at) {
        char c[2] = {};
        r.in.seekg(at);
        r.in.read(c, 2);
        r.in.clear();
        r.in.seekg(bodyStart);
        return c[0] == '\r' && c[1] == '\n';
    };
    if (tokenEnd + (crlfAfter(tokenEnd) ? 14 : 12) != bodyStart) {
        r.Fail("blanks or a comment before end_header: OpenMesh would read the binary body "
               "from another byte");
    }
}

} // namespace

void CheckPlyFile(std::istream& in, const std::string& name) {
    CheckFromHere(in, name, [](LineReader& r) {
        PlyHeader header;
        ParsePlyFormat(r, header);
        ParsePlyHeaderLines(r, header);
        const bool binary = header.IsBinary();
        const std::streamoff bodyStart = r.in.tellg();
        const std::uint64_t vertices = CheckPlyCounts(r, header.elements);
        if (binary) {
            CheckPlyBinaryStart(r, header.tokenEnd, bodyStart);
        }
        const int headerEnd = r.line;
        const std::size_t read = CheckPlyElements(r, header.elements, binary);
        r.line = headerEnd;
        if (binary) {
            CheckPlyBinaryBody(r, header.format == "binary_big_endian", header.elements, read);
        } else {
            CheckPlyAsciiBody(r, header.elements, read, vertices);
        }
    });
}

} // namespace internal
} // namespace io
} // namespace isubd
