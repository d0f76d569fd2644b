#include "isubd/io/objReader.h"

#include "isubd/io/meshIO.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace isubd {
namespace io {

namespace {

[[noreturn]] void Fail(const std::string& path, int line, const std::string& reason) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + reason);
}

// A token of a line: [begin, end).
struct Token {
    const char* begin;
    const char* end;
    std::string Str() const { return std::string(begin, end); }
    bool Is(const char* word) const {
        const std::size_t n = std::strlen(word);
        return static_cast<std::size_t>(end - begin) == n && std::memcmp(begin, word, n) == 0;
    }
};

// The whitespace of the C++ stream extractors (std::isspace in the "C" locale).
bool IsSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// Splits a line (no newline in it) into tokens without a stream: reading is most of the
// time of a large mesh's refinement otherwise.
class Tokens {
public:
    Tokens(const char* begin, const char* end)
        : _at(begin)
        , _end(end) {}

    bool Next(Token& t) {
        while (_at != _end && IsSpace(*_at)) {
            ++_at;
        }
        if (_at == _end) {
            return false;
        }
        t.begin = _at;
        while (_at != _end && !IsSpace(*_at)) {
            ++_at;
        }
        t.end = _at;
        return true;
    }
    // The rest of the line after the last token, without its leading blanks.
    std::string Rest() const {
        const char* at = _at;
        while (at != _end && (*at == ' ' || *at == '\t')) {
            ++at;
        }
        return std::string(at, _end);
    }

private:
    const char* _at;
    const char* _end;
};

// One index of a face token: "7" or "-1" (relative) -> 0-based, checked against `count`.
int ParseOneIndex(const std::string& path, int line, const Token& token, const char* begin,
                  const char* end, int count, const char* what, const char* plural) {
    long value = 0;
    const std::from_chars_result fast = std::from_chars(begin, end, value);
    const std::string head(begin, end);
    char* stop = nullptr;
    if (fast.ec != std::errc() || fast.ptr != end) {
        value = std::strtol(head.c_str(), &stop, 10); // what from_chars does not take ("+7")
    }
    if (head.empty() || (stop && *stop != '\0') || value == 0) {
        Fail(path, line, std::string("bad ") + what + " index '" + token.Str() + "'");
    }
    const long index = value > 0 ? value - 1 : count + value;
    if (index < 0 || index >= count) {
        Fail(path, line,
             std::string(what) + " index " + head + " is out of range (" + std::to_string(count) +
                 " " + plural + " so far)");
    }
    return static_cast<int>(index);
}

// "7", "-1", "7/3", "7//2", "7/3/2" -> a 0-based vertex index, and the texture coordinate
// index (-1 if none) when `texcoord` is asked for.
int ParseIndex(const std::string& path, int line, const Token& token, int numVertices,
               int numTexcoords = 0, int* texcoord = nullptr) {
    const char* slash =
        static_cast<const char*>(std::memchr(token.begin, '/', token.end - token.begin));
    const char* headEnd = slash ? slash : token.end;
    const int vertex =
        ParseOneIndex(path, line, token, token.begin, headEnd, numVertices, "vertex", "vertices");
    if (texcoord) {
        *texcoord = -1;
        if (slash) {
            const char* second =
                static_cast<const char*>(std::memchr(slash + 1, '/', token.end - slash - 1));
            const char* secondEnd = second ? second : token.end;
            if (secondEnd != slash + 1) {
                *texcoord = ParseOneIndex(path, line, token, slash + 1, secondEnd, numTexcoords,
                                          "texture coordinate", "texture coordinates");
            }
        }
    }
    return vertex;
}

// A coordinate: the whole token, as strtod reads it, and finite.
double ParseCoordinate(const std::string& path, int line, const Token& token) {
    // strtod stops at the blank or the end of the buffer (which is null-terminated) after
    // the token, so the token needs no copy.
    double x = 0;
    const std::from_chars_result fast = std::from_chars(token.begin, token.end, x);
    const char* end = fast.ptr;
    if (fast.ec != std::errc() || fast.ptr != token.end) {
        // What from_chars does not take as strtod does: "+1", hex, out of range.
        char* stop = nullptr;
        x = std::strtod(token.begin, &stop);
        end = stop;
    }
    if (end == token.begin || end != token.end) {
        Fail(path, line, "bad coordinate '" + token.Str() + "'");
    }
    if (!std::isfinite(x)) {
        Fail(path, line, "coordinate '" + token.Str() + "' is not finite");
    }
    return x;
}

void ParseLine(const std::string& path, int line, const char* begin, const char* end, ObjData& data,
               std::vector<int>& indices, std::vector<int>& texcoords) {
    Tokens tokens(begin, end);
    Token keyword{};
    if (!tokens.Next(keyword) || *keyword.begin == '#') {
        return;
    }
    const int numVertices = static_cast<int>(data.vertices.size());
    Token token{};
    if (keyword.Is("v")) {
        stencils::Point3d p;
        for (int i = 0; i < 3; ++i) {
            if (!tokens.Next(token)) {
                Fail(path, line, "a 'v' line needs three coordinates");
            }
            p[i] = ParseCoordinate(path, line, token);
        }
        data.vertices.push_back(p);
    } else if (keyword.Is("vt")) {
        std::array<double, 2> uv{};
        for (int i = 0; i < 2; ++i) {
            if (!tokens.Next(token)) {
                Fail(path, line, "a 'vt' line needs two coordinates");
            }
            uv[i] = ParseCoordinate(path, line, token);
        }
        data.texcoords.push_back(uv);
    } else if (keyword.Is("f") || keyword.Is("l")) {
        const bool face = keyword.Is("f");
        indices.clear();
        texcoords.clear();
        const int numTexcoords = static_cast<int>(data.texcoords.size());
        while (tokens.Next(token)) {
            int texcoord = -1;
            indices.push_back(ParseIndex(path, line, token, numVertices, numTexcoords,
                                         face ? &texcoord : nullptr));
            texcoords.push_back(texcoord);
        }
        if (face) {
            if (indices.size() < 3) {
                Fail(path, line, "a face needs at least three vertices");
            }
            // Texture coordinates on every corner of every face, or on none.
            const bool with = texcoords[0] >= 0;
            for (int t : texcoords) {
                if ((t >= 0) != with) {
                    Fail(path, line, "a face gives texture coordinates for some corners only");
                }
            }
            const bool before = !data.faceTexcoords.empty();
            if (!data.faceSizes.empty() && with != before) {
                Fail(path, line,
                     with ? "this face has texture coordinates, the faces before it have none"
                          : "this face has no texture coordinates, the faces before it have");
            }
            if (with) {
                data.faceTexcoords.insert(data.faceTexcoords.end(), texcoords.begin(),
                                          texcoords.end());
            }
            data.faceSizes.push_back(static_cast<int>(indices.size()));
            data.faceVertices.insert(data.faceVertices.end(), indices.begin(), indices.end());
            data.faceLines.push_back(line);
        } else {
            if (indices.size() < 2) {
                Fail(path, line, "an 'l' line needs at least two vertices");
            }
            data.polylines.push_back(indices);
            data.polylineLines.push_back(line);
        }
    } else if (keyword.Is("t")) {
        data.tags.push_back(tokens.Rest());
        data.tagLines.push_back(line);
    }
}

// --- `t` lines ----------------------------------------------------------------------------

void Warn(std::vector<std::string>* warnings, const std::string& path, int line,
          const std::string& text) {
    if (warnings) {
        warnings->push_back(path + ":" + std::to_string(line) + ": " + text);
    }
}

// One `t` line's text while it is parsed: "NAME INTS/FLOATS/STRINGS VALUE...".
struct TagLine {
    const std::string& path;
    int line;
    std::string name, counts;
    int numInts = -1, numFloats = -1, numStrings = -1;
    std::vector<std::string> values;

    TagLine(const std::string& file, int number)
        : path(file)
        , line(number) {}

    bool IsHole() const { return name == "hole"; }
    bool IsMethod() const { return name == "creasemethod"; }
    bool IsModelled() const {
        return name == "crease" || name == "corner" || IsHole() || IsMethod();
    }
    // The indices of one item: a crease's two vertices, a corner's vertex, a hole's face.
    int PerItem() const { return name == "crease" ? 2 : 1; }
    int NumItems() const { return numInts / PerItem(); }
    [[noreturn]] void Fail(const std::string& why) const { io::Fail(path, line, why); }
};

// The counts "INTS/FLOATS/STRINGS", and that they are the tag's.
void ParseTagCounts(TagLine& tag) {
    char s1 = 0, s2 = 0, tail = 0;
    const int wantStrings = tag.IsMethod() ? 1 : 0;
    if (std::sscanf(tag.counts.c_str(), "%d%c%d%c%d%c", &tag.numInts, &s1, &tag.numFloats, &s2,
                    &tag.numStrings, &tail) != 5 ||
        s1 != '/' || s2 != '/' || tag.numInts < 0 || tag.numFloats < 0 ||
        tag.numStrings != wantStrings) {
        tag.Fail("tag '" + tag.name + "' needs counts of the form ints/floats/" +
                 std::to_string(wantStrings) + ", got '" + tag.counts + "'");
    }
    const bool isHole = tag.IsHole(), isMethod = tag.IsMethod();
    const int perItem = tag.PerItem(), numInts = tag.numInts, numFloats = tag.numFloats;
    if (isMethod ? numInts != 0 || numFloats != 0
                 : numInts % perItem != 0 || numInts == 0 ||
                       (isHole ? numFloats != 0 : numFloats != 1 && numFloats != tag.NumItems())) {
        tag.Fail("tag '" + tag.name + " " + tag.counts + "': expected " +
                 (isMethod       ? "0/0/1 (chaikin or normal)"
                  : isHole       ? "k/0/0 (k face indices)"
                  : perItem == 2 ? "2k/1/0 or 2k/k/0 (k edges as vertex pairs)"
                                 : "k/1/0 or k/k/0"));
    }
}

// The values after the counts, checked against them before anything is sized by them: a
// tag line of a few bytes may claim two billion values.
void ReadTagValues(std::istream& words, TagLine& tag) {
    for (std::string token; words >> token;) {
        tag.values.push_back(token);
    }
    if (tag.values.size() < static_cast<std::size_t>(tag.numInts) +
                                static_cast<std::size_t>(tag.numFloats) +
                                static_cast<std::size_t>(tag.numStrings)) {
        tag.Fail("tag '" + tag.name + " " + tag.counts + "' has " +
                 std::to_string(tag.values.size()) + " values, fewer than its counts say");
    }
}

// `creasemethod chaikin` or `normal`.
void ParseCreaseMethod(const TagLine& tag, topology::MeshTags& out) {
    if (tag.values[0] != "chaikin" && tag.values[0] != "normal") {
        tag.Fail("tag 'creasemethod' takes chaikin or normal, not '" + tag.values[0] + "'");
    }
    out.chaikin = tag.values[0] == "chaikin";
}

// The first numInts values: vertex indices, or face indices for a hole, below `limit`;
// 0-based as OpenSubdiv's shapes.
std::vector<long> ParseTagIndices(const TagLine& tag, long limit) {
    const bool isHole = tag.IsHole();
    const std::string element = isHole ? "face" : "vertex";
    std::vector<long> ints(tag.numInts);
    for (std::size_t k = 0; k < ints.size(); ++k) {
        const std::string& token = tag.values[k];
        char* end = nullptr;
        long& v = ints[k];
        v = std::strtol(token.c_str(), &end, 10);
        if (*end != '\0') {
            tag.Fail("tag '" + tag.name + "': bad " + element + " index '" + token + "'");
        }
        if (v < 0 || v >= limit) {
            tag.Fail("tag '" + tag.name + "' names " + element + " " + std::to_string(v) +
                     ", out of range (" + std::to_string(limit) +
                     (isHole ? " faces" : " vertices") + "; tags are 0-based)");
        }
    }
    return ints;
}

// The numFloats values after the indices: sharpness, a negative one counted as 0 with a
// warning.
std::vector<double> ParseSharpness(const TagLine& tag, std::vector<std::string>* warnings) {
    std::vector<double> sharpness(tag.numFloats);
    for (std::size_t k = 0; k < sharpness.size(); ++k) {
        const std::string& token = tag.values[static_cast<std::size_t>(tag.numInts) + k];
        char* end = nullptr;
        double& x = sharpness[k];
        x = std::strtod(token.c_str(), &end);
        if (*end != '\0') {
            tag.Fail("tag '" + tag.name + "': bad sharpness '" + token + "'");
        }
        if (std::isnan(x)) {
            tag.Fail("tag '" + tag.name + "': sharpness is NaN");
        }
        if (x < 0) {
            Warn(warnings, tag.path, tag.line, "negative sharpness " + token + " counts as 0");
            x = 0;
        }
    }
    return sharpness;
}

// A crease's edges or a corner's vertices, with one sharpness for all or one each.
void AddSharpTags(const TagLine& tag, const std::vector<long>& ints,
                  const std::vector<double>& sharpness, topology::MeshTags& out) {
    for (int i = 0; i < tag.NumItems(); ++i) {
        const double s = sharpness[tag.numFloats == 1 ? 0 : i];
        if (tag.PerItem() == 2) {
            out.creases.push_back(
                topology::CreaseTag{int(ints[2 * i]), int(ints[2 * i + 1]), s, tag.line});
        } else {
            out.corners.push_back(topology::CornerTag{int(ints[i]), s, tag.line});
        }
    }
}

// One `t` line (the text after "t ") into `mesh`.
void ParseTag(const std::string& text, const std::string& path, int line,
              topology::MeshTopology& mesh, std::vector<std::string>* warnings) {
    std::istringstream words(text);
    TagLine tag(path, line);
    words >> tag.name >> tag.counts;
    if (!tag.IsModelled()) {
        Warn(warnings, path, line,
             "tag '" + tag.name +
                 "' is ignored (isubd models crease, corner, hole and creasemethod)");
        return;
    }
    ParseTagCounts(tag);
    ReadTagValues(words, tag);
    if (tag.IsMethod()) {
        ParseCreaseMethod(tag, mesh.tags);
        return;
    }
    const std::vector<long> ints =
        ParseTagIndices(tag, tag.IsHole() ? mesh.GetNumFaces() : mesh.numVertices);
    if (tag.IsHole()) {
        mesh.holes.insert(mesh.holes.end(), ints.begin(), ints.end());
        return;
    }
    AddSharpTags(tag, ints, ParseSharpness(tag, warnings), mesh.tags);
}

} // namespace

ObjData ReadObj(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw std::runtime_error(path + ": cannot open file");
    }
    return ReadObj(in, path);
}

ObjData ReadObj(std::istream& in, const std::string& path) {
    // The whole file at once, then lines by pointer (a stream per line costs more than the
    // parsing).
    std::ostringstream buffer;
    if (in.peek() != std::char_traits<char>::eof()) {
        buffer << in.rdbuf();
    }
    if (in.bad()) {
        throw std::runtime_error(path + ": read error");
    }
    const std::string text = buffer.str();
    ObjData data;
    std::vector<int> indices, texcoords;
    const char* at = text.c_str();
    const char* const end = at + text.size();
    for (int line = 1; at < end; ++line) {
        const char* newline = static_cast<const char*>(std::memchr(at, '\n', end - at));
        const char* lineEnd = newline ? newline : end;
        ParseLine(path, line, at, lineEnd, data, indices, texcoords);
        at = newline ? newline + 1 : end;
    }
    return data;
}

void ParseTags(const std::vector<std::string>& tags, const std::vector<int>& lines,
               const std::string& path, topology::MeshTopology& mesh,
               std::vector<std::string>* warnings) {
    for (std::size_t t = 0; t < tags.size(); ++t) {
        ParseTag(tags[t], path, lines[t], mesh, warnings);
    }
}

PolygonMesh ReadObjMesh(std::istream& in, const std::string& name,
                        std::vector<std::string>* warnings) {
    ObjData obj = ReadObj(in, name);
    PolygonMesh mesh;
    mesh.points = std::move(obj.vertices);
    topology::MeshTopology& t = mesh.topology;
    t.numVertices = static_cast<int>(mesh.points.size());
    t.faceSizes = std::move(obj.faceSizes);
    t.faceVertices = std::move(obj.faceVertices);
    if (!obj.faceTexcoords.empty()) {
        mesh.uvs = std::move(obj.texcoords);
        topology::FVarChannel uv;
        uv.numValues = static_cast<int>(mesh.uvs.size());
        uv.valueIndices = std::move(obj.faceTexcoords);
        t.fvarChannels.push_back(std::move(uv));
    }
    ParseTags(obj.tags, obj.tagLines, name, t, warnings);
    return mesh;
}

} // namespace io
} // namespace isubd
