#include "isubd/io/objReader.h"

#include <charconv>
#include <cmath>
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

} // namespace io
} // namespace isubd
