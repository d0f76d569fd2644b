#include "isubd/tools/limitJob.h"

#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/io/atomicFile.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace isubd {
namespace tools {

namespace {

// The shortest text that reads back as the same double; returns its end (at most 24 chars).
char* PutNumber(char* at, double x) {
    return std::to_chars(at, at + 32, x).ptr;
}

// The whitespace-separated words of a line, up to a `#`.
std::vector<std::string_view> GetWords(std::string_view line) {
    line = line.substr(0, line.find('#'));
    std::vector<std::string_view> words;
    const char* space = " \t\r\f\v";
    for (std::size_t at = line.find_first_not_of(space); at != std::string_view::npos;) {
        const std::size_t end = std::min(line.find_first_of(space, at), line.size());
        words.push_back(line.substr(at, end - at));
        at = line.find_first_not_of(space, end);
    }
    return words;
}

// The whole word as a T (from_chars: no locale, no leading space or '+'): no error,
// std::errc::invalid_argument, or std::errc::result_out_of_range.
template <class T>
std::errc ParseWord(std::string_view word, T& value) {
    const char* end = word.data() + word.size();
    const std::from_chars_result r = std::from_chars(word.data(), end, value);
    return r.ec == std::errc() && r.ptr != end ? std::errc::invalid_argument : r.ec;
}

// s or t of a location; returns the reason it is refused, or an empty string.
std::string CheckParameter(const char* name, std::string_view word, double& value) {
    const std::string quoted = std::string(name) + " = " + std::string(word);
    const std::errc error = ParseWord(word, value);
    if (error == std::errc::result_out_of_range) {
        return quoted + " is beyond a double's range";
    }
    if (error != std::errc()) {
        return std::string(name) + " '" + std::string(word) + "' is not a number";
    }
    if (!std::isfinite(value)) {
        return quoted + " is not finite";
    }
    if (value < 0 || value > 1) {
        return quoted + " is outside [0, 1]";
    }
    return {};
}

// Why a `face s t` line is refused (empty if it is not), its location appended otherwise.
std::string ParseLine(const std::vector<std::string_view>& words,
                      const std::vector<char>& ptexHoles, LimitLocations& out) {
    if (words.size() != 3) {
        return "expected 'face s t', got " + std::to_string(words.size()) + " words";
    }
    long long face = 0;
    double s = 0, t = 0;
    const std::errc faceError = ParseWord(words[0], face);
    if (faceError == std::errc::invalid_argument) {
        return "ptex face '" + std::string(words[0]) + "' is not an integer";
    }
    const auto numPtex = static_cast<long long>(ptexHoles.size());
    if (faceError != std::errc() || face < 0 || face >= numPtex) {
        return "ptex face " + std::string(words[0]) + " is out of range (" +
               std::to_string(numPtex) + " ptex faces)";
    }
    if (ptexHoles[std::size_t(face)]) {
        return "ptex face " + std::to_string(face) + " is on a hole";
    }
    std::string reason = CheckParameter("s", words[1], s);
    if (reason.empty()) {
        reason = CheckParameter("t", words[2], t);
    }
    if (reason.empty()) {
        out.faces.push_back(static_cast<int>(face));
        out.s.push_back(s);
        out.t.push_back(t);
    }
    return reason;
}

} // namespace

LimitLocations ReadLimitLocations(const std::string& path, const std::vector<char>& ptexHoles) {
    std::ifstream in(path);
    if (!in) {
        throw std::runtime_error(path + ": cannot open file");
    }
    LimitLocations out;
    std::string line;
    for (long long number = 1; std::getline(in, line); ++number) {
        const std::vector<std::string_view> words = GetWords(line);
        if (words.empty()) {
            continue;
        }
        const std::string reason = ParseLine(words, ptexHoles, out);
        if (!reason.empty()) {
            throw std::invalid_argument(path + ":" + std::to_string(number) + ": " + reason);
        }
    }
    if (in.bad()) {
        throw std::runtime_error(path + ": cannot read file");
    }
    if (out.GetNumLocations() == 0) {
        throw std::runtime_error(path + ": no locations (one 'face s t' line each)");
    }
    return out;
}

LimitLocations GetRandomLocations(int count, std::uint64_t seed,
                                  const std::vector<char>& ptexHoles) {
    if (count < 1) {
        throw std::invalid_argument(std::to_string(count) + " random locations: need at least 1");
    }
    std::vector<std::uint64_t> open;
    for (std::size_t p = 0; p < ptexHoles.size(); ++p) {
        if (!ptexHoles[p]) {
            open.push_back(p);
        }
    }
    if (open.empty()) {
        throw std::invalid_argument("no random locations: every ptex face is a hole");
    }
    // The engine's output is fixed by the standard, the standard distributions' are not
    // (libstdc++ and libc++ differ): so the bits are mapped here, the same everywhere.
    std::mt19937_64 random(seed);
    const auto unit = [&random] { return double(random() >> 11) * 0x1p-53; };
    LimitLocations out;
    for (int k = 0; k < count; ++k) {
        const std::uint64_t pick = ((random() >> 32) * open.size()) >> 32;
        out.faces.push_back(static_cast<int>(open[pick]));
        out.s.push_back(unit());
        out.t.push_back(unit());
    }
    return out;
}

void WriteLimitLocations(const std::string& path, const LimitLocations& locations,
                         const std::string& comment) {
    io::WriteFileAtomically(path, [&](std::ostream& out) {
        out << "# " << comment << "\n";
        char line[80];
        for (std::size_t i = 0; i < locations.GetNumLocations(); ++i) {
            char* at = std::to_chars(line, line + 12, locations.faces[i]).ptr;
            *at++ = ' ';
            at = PutNumber(at, locations.s[i]);
            *at++ = ' ';
            at = PutNumber(at, locations.t[i]);
            *at++ = '\n';
            out.write(line, at - line);
        }
    });
}

LimitValues EvaluateLimit(const TableJob& job, const LimitLocations& locations, double tolerance) {
    using Factory = far::LimitStencilTableFactory;
    // One array per run of locations on the same ptex face, as Far's callers group them.
    std::vector<Factory::LocationArrayReal<double>> arrays;
    for (std::size_t i = 0, n = locations.GetNumLocations(); i < n;) {
        std::size_t end = i + 1;
        while (end < n && locations.faces[end] == locations.faces[i]) {
            ++end;
        }
        arrays.push_back(
            {locations.faces[i], static_cast<int>(end - i), &locations.s[i], &locations.t[i]});
        i = end;
    }
    Factory::LocationOptions options;
    options.tolerance = tolerance;
    options.generateDoubleTable = true;
    const Factory::LocationResult result = Factory::Create(*job.refiner, arrays, options);
    const far::LimitStencilTableDouble& table = *result.tableDouble;
    if (table.GetNumControlVertices() != static_cast<int>(job.mesh.points.size())) {
        throw std::logic_error("the limit table is not over the mesh's control points");
    }
    LimitValues values;
    values.positions.resize(locations.GetNumLocations());
    values.du.resize(locations.GetNumLocations());
    values.dv.resize(locations.GetNumLocations());
    table.UpdateValues(job.mesh.points.data(), values.positions.data());
    table.UpdateDerivs(job.mesh.points.data(), values.du.data(), values.dv.data());
    values.deepestLevel = result.deepestLevel;
    values.numAtVertices = result.numAtVertices;
    values.numInterpolated = result.numInterpolated;
    return values;
}

void WriteLimitValues(const std::string& path, const LimitValues& values) {
    io::WriteFileAtomically(path, [&](std::ostream& out) {
        char line[9 * 32];
        for (std::size_t i = 0; i < values.positions.size(); ++i) {
            char* at = line;
            for (const stencils::Point3d* p :
                 {&values.positions[i], &values.du[i], &values.dv[i]}) {
                for (int k = 0; k < 3; ++k) {
                    at = PutNumber(at, (*p)[k]);
                    *at++ = ' ';
                }
            }
            at[-1] = '\n';
            out.write(line, at - line);
        }
    });
}

} // namespace tools
} // namespace isubd
