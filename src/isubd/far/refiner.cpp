#include "isubd/far/refiner.h"

#include <stdexcept>

namespace isubd {
namespace far {

Refiner::Refiner(const stencils::Scheme& scheme, topology::QuadTopology level0, ControlMap map)
    : _scheme(scheme.Clone())
    , _level0(std::make_unique<topology::QuadTopology>(std::move(level0)))
    , _map(std::move(map)) {
    _scheme->Prepare(*_level0);
}

std::unique_ptr<Refiner> Refiner::Create(const stencils::Scheme& scheme,
                                         const topology::PolygonMesh& mesh,
                                         std::vector<std::string>* warnings) {
    std::vector<std::string> notes = topology::ValidatePolygonMesh(mesh);
    ControlMap map;
    topology::PolygonMesh split;
    const topology::PolygonMesh* quads = &mesh;
    if (!mesh.IsAllQuads() && scheme.AcceptsAnyPolygons()) {
        topology::SplitMesh s = topology::SplitLinear(mesh);
        map.numControlVertices = static_cast<int>(mesh.points.size());
        map.offsets = std::move(s.offsets);
        map.indices = std::move(s.controlIndices);
        map.weights = std::move(s.controlWeights);
        split = std::move(s.mesh);
        quads = &split;
    }
    topology::QuadTopology level0 = topology::ToQuadTopology(*quads, scheme.GetName());
    if (!quads->tags.IsEmpty()) {
        if (scheme.ModelsTags()) {
            std::vector<std::string> tagNotes = topology::ApplyTags(quads->tags, level0);
            notes.insert(notes.end(), tagNotes.begin(), tagNotes.end());
        } else {
            notes.push_back("crease and corner tags are ignored by " + scheme.GetName());
        }
    }
    std::vector<std::string> schemeNotes = scheme.GetWarnings(level0);
    notes.insert(notes.end(), schemeNotes.begin(), schemeNotes.end());
    auto refiner = std::make_unique<Refiner>(scheme, std::move(level0), std::move(map));
    if (warnings) {
        warnings->insert(warnings->end(), notes.begin(), notes.end());
    }
    return refiner;
}

const topology::QuadTopology& Refiner::GetLevel(int level) const {
    return level == 0 ? *_level0 : _refinements.at(level - 1)->GetChild();
}

void Refiner::RefineUniform(int maxLevel, bool fullTopologyInLastLevel) {
    while (GetMaxLevel() < maxLevel) {
        if (!_refinements.empty()) {
            _refinements.back()->CompleteChild();
        }
        const bool last = GetMaxLevel() + 1 == maxLevel;
        _refinements.push_back(std::make_unique<topology::QuadRefinement>(
            GetLevel(GetMaxLevel()), _scheme->GetArity(0), _scheme->GetArity(1),
            !last || fullTopologyInLastLevel));
    }
    if (fullTopologyInLastLevel && !_refinements.empty()) {
        _refinements.back()->CompleteChild();
    }
}

} // namespace far
} // namespace isubd
