#include "isubd/far/refiner.h"

#include "isubd/far/levelCounts.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/stencils/kobbelt.h"
#include "isubd/stencils/polygonSplit.h"
#include "isubd/stencils/scheme.h"
#include "isubd/topology/faceVarying.h"
#include "isubd/topology/meshTopology.h"
#include "isubd/topology/nonManifold.h"

#include <opensubdiv/far/topologyDescriptor.h>

#include <algorithm>
#include <climits>
#include <stdexcept>

namespace isubd {
namespace far {

namespace {

// The descriptor's arrays, copied into owned ones (a null array with a zero count is empty).
topology::MeshTopology FromDescriptor(const OpenSubdiv::Far::TopologyDescriptor& d) {
    if (d.numVertices < 0 || d.numFaces < 0 || d.numCreases < 0 || d.numCorners < 0 ||
        d.numHoles < 0) {
        throw std::invalid_argument("the topology descriptor has a negative count");
    }
    if ((d.numFaces > 0 && (!d.numVertsPerFace || !d.vertIndicesPerFace)) ||
        (d.numCreases > 0 && !d.creaseVertexIndexPairs) ||
        (d.numCorners > 0 && !d.cornerVertexIndices) || (d.numHoles > 0 && !d.holeIndices)) {
        throw std::invalid_argument("the topology descriptor has a count without its array");
    }
    topology::MeshTopology mesh;
    mesh.numVertices = d.numVertices;
    mesh.faceSizes.assign(d.numVertsPerFace, d.numVertsPerFace + d.numFaces);
    long long numIndices = 0;
    for (int size : mesh.faceSizes) {
        if (size < 3) {
            break; // ValidateTopology names the face
        }
        numIndices += size;
    }
    // Clockwise faces: reversed, keeping each face's first corner first (as Far does).
    auto readCorners = [&](const int* indices, std::vector<int>& out) {
        out.assign(indices, indices + numIndices);
        std::size_t offset = 0;
        for (int size : mesh.faceSizes) {
            if (size < 3 || !d.isLeftHanded) {
                break;
            }
            std::reverse(out.begin() + offset + 1, out.begin() + offset + size);
            offset += size;
        }
    };
    readCorners(d.vertIndicesPerFace, mesh.faceVertices);
    auto checkVertex = [&](const char* what, int i, int v) {
        if (v < 0 || v >= d.numVertices) {
            throw std::invalid_argument(std::string(what) + " " + std::to_string(i) +
                                        " names vertex " + std::to_string(v) +
                                        ", which does not exist");
        }
    };
    // As Far's factory: crease and corner indices without their sharpness are not read.
    for (int i = 0; d.creaseWeights && i < d.numCreases; ++i) {
        const int a = d.creaseVertexIndexPairs[2 * i], b = d.creaseVertexIndexPairs[2 * i + 1];
        checkVertex("crease", i, a);
        checkVertex("crease", i, b);
        mesh.tags.creases.push_back(topology::CreaseTag{a, b, d.creaseWeights[i], 0});
    }
    for (int i = 0; d.cornerWeights && i < d.numCorners; ++i) {
        checkVertex("corner", i, d.cornerVertexIndices[i]);
        mesh.tags.corners.push_back(
            topology::CornerTag{d.cornerVertexIndices[i], d.cornerWeights[i], 0});
    }
    mesh.holes.assign(d.holeIndices, d.holeIndices + d.numHoles);
    if (d.numFVarChannels < 0 || (d.numFVarChannels > 0 && !d.fvarChannels)) {
        throw std::invalid_argument("the topology descriptor has a bad face-varying channel count");
    }
    for (int c = 0; c < d.numFVarChannels; ++c) {
        const auto& in = d.fvarChannels[c];
        if (in.numValues < 0 || (numIndices > 0 && !in.valueIndices)) {
            throw std::invalid_argument("face-varying channel " + std::to_string(c) +
                                        " of the topology descriptor has no values or indices");
        }
        topology::FVarChannel channel;
        channel.numValues = in.numValues;
        readCorners(in.valueIndices, channel.valueIndices);
        mesh.fvarChannels.push_back(std::move(channel));
    }
    return mesh;
}

void Append(std::vector<std::string>& to, const std::vector<std::string>& from) {
    to.insert(to.end(), from.begin(), from.end());
}

} // namespace

int GetDeepestLevelAllowed(int arity0, int arity1) {
    // Faces of one quad after L levels: (n m)^L; it must fit an int.
    const long long perLevel = static_cast<long long>(arity0) * arity1;
    long long faces = 1;
    int level = 0;
    while (level < Refiner::kDeepestBinaryLevel && faces * perLevel <= INT_MAX) {
        faces *= perLevel;
        ++level;
    }
    return level;
}

Refiner::Refiner(const stencils::Scheme& scheme, topology::QuadTopology level0, ControlMap map)
    : _scheme(scheme.Clone())
    , _level0(std::make_unique<topology::QuadTopology>(std::move(level0)))
    , _map(std::move(map)) {
    _scheme->Prepare(*_level0);
}

Refiner::~Refiner() = default;

int Refiner::GetNumControlVertices() const {
    return _map.IsIdentity() ? GetQuadLevel(0).GetNumVertices() : _map.numControlVertices;
}

namespace {

// Level 0 over the control vertices when it has vertices of its own: the split's rows
// (moved: a copy would hold them twice), and for each copy of the cut the row of the vertex
// it copies.
ControlMap MakeControlMap(int numControl, topology::SplitMesh* split,
                          const topology::ManifoldCut& cut) {
    ControlMap map;
    if (!split && cut.IsIdentity()) {
        return map;
    }
    map.numControlVertices = numControl;
    map.rows = split ? std::move(split->rows) : topology::IdentityRows(numControl);
    topology::CompressedRows& rows = map.rows;
    for (std::size_t v = cut.numInputVertices; v < cut.origin.size(); ++v) {
        const int o = cut.origin[v];
        for (int k = rows.offsets[o]; k < rows.offsets[o + 1]; ++k) {
            rows.Add(rows.indices[k], rows.weights[k]);
        }
        rows.EndRow();
    }
    return map;
}

} // namespace

std::unique_ptr<Refiner> Refiner::Create(const stencils::Scheme& scheme,
                                         const topology::MeshTopology& input,
                                         std::vector<std::string>* warnings, SplitRule rule) {
    const bool anyTopology = scheme.AcceptsAnyPolygons();
    topology::MeshTopology mesh = input;
    std::vector<std::string> notes = topology::CollapseRepeatedVertices(mesh);
    // A manifold input needs no cut (CutNonManifold's pass over the edges again).
    bool manifold = false;
    Append(notes, topology::ValidateTopology(mesh,
                                             anyTopology ? topology::NonManifold::Allow
                                                         : topology::NonManifold::Refuse,
                                             &manifold));
    std::unique_ptr<topology::SplitMesh> split;
    const topology::MeshTopology* quads = &mesh;
    // The input's own cut: the smooth split's rules read it, and the warning names the
    // input's vertices, which the user knows (the split adds some).
    topology::ManifoldCut inputCut;
    if (!mesh.IsAllQuads() && anyTopology) {
        if (!manifold) {
            inputCut = topology::CutNonManifold(mesh);
        }
        split = std::make_unique<topology::SplitMesh>(
            rule == SplitRule::Linear
                ? topology::SplitLinear(mesh)
                : stencils::SplitPolygons(mesh, inputCut, scheme.GetSplitOmega()));
        quads = &split->mesh;
    }
    topology::ManifoldCut cut;
    // The split of a manifold mesh is manifold (its new edges lie inside the old faces):
    // only a cut input needs its split cut again.
    if (anyTopology && !manifold) {
        cut = topology::CutNonManifold(*quads);
        if (!cut.IsIdentity()) {
            notes.push_back(split ? inputCut.warning : cut.warning);
            quads = &cut.mesh;
        }
    }
    topology::QuadTopology level0 = topology::ToQuadTopology(*quads, scheme.GetName());
    if (!quads->tags.IsEmpty()) {
        if (scheme.ModelsTags()) {
            Append(notes, topology::ApplyTags(quads->tags, level0));
        } else {
            notes.push_back("crease and corner tags are ignored by " + scheme.GetName());
        }
    }
    if (!cut.IsIdentity()) {
        topology::MarkCut(cut, level0);
    }
    Append(notes, scheme.GetWarnings(level0));
    auto refiner = std::make_unique<Refiner>(scheme, std::move(level0),
                                             MakeControlMap(input.numVertices, split.get(), cut));
    refiner->_numSplitLevels = split && rule == SplitRule::Smooth ? 1 : 0;
    if (split) {
        refiner->_splitFaceSizes = mesh.faceSizes;
    }
    if (warnings) {
        Append(*warnings, notes);
    }
    return refiner;
}

std::unique_ptr<Refiner> Refiner::Create(const stencils::Scheme& scheme,
                                         const OpenSubdiv::Far::TopologyDescriptor& descriptor,
                                         std::vector<std::string>* warnings, SplitRule rule) {
    return Create(scheme, FromDescriptor(descriptor), warnings, rule);
}

std::unique_ptr<Refiner> Refiner::CreateFaceVarying(const stencils::Scheme& scheme,
                                                    const topology::MeshTopology& input,
                                                    int channel, topology::FVarLinear mode,
                                                    SplitRule rule) {
    if (channel < 0 || channel >= static_cast<int>(input.fvarChannels.size())) {
        throw std::invalid_argument("the mesh has no face-varying channel " +
                                    std::to_string(channel));
    }
    // Faces degenerate as the vertices make them, channels in step.
    topology::MeshTopology mesh = input;
    topology::CollapseRepeatedVertices(mesh);
    topology::ValidateTopology(mesh, topology::NonManifold::Allow);
    std::vector<int> copyOf;
    const topology::MeshTopology values =
        topology::GetChannelTopology(mesh, channel, mode, &copyOf);
    const std::string name = "face-varying channel " + std::to_string(channel);
    try {
        std::unique_ptr<Refiner> refiner =
            mode == topology::FVarLinear::All
                ? Create(stencils::Kobbelt(0.0), values, nullptr, rule)
                : Create(scheme, values, nullptr, rule);
        if (!copyOf.empty()) {
            // The copies of repeated values are those values: over the channel's own.
            const int numValues = mesh.fvarChannels[channel].numValues;
            ControlMap& map = refiner->_map;
            if (map.IsIdentity()) {
                map.rows = topology::IdentityRows(values.numVertices);
            }
            map.numControlVertices = numValues;
            for (int& i : map.rows.indices) {
                i = i < numValues ? i : copyOf[i - numValues];
            }
        }
        // The vertices' level 0: their faces, split into quads unless all are quads.
        long long expected = mesh.GetNumFaces();
        if (!mesh.IsAllQuads() && scheme.AcceptsAnyPolygons()) {
            expected = static_cast<long long>(mesh.faceVertices.size());
        }
        if (refiner->GetLevel(0).GetNumFaces() != expected) {
            throw std::invalid_argument("its faces degenerate where the vertices' do not");
        }
        return refiner;
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(name + ": " + e.what());
    }
}

std::unique_ptr<Refiner>
Refiner::CreateFaceVarying(const stencils::Scheme& scheme,
                           const OpenSubdiv::Far::TopologyDescriptor& descriptor, int channel,
                           topology::FVarLinear mode, SplitRule rule) {
    return CreateFaceVarying(scheme, FromDescriptor(descriptor), channel, mode, rule);
}

int Refiner::GetDeepestLevelAllowed() const {
    return far::GetDeepestLevelAllowed(_scheme->GetArity(0), _scheme->GetArity(1));
}

const topology::QuadTopology& Refiner::GetQuadLevel(int level) const {
    return level == 0 ? *_level0 : _refinements.at(level - 1)->GetChild();
}

void Refiner::RefineUniform(int maxLevel, bool fullTopologyInLastLevel) {
    Refine(maxLevel, fullTopologyInLastLevel ? LastLevel::Full : LastLevel::FacesOnly);
    if (fullTopologyInLastLevel && !_refinements.empty()) {
        _refinements.back()->CompleteChild();
    }
}

void Refiner::Refine(int maxLevel, LastLevel last) {
    using Child = topology::QuadRefinement::ChildTopology;
    internal::CheckLevelLimit(*_scheme, maxLevel);
    while (GetMaxLevel() < maxLevel) {
        if (!_refinements.empty()) {
            _refinements.back()->CompleteChild();
        }
        Child child = Child::Full;
        if (GetMaxLevel() + 1 == maxLevel) {
            child = last == LastLevel::FacesOnly       ? Child::FacesOnly
                    : last == LastLevel::DeferredFaces ? Child::Deferred
                                                       : Child::Full;
        }
        _refinements.push_back(std::make_unique<topology::QuadRefinement>(
            GetQuadLevel(GetMaxLevel()), _scheme->GetArity(0), _scheme->GetArity(1), child));
    }
}

namespace internal {

void RefinerAccess::RefineUniformDeferringLastFaces(Refiner& refiner, int maxLevel) {
    if (refiner.GetMaxLevel() >= maxLevel) {
        throw std::logic_error("the refiner already has level " + std::to_string(maxLevel));
    }
    refiner.Refine(maxLevel, Refiner::LastLevel::DeferredFaces);
}

void RefinerAccess::FinishLastLevel(Refiner& refiner) {
    const int parent = refiner.GetMaxLevel() - 1;
    if (parent < 0) {
        throw std::out_of_range("the refiner holds no refined level");
    }
    if (parent == 0) {
        refiner._level0->ReleaseDerived();
    } else {
        refiner._refinements[parent - 1]->ReleaseRules();
        refiner._refinements[parent - 1]->ReleaseChildDerived();
    }
    refiner._refinements.back()->BuildDeferredFaces();
    ReleaseLevel(refiner, parent);
}

void RefinerAccess::ReleaseControlRows(Refiner& refiner) {
    topology::CompressedRows& rows = refiner._map.rows;
    std::vector<int>().swap(rows.indices);
    std::vector<double>().swap(rows.weights);
}

void RefinerAccess::ReleaseLevel(Refiner& refiner, int level) {
    if (level < 0 || level + 1 > refiner.GetMaxLevel()) {
        throw std::out_of_range("level " + std::to_string(level) + " cannot be released (" +
                                std::to_string(refiner.GetMaxLevel()) + " levels)");
    }
    if (level == 0) {
        refiner._level0->Release();
    } else {
        refiner._refinements[level - 1]->ReleaseChild(); // the level and the rules that made it
    }
}

topology::QuadTopology::EmittedMesh RefinerAccess::TakeLastLevelMesh(Refiner& refiner) {
    if (refiner.GetMaxLevel() < refiner.GetFirstRefinedLevel() || !refiner._level0) {
        throw std::out_of_range("the refiner holds no refined level");
    }
    if (refiner._refinements.empty()) { // level 0, the smooth split
        topology::QuadTopology::EmittedMesh mesh = refiner._level0->GetEmittedMesh();
        refiner._level0.reset();
        return mesh;
    }
    return refiner._refinements.back()->TakeChildMesh();
}

} // namespace internal

} // namespace far
} // namespace isubd
