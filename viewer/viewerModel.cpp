#include "viewerModel.h"

#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/far/refinerAccess.h"
#include "isubd/io/meshIO.h"
#include "isubd/mask/lagrangeMask.h"
#include "isubd/mask/rational.h"
#include "isubd/tools/limitJob.h"
#include "isubd/tools/names.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace isubd {
namespace viewer {

namespace {

std::vector<std::string> ScaleTensions(int arity, int points, const std::vector<std::string>& given,
                                       const mask::Rational& scale) {
    // The mask validates the rule and resolves the default tensions, as the schemes do.
    const mask::LagrangeMask mask(arity, points, tools::ParseTensions("--tension", arity, given));
    const std::vector<mask::Rational>& tensions = mask.GetTensions();
    std::vector<std::string> out;
    out.reserve(tensions.size());
    for (const mask::Rational& a : tensions) {
        out.push_back(mask::ToString(a * scale));
    }
    return out;
}

// Area-weighted vertex normals of polygons (Newell's normal per face), in place.
void AccumulateNormals(const std::vector<float>& p, const std::vector<int>& faceSizes,
                       const std::vector<int>& faceVertices, std::vector<float>& n) {
    n.assign(p.size(), 0.0f);
    std::size_t first = 0;
    for (int size : faceSizes) {
        float face[3] = {0, 0, 0};
        for (int k = 0; k < size; ++k) {
            const float* a = &p[3 * std::size_t(faceVertices[first + k])];
            const float* b = &p[3 * std::size_t(faceVertices[first + (k + 1) % size])];
            face[0] += (a[1] - b[1]) * (a[2] + b[2]);
            face[1] += (a[2] - b[2]) * (a[0] + b[0]);
            face[2] += (a[0] - b[0]) * (a[1] + b[1]);
        }
        for (int k = 0; k < size; ++k) {
            float* v = &n[3 * std::size_t(faceVertices[first + k])];
            v[0] += face[0];
            v[1] += face[1];
            v[2] += face[2];
        }
        first += std::size_t(size);
    }
    for (std::size_t i = 0; i < n.size(); i += 3) {
        const float length = std::sqrt(n[i] * n[i] + n[i + 1] * n[i + 1] + n[i + 2] * n[i + 2]);
        if (length > 0) {
            n[i] /= length;
            n[i + 1] /= length;
            n[i + 2] /= length;
        }
    }
}

// The unique edges of polygons, as pairs of vertex indices.
std::vector<unsigned> FindUniqueEdges(const std::vector<int>& faceSizes,
                                      const std::vector<int>& faceVertices) {
    std::vector<std::pair<unsigned, unsigned>> pairs;
    pairs.reserve(faceVertices.size());
    std::size_t first = 0;
    for (int size : faceSizes) {
        for (int k = 0; k < size; ++k) {
            const auto a = unsigned(faceVertices[first + k]);
            const auto b = unsigned(faceVertices[first + (k + 1) % size]);
            pairs.emplace_back(std::min(a, b), std::max(a, b));
        }
        first += std::size_t(size);
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    std::vector<unsigned> edges;
    edges.reserve(2 * pairs.size());
    for (const auto& e : pairs) {
        edges.insert(edges.end(), {e.first, e.second});
    }
    return edges;
}

// Fan triangles of polygons.
std::vector<unsigned> FanTriangulate(const std::vector<int>& faceSizes,
                                     const std::vector<int>& faceVertices) {
    std::vector<unsigned> triangles;
    std::size_t first = 0;
    for (int size : faceSizes) {
        for (int k = 1; k + 1 < size; ++k) {
            triangles.insert(triangles.end(),
                             {unsigned(faceVertices[first]), unsigned(faceVertices[first + k]),
                              unsigned(faceVertices[first + k + 1])});
        }
        first += std::size_t(size);
    }
    return triangles;
}

} // namespace

namespace {

const tools::NameTable<NormalSource> kNormalSourceNames({{"limit", NormalSource::Limit},
                                                         {"faces", NormalSource::Faces}});

} // namespace

NormalSource ParseNormalSource(const std::string& name) {
    return kNormalSourceNames.Parse("--normals", name);
}

const char* GetNormalSourceName(NormalSource source) {
    return kNormalSourceNames.GetName(source);
}

tools::SchemeCliOptions GetScaledSchemeOptions(const ViewerSettings& settings) {
    if (settings.tensionPercent < 1 || settings.tensionPercent > 1000) {
        throw std::invalid_argument("tension scale " + std::to_string(settings.tensionPercent) +
                                    "% out of range (1..1000)");
    }
    tools::SchemeCliOptions o = settings.job.scheme;
    if (settings.tensionPercent == 100) {
        return o;
    }
    const mask::Rational scale(settings.tensionPercent, 100);
    if (o.scheme == "kobbelt") {
        o.omega = mask::ToString(mask::ParseRational(o.omega) * scale);
        return o;
    }
    const stencils::SchemeOptions parsed = o.Get();
    // The second direction shares the first's tensions when its rule is the same.
    const bool shared = o.tensionsV.empty() && parsed.arity[0] == parsed.arity[1] &&
                        parsed.points[0] == parsed.points[1];
    const std::vector<std::string> v = shared ? o.tensions : o.tensionsV;
    o.tensions = ScaleTensions(parsed.arity[0], parsed.points[0], o.tensions, scale);
    o.tensionsV = ScaleTensions(parsed.arity[1], parsed.points[1], v, scale);
    return o;
}

std::string DescribeScheme(const ViewerSettings& settings) {
    const tools::SchemeCliOptions& s = settings.job.scheme;
    char scale[32];
    std::snprintf(scale, sizeof scale, "tension x%.2f", settings.tensionPercent / 100.0);
    if (s.scheme == "kobbelt") {
        return "kobbelt omega " + s.omega + ", " + scale;
    }
    return s.scheme + " " + s.arity + "-ary " + s.points + "-point, " + scale;
}

void ViewerModel::Build(const ViewerSettings& settings) {
    ViewerModel next;
    next._level = settings.job.levels;
    io::PolygonMesh control;
    tools::TableJobOptions job = settings.job;
    job.scheme = GetScaledSchemeOptions(settings);
    if (next._level == 0) {
        job.scheme.CreateScheme(); // refuse bad options at level 0 too
        if (settings.scatter > 0) {
            tools::TableJobOptions unrefined = job;
            unrefined.levels = 1; // the locations read level 0 only
            next.BuildScatter(settings, tools::PrepareTableJob(unrefined, "viewer"));
        }
        control = io::ReadMesh(job.input, nullptr);
        next._faceSizes = control.topology.faceSizes;
        next._faceVertices = control.topology.faceVertices;
    } else if (settings.normals == NormalSource::Limit) {
        // Stencil i of the limit table is emitted vertex i: the faces are over those.
        tools::TableJob prepared = tools::PrepareTableJob(job, "viewer");
        next.BuildScatter(settings, prepared);
        far::LimitStencilTableFactory::Options options;
        options.maxLevel = prepared.options.maxLevel;
        options.memoryLimit = prepared.options.memoryLimit;
        next._limitTable = far::LimitStencilTableFactory::Create(*prepared.refiner, options).table;
        next._faceVertices =
            far::internal::RefinerAccess::GetLevel(*prepared.refiner, options.maxLevel)
                .GetEmittedMesh()
                .faceVertices;
        next._faceSizes.assign(next._faceVertices.size() / 4, 4);
        control = std::move(prepared.mesh);
    } else {
        tools::TableJob prepared = tools::PrepareTableJob(job, "viewer");
        next.BuildScatter(settings, prepared);
        far::StencilTableFactory::Result tables = tools::BuildTable(prepared);
        next._table = std::move(tables.table);
        next._evaluation = std::make_unique<osd::StencilTableEvaluation>(*next._table);
        const topology::QuadTopology& last =
            far::internal::RefinerAccess::GetLevel(*prepared.refiner, prepared.options.maxLevel);
        next._faceVertices = last.GetEmittedFaceVertices();
        next._faceSizes.assign(next._faceVertices.size() / 4, 4);
        control = std::move(prepared.mesh);
    }
    next._numFaces = int(next._faceSizes.size());
    for (const stencils::Point3d& p : control.points) {
        next._rest.insert(next._rest.end(), {float(p[0]), float(p[1]), float(p[2])});
    }
    next._control = next._rest;
    const topology::MeshTopology& cage = control.topology;
    AccumulateNormals(next._rest, cage.faceSizes, cage.faceVertices, next._restNormals);
    next._cageEdges = FindUniqueEdges(cage.faceSizes, cage.faceVertices);
    Eigen::Vector3d lo, hi;
    next.GetBounds(lo, hi);
    next._scatterLift = float((hi - lo).norm() / 500);
    next._triangles = FanTriangulate(next._faceSizes, next._faceVertices);
    next._edges = FindUniqueEdges(next._faceSizes, next._faceVertices);
    *this = std::move(next);
}

void ViewerModel::BuildScatter(const ViewerSettings& settings, const tools::TableJob& job) {
    if (settings.scatter <= 0) {
        return;
    }
    const tools::LimitLocations locations =
        tools::GetRandomLocations(settings.scatter, settings.scatterSeed,
                                  far::LimitStencilTableFactory::GetPtexFaceHoles(*job.refiner));
    far::LimitStencilTableFactory::LocationArrayVec arrays;
    std::vector<float> s(locations.s.begin(), locations.s.end());
    std::vector<float> t(locations.t.begin(), locations.t.end());
    for (std::size_t i = 0; i < locations.GetNumLocations(); ++i) {
        far::LimitStencilTableFactory::LocationArray array;
        array.ptexIdx = locations.faces[i];
        array.numLocations = 1;
        array.s = &s[i];
        array.t = &t[i];
        arrays.push_back(array);
    }
    _scatterTable = far::LimitStencilTableFactory::Create(*job.refiner, arrays, {}).table;
}

double ViewerModel::Evaluate(osd::EvaluatorKind evaluator) {
    const auto start = std::chrono::steady_clock::now();
    if (_limitTable) {
        _limit = osd::EvaluateLimitStencils(*_limitTable, evaluator, _control);
        _positions = _limit.positions;
    } else if (_evaluation) {
        _evaluation->Evaluate(evaluator, _control, _positions);
    } else {
        _positions = _control;
    }
    const auto stop = std::chrono::steady_clock::now();
    ComputeNormals();
    if (_scatterTable) {
        const osd::LimitEvaluation scatter =
            osd::EvaluateLimitStencils(*_scatterTable, evaluator, _control);
        _scatterPoints = scatter.positions;
        for (std::size_t i = 0; i + 2 < _scatterPoints.size(); i += 3) {
            const float* u = &scatter.du[i];
            const float* v = &scatter.dv[i];
            const float n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                                u[0] * v[1] - u[1] * v[0]};
            const float length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            for (std::size_t c = 0; c < 3; ++c) {
                _scatterPoints[i + c] += length > 0 ? _scatterLift * n[c] / length : 0.0f;
            }
        }
    }
    return std::chrono::duration<double, std::milli>(stop - start).count();
}

void ViewerModel::ComputeNormals() {
    if (!_limitTable) {
        AccumulateNormals(_positions, _faceSizes, _faceVertices, _normals);
        return;
    }
    // du x dv, unit (the renderer normalises too, but tests read these).
    _normals.resize(_positions.size());
    for (std::size_t i = 0; i + 2 < _normals.size(); i += 3) {
        const float* u = &_limit.du[i];
        const float* v = &_limit.dv[i];
        float n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                      u[0] * v[1] - u[1] * v[0]};
        const float length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int c = 0; c < 3; ++c) {
            _normals[i + c] = length > 0 ? n[c] / length : 0.0f;
        }
    }
}

void ViewerModel::Deform(double time) {
    Eigen::Vector3d lo, hi;
    GetBounds(lo, hi);
    const double radius = 0.5 * (hi - lo).norm();
    const double kTwoPi = 6.283185307179586;
    for (std::size_t i = 0; i < _rest.size(); i += 3) {
        const double phase = (_rest[i] - lo[0] + _rest[i + 1] - lo[1]) / std::max(radius, 1e-9);
        const double amount =
            time == 0 ? 0 : 0.04 * radius * std::sin(kTwoPi * (0.5 * time + phase));
        for (int c = 0; c < 3; ++c) {
            _control[i + c] = float(_rest[i + c] + amount * _restNormals[i + c]);
        }
    }
}

void ViewerModel::GetBounds(Eigen::Vector3d& lo, Eigen::Vector3d& hi) const {
    lo.setConstant(0);
    hi.setConstant(0);
    for (std::size_t i = 0; i < _rest.size(); i += 3) {
        const Eigen::Vector3d p(_rest[i], _rest[i + 1], _rest[i + 2]);
        if (i == 0) {
            lo = hi = p;
        }
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
}

} // namespace viewer
} // namespace isubd
