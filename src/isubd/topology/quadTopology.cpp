#include "isubd/topology/quadTopology.h"

#include "isubd/topology/halfEdges.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace isubd {
namespace topology {

namespace {

std::string EdgeName(int a, int b) {
    return "edge (" + std::to_string(a) + ", " + std::to_string(b) + ")";
}

} // namespace

void CheckFace(int face, const int* vertices, int size, int numVertices) {
    for (int k = 0; k < size; ++k) {
        if (vertices[k] < 0 || vertices[k] >= numVertices) {
            throw std::invalid_argument("face " + std::to_string(face) + ": vertex index " +
                                        std::to_string(vertices[k]) + " is out of range (" +
                                        std::to_string(numVertices) + " vertices)");
        }
        for (int j = 0; j < k; ++j) {
            if (vertices[j] == vertices[k]) {
                throw std::invalid_argument("face " + std::to_string(face) + " repeats vertex " +
                                            std::to_string(vertices[k]));
            }
        }
    }
}

QuadTopology QuadTopology::Create(int numVertices, const std::vector<int>& faceVertices) {
    if (faceVertices.size() % 4 != 0) {
        throw std::invalid_argument("quad topology needs four vertices per face");
    }
    const int numFaces = static_cast<int>(faceVertices.size() / 4);
    for (int f = 0; f < numFaces; ++f) {
        CheckFace(f, &faceVertices[4 * f], 4, numVertices);
    }
    // Each corner's edge is named by the first corner (in face order) that has it, so that
    // numbering edges in the order of those corners is Far's first-appearance order.
    const int numCorners = static_cast<int>(faceVertices.size());
    std::vector<int> faceOffsets(numFaces + 1);
    for (int f = 0; f <= numFaces; ++f) {
        faceOffsets[f] = 4 * f;
    }
    const std::vector<int> next = internal::NextCorners(faceOffsets);
    std::vector<int> firstCorner(numCorners);
    internal::ForEachEdge(faceVertices, next, numCorners, numVertices,
                          [&](const int* uses, int count) {
                              for (int k = 0; k < count; ++k) {
                                  firstCorner[uses[k]] = uses[0];
                              }
                          });
    std::vector<int> faceEdges(faceVertices.size());
    std::vector<int> edgeVertices;
    edgeVertices.reserve(faceVertices.size() + 8);
    for (int i = 0; i < numCorners; ++i) {
        if (firstCorner[i] == i) {
            faceEdges[i] = static_cast<int>(edgeVertices.size() / 2);
            edgeVertices.push_back(faceVertices[i]);
            edgeVertices.push_back(faceVertices[next[i]]);
        } else {
            faceEdges[i] = faceEdges[firstCorner[i]];
        }
    }
    return CreateWithEdges(numVertices, faceVertices, std::move(faceEdges), std::move(edgeVertices),
                           {});
}

QuadTopology QuadTopology::CreateWithEdges(int numVertices, std::vector<int> faceVertices,
                                           std::vector<int> faceEdges,
                                           std::vector<int> edgeVertices,
                                           std::vector<unsigned char> edgeDirections,
                                           bool complete) {
    QuadTopology t;
    t._numVertices = numVertices;
    t._faceVerts = std::move(faceVertices);
    t._faceEdges = std::move(faceEdges);
    t._edgeVerts = std::move(edgeVertices);
    t._edgeDirections = std::move(edgeDirections);
    t._edgeDirections.resize(t._edgeVerts.size() / 2, 0);
    if (complete) {
        t.Complete();
    }
    return t;
}

void QuadTopology::Complete() {
    if (!_complete) {
        BuildDerived();
        _complete = true;
    }
}

void QuadTopology::BuildDerived() {
    BuildEdgeFaces();
    BuildFaceAdjacency();
    BuildVertexFans();
    _numIrregular = 0;
    for (int v = 0; v < _numVertices; ++v) {
        _numIrregular += !IsVertexRegular(v);
    }
}

// Edge-faces, checking that each edge has at most two faces, traversed oppositely.
void QuadTopology::BuildEdgeFaces() {
    const int numFaces = GetNumFaces();
    _edgeFaces.assign(2 * GetNumEdges(), -1);
    for (int f = 0; f < numFaces; ++f) {
        for (int k = 0; k < 4; ++k) {
            const int e = _faceEdges[4 * f + k];
            const int a = _edgeVerts[2 * e], b = _edgeVerts[2 * e + 1];
            if (_edgeFaces[2 * e] < 0) {
                _edgeFaces[2 * e] = f;
            } else if (_edgeFaces[2 * e + 1] < 0) {
                const int other = _edgeFaces[2 * e];
                const int* ov = &_faceVerts[4 * other];
                const int* fv = &_faceVerts[4 * f];
                int ok = 0;
                for (int j = 0; j < 4; ++j) {
                    // The second face must traverse the edge against the first one.
                    ok += (ov[j] == a && ov[(j + 1) % 4] == b && fv[k] == b) ||
                          (ov[j] == b && ov[(j + 1) % 4] == a && fv[k] == a);
                }
                if (!ok) {
                    throw std::invalid_argument(
                        "faces " + std::to_string(other) + " and " + std::to_string(f) +
                        " traverse " + EdgeName(a, b) +
                        " in the same direction (inconsistent orientation)");
                }
                _edgeFaces[2 * e + 1] = f;
            } else {
                throw std::invalid_argument("non-manifold " + EdgeName(a, b) + ": faces " +
                                            std::to_string(_edgeFaces[2 * e]) + ", " +
                                            std::to_string(_edgeFaces[2 * e + 1]) + " and " +
                                            std::to_string(f) + " share it");
            }
        }
    }
}

// Face adjacency across each local edge.
void QuadTopology::BuildFaceAdjacency() {
    const int numFaces = GetNumFaces();
    _faceAdjacency.assign(4 * numFaces, -1);
    for (int f = 0; f < numFaces; ++f) {
        for (int k = 0; k < 4; ++k) {
            const int e = _faceEdges[4 * f + k];
            const int g = _edgeFaces[2 * e] == f ? _edgeFaces[2 * e + 1] : _edgeFaces[2 * e];
            if (g < 0) {
                continue;
            }
            for (int j = 0; j < 4; ++j) {
                if (_faceEdges[4 * g + j] == e) {
                    _faceAdjacency[4 * f + k] = 4 * g + j;
                }
            }
        }
    }
}

// Vertex-face incidences, then each vertex's fan ordered counter-clockwise.
void QuadTopology::BuildVertexFans() {
    std::vector<int> count(_numVertices + 1, 0);
    for (int v : _faceVerts) {
        ++count[v + 1];
    }
    for (int v = 0; v < _numVertices; ++v) {
        count[v + 1] += count[v];
    }
    std::vector<int> incident(_faceVerts.size());
    {
        std::vector<int> fill(count.begin(), count.end() - 1);
        for (int i = 0; i < static_cast<int>(_faceVerts.size()); ++i) {
            incident[fill[_faceVerts[i]]++] = i; // 4 * face + corner
        }
    }
    _vertFaceOffsets = std::move(count);
    _vertFaces.resize(_faceVerts.size());
    _vertFaceCorners.resize(_faceVerts.size());
    _vertEdgeOffsets.assign(_numVertices + 1, 0);
    // A ring has an edge per face, and one more at each boundary vertex: as many as there
    // are boundary edges (a 512 x 512 grid's 2048 made the vector grow, a copy of 16 MB).
    std::size_t boundaryEdges = 0;
    for (int e = 0; e < GetNumEdges(); ++e) {
        boundaryEdges += _edgeFaces[2 * e + 1] < 0;
    }
    _vertEdges.clear();
    _vertEdges.reserve(_faceVerts.size() + boundaryEdges);
    _vertBoundary.assign(_numVertices, 0);
    for (int v = 0; v < _numVertices; ++v) {
        _vertEdgeOffsets[v] = static_cast<int>(_vertEdges.size());
        OrderFan(v, incident);
    }
    _vertEdgeOffsets[_numVertices] = static_cast<int>(_vertEdges.size());
}

void QuadTopology::OrderFan(int v, const std::vector<int>& incident) {
    const int begin = _vertFaceOffsets[v], end = _vertFaceOffsets[v + 1];
    if (begin == end) {
        return; // isolated vertex
    }
    // Start where the clockwise neighbour is missing (a boundary), else at the first.
    int start = incident[begin];
    for (int i = begin; i < end; ++i) {
        if (!HasFaceNeighbor(incident[i] >> 2, incident[i] & 3)) {
            start = incident[i];
            _vertBoundary[v] = 1;
            break;
        }
    }
    int walked = 0;
    int current = start;
    bool boundaryReached = false;
    while (true) {
        const int f = current >> 2, c = current & 3;
        _vertFaces[begin + walked] = f;
        _vertFaceCorners[begin + walked] = static_cast<unsigned char>(c);
        _vertEdges.push_back(_faceEdges[4 * f + c]);
        ++walked;
        const int incoming = (c + 3) % 4;
        if (!HasFaceNeighbor(f, incoming)) {
            _vertEdges.push_back(_faceEdges[4 * f + incoming]);
            boundaryReached = true;
            break;
        }
        const int g = GetFaceNeighbor(f, incoming);
        const int gEdge = GetFaceNeighborEdge(f, incoming);
        const int next = 4 * g + gEdge; // v is the start of g's shared edge
        if (next == start || walked > end - begin) {
            break;
        }
        current = next;
    }
    if (walked != end - begin || (boundaryReached != (_vertBoundary[v] != 0))) {
        throw std::invalid_argument("non-manifold vertex " + std::to_string(v) +
                                    ": its faces form more than one fan");
    }
}

void QuadTopology::ReleaseDerived() {
    for (std::vector<int>* v : {&_edgeFaces, &_faceAdjacency, &_vertFaceOffsets, &_vertFaces,
                                &_vertEdgeOffsets, &_vertEdges}) {
        std::vector<int>().swap(*v);
    }
    std::vector<unsigned char>().swap(_vertFaceCorners);
    std::vector<unsigned char>().swap(_vertBoundary);
    _complete = false;
}

int QuadTopology::FindEdge(int a, int b) const {
    for (int i = 0; i < GetNumVertexEdges(a); ++i) {
        const int e = GetVertexEdge(a, i);
        if (_edgeVerts[2 * e] == b || _edgeVerts[2 * e + 1] == b) {
            return e;
        }
    }
    return -1;
}

namespace {

bool IsFractional(float sharpness) {
    return sharpness > 0.0f && sharpness < 1.0f;
}

// Sets one element's sharpness, sizing the vector on the first non-zero value and keeping
// the count of fractional elements.
void SetSharpness(std::vector<float>& values, int size, int index, float sharpness,
                  int& numFractional) {
    if (values.empty()) {
        if (!(sharpness > 0.0f)) {
            return;
        }
        values.assign(size, 0.0f);
    }
    numFractional += int(IsFractional(sharpness)) - int(IsFractional(values[index]));
    values[index] = sharpness;
}

} // namespace

void QuadTopology::SetEdgeSharpness(int edge, float sharpness) {
    SetSharpness(_edgeSharpness, GetNumEdges(), edge, sharpness, _numFractional);
}

void QuadTopology::SetVertexSharpness(int vertex, float sharpness) {
    SetSharpness(_vertexSharpness, _numVertices, vertex, sharpness, _numFractional);
}

void QuadTopology::SetFaceHole(int face, bool hole) {
    if (_faceHole.empty()) {
        if (!hole) {
            return;
        }
        _faceHole.assign(GetNumFaces(), 0);
    }
    _faceHole[face] = hole ? 1 : 0;
}

void QuadTopology::SetTwins(std::vector<std::array<int, 2>> vertexTwins,
                            std::vector<std::array<int, 2>> edgeTwins,
                            std::vector<unsigned char> onCrease) {
    if (!onCrease.empty() && onCrease.size() != edgeTwins.size()) {
        throw std::logic_error("SetTwins: one crease flag per edge twin");
    }
    _vertexTwins = std::move(vertexTwins);
    _edgeTwins = std::move(edgeTwins);
    _edgeTwinOnCrease = std::move(onCrease);
}

std::vector<int> QuadTopology::GetEmittedFaceVertices() const {
    if (!HasHoles() && !HasTwins()) {
        return _faceVerts;
    }
    std::vector<int> original;
    if (HasTwins()) {
        original.resize(_numVertices);
        for (int v = 0; v < _numVertices; ++v) {
            original[v] = v;
        }
        for (const auto& t : _vertexTwins) {
            original[t[0]] = t[1];
        }
    }
    std::vector<int> out;
    out.reserve(_faceVerts.size());
    for (int f = 0; f < GetNumFaces(); ++f) {
        if (!IsFaceHole(f)) {
            for (int k = 0; k < 4; ++k) {
                const int v = _faceVerts[4 * f + k];
                out.push_back(original.empty() ? v : original[v]);
            }
        }
    }
    return out;
}

QuadTopology::EmittedMesh QuadTopology::GetEmittedMesh() const {
    EmittedMesh mesh;
    mesh.faceVertices = GetEmittedFaceVertices();
    if (!HasTwins()) {
        return mesh;
    }
    // The twins' originals stand for them; the rest keep their order.
    std::vector<int> index(_numVertices, 0);
    for (const auto& t : _vertexTwins) {
        index[t[0]] = -1;
    }
    for (int v = 0; v < _numVertices; ++v) {
        if (index[v] == 0) {
            index[v] = static_cast<int>(mesh.vertices.size());
            mesh.vertices.push_back(v);
        }
    }
    for (int& v : mesh.faceVertices) {
        v = index[v];
    }
    return mesh;
}

QuadTopology::EmittedMesh QuadTopology::TakeEmittedMesh() {
    EmittedMesh mesh;
    if (HasHoles() || HasTwins()) {
        mesh = GetEmittedMesh();
    } else {
        mesh.faceVertices = std::move(_faceVerts);
    }
    Release();
    return mesh;
}

bool QuadTopology::AssignDirections(int* clashFace) {
    const int numFaces = GetNumFaces();
    std::vector<signed char> faceClass(numFaces, -1); // class of local edge 0
    std::vector<int> stack;
    bool consistent = true;
    for (int seed = 0; seed < numFaces; ++seed) {
        if (faceClass[seed] >= 0) {
            continue;
        }
        faceClass[seed] = 0;
        stack.push_back(seed);
        while (!stack.empty()) {
            const int f = stack.back();
            stack.pop_back();
            for (int k = 0; k < 4; ++k) {
                _edgeDirections[_faceEdges[4 * f + k]] =
                    static_cast<unsigned char>((faceClass[f] + k) % 2);
                if (!HasFaceNeighbor(f, k)) {
                    continue;
                }
                const int g = GetFaceNeighbor(f, k);
                const int expected = ((faceClass[f] + k) % 2 + GetFaceNeighborEdge(f, k)) % 2;
                if (faceClass[g] < 0) {
                    faceClass[g] = static_cast<signed char>(expected);
                    stack.push_back(g);
                } else if (faceClass[g] != expected && consistent) {
                    consistent = false;
                    if (clashFace) {
                        *clashFace = g;
                    }
                }
            }
        }
    }
    return consistent;
}

} // namespace topology
} // namespace isubd
