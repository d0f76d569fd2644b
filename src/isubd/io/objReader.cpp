#include "isubd/io/objReader.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace isubd {
namespace io {

namespace {

[[noreturn]] void Fail(const std::string& path, int line, const std::string& reason) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + reason);
}

// "7", "-1", "7/3", "7//2" -> a 0-based vertex index.
int ParseIndex(const std::string& path, int line, const std::string& token, int numVertices) {
    const std::string head = token.substr(0, token.find('/'));
    char* end = nullptr;
    const long value = std::strtol(head.c_str(), &end, 10);
    if (head.empty() || *end != '\0' || value == 0) {
        Fail(path, line, "bad vertex index '" + token + "'");
    }
    const long index = value > 0 ? value - 1 : numVertices + value;
    if (index < 0 || index >= numVertices) {
        Fail(path, line,
             "vertex index " + head + " is out of range (" + std::to_string(numVertices) +
                 " vertices so far)");
    }
    return static_cast<int>(index);
}

} // namespace

ObjData ReadObj(const std::string& path) {
    std::ifstream in(path);
    if (!in) {
        throw std::runtime_error(path + ": cannot open file");
    }
    return ReadObj(in, path);
}

ObjData ReadObj(std::istream& in, const std::string& path) {
    ObjData data;
    std::string text;
    for (int line = 1; std::getline(in, text); ++line) {
        std::istringstream words(text);
        std::string keyword;
        if (!(words >> keyword) || keyword[0] == '#') {
            continue;
        }
        const int numVertices = static_cast<int>(data.vertices.size());
        if (keyword == "v") {
            stencils::Point3d p;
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
            data.vertices.push_back(p);
        } else if (keyword == "f" || keyword == "l") {
            std::vector<int> indices;
            std::string token;
            while (words >> token) {
                indices.push_back(ParseIndex(path, line, token, numVertices));
            }
            if (keyword == "f") {
                if (indices.size() < 3) {
                    Fail(path, line, "a face needs at least three vertices");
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
        } else if (keyword == "t") {
            std::string rest;
            std::getline(words, rest);
            data.tags.push_back(rest.substr(rest.find_first_not_of(" \t") == std::string::npos
                                                ? rest.size()
                                                : rest.find_first_not_of(" \t")));
            data.tagLines.push_back(line);
        }
    }
    if (in.bad()) {
        throw std::runtime_error(path + ": read error");
    }
    return data;
}

} // namespace io
} // namespace isubd
