#include "isubd/io/polylineObj.h"

#include "isubd/io/atomicFile.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace isubd {
namespace io {

namespace {

[[noreturn]] void Fail(const std::string& path, int line, const std::string& reason) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + reason);
}

// Parses an `l` index token ("7", "-1", "7/3") into a 0-based index.
int ParseIndex(const std::string& path, int line, const std::string& token, int numVertices) {
    std::string head = token.substr(0, token.find('/'));
    std::size_t used = 0;
    long value = 0;
    try {
        value = std::stol(head, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != head.size() || value == 0) {
        Fail(path, line, "bad vertex index '" + token + "'");
    }
    long index = value > 0 ? value - 1 : numVertices + value;
    if (index < 0 || index >= numVertices) {
        Fail(path, line,
             "vertex index " + head + " is out of range (" + std::to_string(numVertices) +
                 " vertices so far)");
    }
    return static_cast<int>(index);
}

} // namespace

Polyline ReadPolylineObj(const std::string& path) {
    std::ifstream in(path);
    if (!in) {
        throw std::runtime_error(path + ": cannot open file");
    }
    std::vector<far::Point3d> vertices;
    std::vector<int> indices;
    int lLine = 0;
    std::string text;
    for (int line = 1; std::getline(in, text); ++line) {
        std::istringstream words(text);
        std::string keyword;
        if (!(words >> keyword) || keyword[0] == '#') {
            continue;
        }
        if (keyword == "v") {
            far::Point3d p;
            std::string token;
            for (int i = 0; i < 3; ++i) {
                if (!(words >> token)) {
                    Fail(path, line, "a 'v' line needs three coordinates");
                }
                char* end = nullptr;
                p[i] = std::strtod(token.c_str(), &end);
                if (end == token.c_str() || *end != '\0') {
                    Fail(path, line, "bad coordinate '" + token + "'");
                }
                if (!std::isfinite(p[i])) {
                    Fail(path, line, "coordinate '" + token + "' is not finite");
                }
            }
            vertices.push_back(p);
        } else if (keyword == "l") {
            if (lLine != 0) {
                Fail(path, line,
                     "a second 'l' line (the first is on line " + std::to_string(lLine) +
                         "); isubd curve reads one polyline");
            }
            lLine = line;
            std::string token;
            while (words >> token) {
                indices.push_back(ParseIndex(path, line, token, static_cast<int>(vertices.size())));
            }
            if (indices.size() < 2) {
                Fail(path, line, "an 'l' line needs at least two vertices");
            }
        }
    }
    if (in.bad()) {
        throw std::runtime_error(path + ": read error");
    }
    Polyline polyline;
    if (lLine == 0) {
        polyline.points = vertices;
    } else {
        polyline.closed = indices.size() > 2 && indices.front() == indices.back();
        if (polyline.closed) {
            indices.pop_back();
        }
        for (int i : indices) {
            polyline.points.push_back(vertices[i]);
        }
    }
    if (polyline.points.size() < 2) {
        throw std::runtime_error(path + ": no polyline (need at least two 'v' lines)");
    }
    return polyline;
}

void WritePolylineObj(const std::string& path, const Polyline& polyline) {
    WriteFileAtomically(path, [&](std::ostream& out) {
        out << "# written by isubd: " << polyline.points.size() << " points, "
            << (polyline.closed ? "closed" : "open") << "\n";
        out << std::setprecision(std::numeric_limits<double>::max_digits10);
        for (const far::Point3d& p : polyline.points) {
            out << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
        }
        out << 'l';
        for (std::size_t i = 0; i < polyline.points.size(); ++i) {
            out << ' ' << i + 1;
        }
        if (polyline.closed) {
            out << " 1";
        }
        out << '\n';
    });
}

} // namespace io
} // namespace isubd
