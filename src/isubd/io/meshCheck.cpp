#include "isubd/io/meshCheck.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdlib>

namespace isubd {
namespace io {
namespace internal {

void SplitInto(const std::string& text, std::vector<std::string>& tokens) {
    static const char* const kSpace = " \t\r\v\f\n";
    std::size_t n = 0;
    for (std::size_t begin = text.find_first_not_of(kSpace); begin != std::string::npos;) {
        const std::size_t end = std::min(text.find_first_of(kSpace, begin), text.size());
        if (n == tokens.size()) {
            tokens.emplace_back();
        }
        tokens[n++].assign(text, begin, end - begin);
        begin = text.find_first_not_of(kSpace, end);
    }
    tokens.resize(n);
}

std::vector<std::string> Split(const std::string& text) {
    std::vector<std::string> tokens;
    SplitInto(text, tokens);
    return tokens;
}

bool ParseCount(const std::string& token, std::uint64_t& value) {
    if (token.empty() || token.size() > 18 ||
        token.find_first_not_of("0123456789") != std::string::npos) {
        return false;
    }
    value = std::strtoull(token.c_str(), nullptr, 10);
    return true;
}

void LineReader::CheckVertexIndex(const std::string& kind, std::uint64_t row,
                                  const std::string& token, std::uint64_t vertices) const {
    std::uint64_t index = 0;
    if (!ParseCount(token, index) || index >= vertices) {
        Fail(kind + " " + std::to_string(row) + ": vertex index '" + token.substr(0, 20) +
             "' is not one of the " + std::to_string(vertices) + " vertices");
    }
}

bool IsInteger(const std::string& token, bool isSigned) {
    const std::size_t digits = isSigned && !token.empty() && (token[0] == '-' || token[0] == '+');
    if (token.size() == digits || token.size() > digits + 10 ||
        token.find_first_not_of("0123456789", digits) != std::string::npos) {
        return false;
    }
    const long long value = std::strtoll(token.c_str(), nullptr, 10);
    return isSigned ? value >= INT32_MIN && value <= INT32_MAX : value <= UINT32_MAX;
}

bool IsDecimal(const std::string& token) {
    std::size_t i = token.empty() || (token[0] != '-' && token[0] != '+') ? 0 : 1;
    auto digits = [&] {
        const std::size_t from = i;
        while (i < token.size() && token[i] >= '0' && token[i] <= '9') {
            ++i;
        }
        return i - from;
    };
    std::size_t mantissa = digits();
    if (i < token.size() && token[i] == '.') {
        ++i;
        mantissa += digits();
    }
    if (mantissa == 0) {
        return false;
    }
    if (i < token.size() && (token[i] == 'e' || token[i] == 'E')) {
        ++i;
        i += i < token.size() && (token[i] == '-' || token[i] == '+');
        if (digits() == 0) {
            return false;
        }
    }
    // OpenMesh reads coordinates as float: a value beyond float's range fails the stream.
    return i == token.size() && std::fabs(std::strtod(token.c_str(), nullptr)) <= FLT_MAX;
}

std::uint64_t RemainingBytes(std::istream& in) {
    const std::streampos here = in.tellg();
    in.seekg(0, std::ios::end);
    const std::streampos end = in.tellg();
    in.seekg(here);
    return end > here ? static_cast<std::uint64_t>(end - here) : 0;
}

} // namespace internal
} // namespace io
} // namespace isubd
