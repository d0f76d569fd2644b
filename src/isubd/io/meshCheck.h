#ifndef ISUBD_IO_MESH_CHECK_H
#define ISUBD_IO_MESH_CHECK_H

#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

// OpenMesh 9 reads PLY and OFF files as a stream of tokens and trusts every count in them:
// a count that lands on the wrong token (a stray value, a list it skips, a header it
// misparses) makes it read up to 2^32 indices of one face, which is seconds of work and
// gigabytes of memory from a file of a few bytes (the mesh fuzzer found several such
// files). So the file is checked first against a model of what OpenMesh will read, and
// anything on which the two could disagree is refused, naming the line: plyCheck.cpp and
// offCheck.cpp hold the two models, this the reading and the token syntax they share.
// (Internal to io's .cpp files: not installed.)

namespace isubd {
namespace io {
namespace internal {

// Headers longer than this are refused rather than scanned (real ones have a few lines).
constexpr int kMaxHeaderLines = 1000;

// The words of a line, into `tokens` (whose strings are reused: bodies have millions of
// lines, and a stream per line made the check several times slower than OpenMesh's read).
void SplitInto(const std::string& text, std::vector<std::string>& tokens);

std::vector<std::string> Split(const std::string& text);

// The file under check, line by line; failures name it and the line.
struct LineReader {
    LineReader(std::istream& stream, const std::string& fileName)
        : in(stream)
        , name(fileName) {}

    std::istream& in;
    const std::string& name;
    int line = 0;
    std::streamoff lineStart = 0; // where the last header line read starts

    [[noreturn]] void Fail(const std::string& why) const {
        throw std::runtime_error(name + ":" + std::to_string(line) + ": " + why);
    }
    // The next line, without a trailing '\r'; false at the end of the input.
    bool Next(std::string& text) {
        if (!std::getline(in, text)) {
            return false;
        }
        ++line;
        if (!text.empty() && text.back() == '\r') {
            text.pop_back();
        }
        return true;
    }
    // The next header line; fails at the end of the input or of a plausible header.
    std::string NextHeaderLine(const char* what) {
        std::string text;
        lineStart = in.tellg(); // not for body lines: a seek per line is slow
        if (line >= kMaxHeaderLines || !Next(text)) {
            ++line;
            Fail(std::string("the header ends before ") + what);
        }
        return text;
    }
    // The words of the next line that has any, into `tokens`; false at the end of the input.
    bool NextTokens() {
        while (Next(lineText)) {
            SplitInto(lineText, tokens);
            if (!tokens.empty()) {
                return true;
            }
        }
        return false;
    }
    std::vector<std::string> tokens; // of the last NextTokens()

    // A face's vertex index: digits, below the vertex count (OpenMesh reads an unsigned).
    // `kind` and `row` name the row in the message.
    void CheckVertexIndex(const std::string& kind, std::uint64_t row, const std::string& token,
                          std::uint64_t vertices) const;
    std::string lineText; // NextTokens()'s line buffer
};

// A count: digits only, at most 18 of them (so that sums cannot overflow).
bool ParseCount(const std::string& token, std::uint64_t& value);

// Token syntax as the C++ stream extractors OpenMesh uses read it: a token they would stop
// inside ("1.5" for an integer, "1e5x") would leave its rest as the next value, and one
// they cannot read ("nan", "0x1p3", a float overflow) would fail the stream, after which
// OpenMesh loops with stale counts.
bool IsInteger(const std::string& token, bool isSigned);
bool IsDecimal(const std::string& token);

// The bytes from where `in` is to its end (it is left where it was).
std::uint64_t RemainingBytes(std::istream& in);

// Runs `check` on a LineReader of `in` from where `in` is, then puts `in` back there for
// OpenMesh.
template <class CHECK>
void CheckFromHere(std::istream& in, const std::string& name, CHECK check) {
    const std::streampos start = in.tellg();
    LineReader reader{in, name};
    check(reader);
    in.clear();
    in.seekg(start);
}

} // namespace internal
} // namespace io
} // namespace isubd

#endif // ISUBD_IO_MESH_CHECK_H
