#include "isubd/io/offCheck.h"

#include "isubd/io/meshCheck.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <vector>

// The model of OpenMesh 9's OFF reader (OFFReader.cc): its keyword grammar, the counts,
// and what it takes from each vertex and face row.

namespace isubd {
namespace io {
namespace internal {

namespace {

// What the keyword of an OFF file says of its rows.
struct OffKeyword {
    bool texcoords = false, colors = false, normals = false;
};

// The first line: OpenMesh's grammar of the keyword, [ST][C][N][4][n]OFF, in this order.
OffKeyword ParseOffKeyword(LineReader& r) {
    const std::string head = r.NextHeaderLine("'OFF'");
    std::size_t at = 0;
    auto prefix = [&](const char* p) {
        const std::size_t n = std::char_traits<char>::length(p);
        const bool has = head.compare(at, n, p) == 0;
        at += has ? n : 0;
        return has;
    };
    OffKeyword keyword;
    keyword.texcoords = prefix("ST");
    keyword.colors = prefix("C");
    keyword.normals = prefix("N");
    if (prefix("4") || prefix("n")) {
        r.Fail("4OFF and nOFF are not supported: only 3D vertices can be read");
    }
    if (!prefix("OFF") ||
        (at < head.size() && !std::isspace(static_cast<unsigned char>(head[at])))) {
        r.Fail("an OFF file starts with [ST][C][N]OFF");
    }
    if (head.find("BINARY") != std::string::npos) {
        r.Fail("binary OFF is not supported; write ASCII OFF, or PLY");
    }
    return keyword;
}

// The vertex and face counts, against the bytes after them.
struct OffCounts {
    std::uint64_t vertices, faces;
};

// The counts follow on the next lines, as OpenMesh reads them (whatever else stands on the
// first line is ignored). It reads no comments here, so a '#' is refused as a count (it
// would read no faces at all).
OffCounts ParseOffCounts(LineReader& r) {
    std::vector<std::uint64_t> numbers;
    while (numbers.size() < 3) {
        for (const std::string& token :
             Split(r.NextHeaderLine("the vertex, face and edge counts"))) {
            if (numbers.size() == 3) {
                break;
            }
            numbers.push_back(0);
            if (!ParseCount(token, numbers.back())) {
                r.Fail("bad OFF count '" + token.substr(0, 20) + "'");
            }
        }
    }
    const OffCounts counts{numbers[0], numbers[1]};
    const std::uint64_t bytes = RemainingBytes(r.in);
    if (counts.vertices + counts.faces > bytes) {
        r.Fail("the OFF header announces " + std::to_string(counts.vertices) + " vertices and " +
               std::to_string(counts.faces) + " faces, but only " + std::to_string(bytes) +
               " bytes follow it");
    }
    return counts;
}

// A vertex colour as OpenMesh's OFF reader takes it (getColorType): none, or 3 or 4 values,
// all integers, or all decimals when the first has a '.'; anything else it misreads (and
// prints to std::cerr) or reads as integers that stop inside a decimal, which shifts the
// texture coordinates after it.
bool IsOffColour(const std::vector<std::string>& tokens, std::size_t begin, std::size_t end) {
    const std::size_t n = end - begin;
    if (n == 0) {
        return true;
    }
    if (n != 3 && n != 4) {
        return false;
    }
    const bool decimals = tokens[begin].find('.') != std::string::npos;
    return std::all_of(
        tokens.begin() + std::ptrdiff_t(begin), tokens.begin() + std::ptrdiff_t(end),
        [&](const std::string& t) { return decimals ? IsDecimal(t) : IsInteger(t, true); });
}

// The body, one element per line as every OFF writer puts it. OpenMesh reads a vertex's
// coordinates (and normal) as tokens, then the rest of its line: a colour (COFF) and two
// texture coordinates (STOFF), the last two values; without either it drops the rest.
void CheckOffVertices(LineReader& r, std::uint64_t vertices, const OffKeyword& keyword) {
    const std::size_t needed = keyword.normals ? 6 : 3;
    const std::vector<std::string>& tokens = r.tokens;
    for (std::uint64_t v = 0; v < vertices; ++v) {
        if (!r.NextTokens()) {
            r.Fail("the file ends before the last vertex");
        }
        if (tokens.size() < needed ||
            !std::all_of(tokens.begin(), tokens.begin() + needed,
                         [](const std::string& t) { return IsDecimal(t); })) {
            r.Fail("vertex " + std::to_string(v) + ": expected " + std::to_string(needed) +
                   " numbers (coordinates" + (keyword.normals ? " and normal)" : ")"));
        }
        const std::size_t uv = keyword.texcoords ? 2 : 0;
        if (keyword.texcoords &&
            (tokens.size() < needed + 2 || !IsDecimal(tokens[tokens.size() - 2]) ||
             !IsDecimal(tokens.back()) || (!keyword.colors && tokens.size() != needed + 2))) {
            r.Fail("vertex " + std::to_string(v) +
                   ": expected its two texture coordinates last on its line (STOFF)");
        }
        if (keyword.colors && (tokens.size() - needed - uv > 4 ||
                               (uv && !IsOffColour(tokens, needed, tokens.size() - uv)))) {
            r.Fail("vertex " + std::to_string(v) +
                   ": a colour is 3 or 4 integers, or 3 or 4 decimals (COFF)");
        }
    }
}

// OpenMesh reads a face's count and indices as tokens, then, with colours (COFF), the rest
// of the line as the colour (at most 4 values, or it complains on std::cerr); without them
// it drops nothing, so a value more on a line would be taken for the next face's count.
void CheckOffFaces(LineReader& r, std::uint64_t vertices, std::uint64_t faces, bool colors) {
    const std::vector<std::string>& tokens = r.tokens;
    for (std::uint64_t f = 0; f < faces; ++f) {
        if (!r.NextTokens()) {
            r.Fail("the file ends before the last face");
        }
        std::uint64_t size = 0;
        if (!ParseCount(tokens[0], size) || size < 1 || size + 1 > tokens.size()) {
            r.Fail("face " + std::to_string(f) + ": expected its vertex count and that many " +
                   "vertex indices on one line");
        }
        for (std::size_t k = 1; k <= size; ++k) {
            r.CheckVertexIndex("face", f, tokens[k], vertices);
        }
        if (!colors && tokens.size() != size + 1) {
            r.Fail("face " + std::to_string(f) + ": " + std::to_string(tokens.size() - size - 1) +
                   " value(s) after its indices (only a COFF file has face colours)");
        }
        if (colors && tokens.size() > size + 5) {
            r.Fail("face " + std::to_string(f) + ": a colour has at most 4 values");
        }
    }
}

} // namespace

void CheckOffFile(std::istream& in, const std::string& name) {
    CheckFromHere(in, name, [](LineReader& r) {
        const OffKeyword keyword = ParseOffKeyword(r);
        const OffCounts counts = ParseOffCounts(r);
        CheckOffVertices(r, counts.vertices, keyword);
        CheckOffFaces(r, counts.vertices, counts.faces, keyword.colors);
    });
}

} // namespace internal
} // namespace io
} // namespace isubd
