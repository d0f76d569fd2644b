// isubd._isubd: the Python package's compiled core (pybind11). The package's Python side
// (python/isubd/__init__.py) checks shapes and dtypes and gives the API its names; this
// file turns arrays into isubd's types, runs the same tools-layer code as the CLI, and
// returns arrays. docs/python.md.

#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/stencilFile.h"
#include "isubd/io/stencilReader.h"
#include "isubd/mask/lagrangeMask.h"
#include "isubd/osd/stencilEvaluator.h"
#include "isubd/tools/analysisReport.h"
#include "isubd/tools/maskJson.h"
#include "isubd/tools/names.h"
#include "isubd/tools/refineJob.h"
#include "isubd/tools/schemeOptions.h"
#include "isubd/tools/tableJob.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace py = pybind11;

namespace {

using namespace isubd;

template <class T>
using Array = py::array_t<T, py::array::c_style>;

// The scheme as the CLI spells it (tools::SchemeCliOptions), from the package's Scheme
// values: {"scheme", "arity", "points", "tensions", "tensions_v", "ends", "omega"}.
tools::SchemeCliOptions ToSchemeOptions(const py::dict& d) {
    tools::SchemeCliOptions o;
    o.scheme = d["scheme"].cast<std::string>();
    o.arity = d["arity"].cast<std::string>();
    o.points = d["points"].cast<std::string>();
    o.tensions = d["tensions"].cast<std::vector<std::string>>();
    o.tensionsV = d["tensions_v"].cast<std::vector<std::string>>();
    o.ends = d["ends"].cast<std::string>();
    o.omega = d["omega"].cast<std::string>();
    return o;
}

void Require(bool ok, const std::string& message) {
    if (!ok) {
        throw std::invalid_argument(message);
    }
}

// The mesh from arrays the Python side has checked for dtype and shape; ranges are checked
// here, once, against the arrays themselves.
struct MeshArrays {
    Array<double> points;        // (n, 3)
    Array<std::int32_t> counts;  // (m,)
    Array<std::int32_t> indices; // (sum counts,)
    Array<std::int32_t> creases; // (k, 2)
    Array<double> creaseSharpness;
    Array<std::int32_t> corners; // (c,)
    Array<double> cornerSharpness;
    Array<std::int32_t> holes;
    Array<double> uv;              // (u, 2) or empty
    Array<std::int32_t> uvIndices; // (sum counts,) or empty
};

io::PolygonMesh ToMesh(const MeshArrays& a) {
    // The package checks these too; checked again here, so that _isubd._Mesh called
    // directly with arrays that disagree raises instead of reading past them.
    Require(a.points.ndim() == 2 && a.points.shape(1) == 3, "V must be an (n, 3) array");
    Require(a.counts.ndim() == 1 && a.indices.ndim() == 1, "F: counts and indices must be 1-D");
    Require(a.creases.ndim() == 2 && a.creases.shape(1) == 2 &&
                a.creases.shape(0) == a.creaseSharpness.size(),
            "creases: a (k, 2) array of pairs and k sharpness values");
    Require(a.corners.size() == a.cornerSharpness.size(),
            "corners: as many sharpness values as vertices");
    Require(a.uv.size() == 0 || (a.uv.ndim() == 2 && a.uv.shape(1) == 2),
            "uv values must be a (u, 2) array");
    const py::ssize_t n = a.points.shape(0);
    io::PolygonMesh mesh;
    mesh.points.resize(std::size_t(n));
    const double* p = a.points.data();
    for (py::ssize_t v = 0; v < n; ++v) {
        mesh.points[v] = {{p[3 * v], p[3 * v + 1], p[3 * v + 2]}};
    }
    topology::MeshTopology& t = mesh.topology;
    t.numVertices = static_cast<int>(n);
    t.faceSizes.assign(a.counts.data(), a.counts.data() + a.counts.size());
    t.faceVertices.assign(a.indices.data(), a.indices.data() + a.indices.size());
    std::int64_t total = 0;
    for (std::size_t f = 0; f < t.faceSizes.size(); ++f) {
        Require(t.faceSizes[f] >= 3, "face " + std::to_string(f) + " has " +
                                         std::to_string(t.faceSizes[f]) +
                                         " vertices (need at least 3)");
        total += t.faceSizes[f];
    }
    Require(total == std::int64_t(t.faceVertices.size()),
            "the face counts sum to " + std::to_string(total) + " but there are " +
                std::to_string(t.faceVertices.size()) + " face indices");
    std::int64_t f = 0, corner = 0;
    for (std::size_t k = 0; k < t.faceVertices.size(); ++k) {
        while (corner >= t.faceSizes[f]) {
            corner -= t.faceSizes[f++];
        }
        const int v = t.faceVertices[k];
        Require(v >= 0 && v < n, "face " + std::to_string(f) + " names vertex " +
                                     std::to_string(v) + ", but there are " + std::to_string(n) +
                                     " vertices");
        ++corner;
    }
    for (py::ssize_t k = 0; k < a.creaseSharpness.size(); ++k) {
        const int u = a.creases.data()[2 * k], w = a.creases.data()[2 * k + 1];
        Require(u >= 0 && u < n && w >= 0 && w < n,
                "crease " + std::to_string(k) + " names vertex " +
                    std::to_string(u >= 0 && u < n ? w : u) + " of " + std::to_string(n));
        t.tags.creases.push_back({u, w, a.creaseSharpness.data()[k], int(k) + 1});
    }
    for (py::ssize_t k = 0; k < a.cornerSharpness.size(); ++k) {
        const int v = a.corners.data()[k];
        Require(v >= 0 && v < n, "corner " + std::to_string(k) + " names vertex " +
                                     std::to_string(v) + " of " + std::to_string(n));
        t.tags.corners.push_back({v, a.cornerSharpness.data()[k], int(k) + 1});
    }
    for (py::ssize_t k = 0; k < a.holes.size(); ++k) {
        const int h = a.holes.data()[k];
        Require(h >= 0 && h < int(t.faceSizes.size()),
                "hole " + std::to_string(k) + " names face " + std::to_string(h) + " of " +
                    std::to_string(t.faceSizes.size()));
        t.holes.push_back(h);
    }
    if (a.uv.size() > 0) {
        const py::ssize_t u = a.uv.shape(0);
        for (py::ssize_t k = 0; k < u; ++k) {
            mesh.uvs.push_back({a.uv.data()[2 * k], a.uv.data()[2 * k + 1]});
            Require(std::isfinite(mesh.uvs.back()[0]) && std::isfinite(mesh.uvs.back()[1]),
                    "uv value " + std::to_string(k) + " is not finite");
        }
        topology::FVarChannel channel;
        channel.numValues = static_cast<int>(u);
        channel.valueIndices.assign(a.uvIndices.data(), a.uvIndices.data() + a.uvIndices.size());
        Require(channel.valueIndices.size() == t.faceVertices.size(),
                "uv indices: " + std::to_string(channel.valueIndices.size()) + " for " +
                    std::to_string(t.faceVertices.size()) + " face corners");
        for (std::size_t k = 0; k < channel.valueIndices.size(); ++k) {
            const int i = channel.valueIndices[k];
            Require(i >= 0 && i < u, "uv index " + std::to_string(k) + " names value " +
                                         std::to_string(i) + " of " + std::to_string(u));
        }
        t.fvarChannels.push_back(std::move(channel));
    }
    return mesh;
}

tools::TableJobOptions ToJobOptions(const py::dict& scheme, int levels, const std::string& fvar,
                                    const std::string& split, double memoryLimitGiB) {
    tools::TableJobOptions o;
    o.input = "the mesh";
    o.scheme = ToSchemeOptions(scheme);
    o.levels = levels;
    o.fvarLinear = fvar;
    o.split = split;
    if (memoryLimitGiB > 0) {
        o.memoryLimitGiB = memoryLimitGiB;
    }
    return o;
}

template <class T>
py::array_t<T> ToArray(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
    py::array_t<T> a(shape);
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

py::array_t<double> ToArray(const std::vector<stencils::Point3d>& points) {
    py::array_t<double> a({py::ssize_t(points.size()), py::ssize_t(3)});
    double* out = a.mutable_data();
    for (std::size_t i = 0; i < points.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            out[3 * i + k] = points[i][k];
        }
    }
    return a;
}

py::dict Refine(const MeshArrays& arrays, const py::dict& scheme, int levels,
                const std::string& fvar, const std::string& split, bool normals,
                double memoryLimitGiB) {
    const tools::TableJobOptions o = ToJobOptions(scheme, levels, fvar, split, memoryLimitGiB);
    io::PolygonMesh mesh = ToMesh(arrays);
    std::vector<std::string> warnings;
    io::PolygonMesh out;
    {
        py::gil_scoped_release release;
        tools::TableJob job = tools::PrepareTableJob(o, std::move(mesh), "the mesh", warnings);
        out = tools::RefineDirectly(job, normals);
        tools::CheckRefinedPositions(out, o.scheme);
    }
    py::dict r;
    r["V"] = ToArray(out.points);
    const py::ssize_t numFaces = out.GetNumFaces();
    r["F"] = ToArray(out.topology.faceVertices, {numFaces, 4});
    if (!out.uvs.empty()) {
        py::array_t<double> uv({py::ssize_t(out.uvs.size()), py::ssize_t(2)});
        for (std::size_t i = 0; i < out.uvs.size(); ++i) {
            uv.mutable_data()[2 * i] = out.uvs[i][0];
            uv.mutable_data()[2 * i + 1] = out.uvs[i][1];
        }
        r["uv"] = uv;
        r["uv_indices"] = ToArray(out.topology.fvarChannels[0].valueIndices, {numFaces, 4});
    }
    if (!out.normals.empty()) {
        r["normals"] = ToArray(out.normals);
    }
    r["warnings"] = warnings;
    return r;
}

// A table of stencils over control values, in float and double, as Python holds it: built
// from a mesh (factorized, the last level's emitted vertices) or loaded from a file.
struct Table {
    std::unique_ptr<far::StencilTable> table;
    std::unique_ptr<far::StencilTableDouble> tableDouble;
    int numControl = 0;
    int lastLevelBegin = 0; // a loaded per-level (cascading) table's last level
    bool cascading = false;
    std::vector<int> faces;
};

// Limit positions and tangents of the same vertices as the vertex table (docs/limit.md).
struct LimitTable {
    std::unique_ptr<far::LimitStencilTable> table;
    std::unique_ptr<far::LimitStencilTableDouble> tableDouble;
    Table shape; // the control count (the stencils' order is the vertex table's)
};

struct StencilSet {
    Table vertices;
    std::unique_ptr<Table> uv;
    std::unique_ptr<LimitTable> limit;
    std::string metadata;
    std::vector<std::string> warnings;
};

Table FromExport(tools::ExportedTable e, int numControl) {
    Table t;
    t.table = std::move(e.tables.table);
    t.tableDouble = std::move(e.tables.tableDouble);
    t.numControl = numControl;
    t.faces = std::move(e.faces);
    return t;
}

std::unique_ptr<StencilSet> BuildStencils(const MeshArrays& arrays, const py::dict& scheme,
                                          int levels, const std::string& fvar,
                                          const std::string& split, bool limit,
                                          double memoryLimitGiB) {
    const tools::TableJobOptions o = ToJobOptions(scheme, levels, fvar, split, memoryLimitGiB);
    io::PolygonMesh mesh = ToMesh(arrays);
    auto set = std::make_unique<StencilSet>();
    py::gil_scoped_release release;
    tools::TableJob job = tools::PrepareTableJob(o, std::move(mesh), "the mesh", set->warnings);
    job.options.generateDoubleTable = true;
    if (std::unique_ptr<far::Refiner> uvRefiner = tools::CreateUvRefiner(job)) {
        set->uv = std::make_unique<Table>(
            FromExport(tools::ExportTable(tools::BuildTable(*uvRefiner, job.options), *uvRefiner,
                                          job.options.maxLevel, false),
                       static_cast<int>(job.mesh.uvs.size())));
    }
    if (limit) {
        // A refiner of its own: the limit factory refines it with the last level complete.
        std::unique_ptr<far::Refiner> refiner =
            far::Refiner::Create(*job.scheme, job.mesh.topology, nullptr, job.split);
        far::LimitStencilTableFactory::Options options;
        options.maxLevel = job.options.maxLevel;
        options.generateDoubleTable = true;
        options.memoryLimit = job.options.memoryLimit;
        far::LimitStencilTableFactory::Result r =
            far::LimitStencilTableFactory::Create(*refiner, options);
        set->limit = std::make_unique<LimitTable>();
        set->limit->table = std::move(r.table);
        set->limit->tableDouble = std::move(r.tableDouble);
        set->limit->shape.numControl = static_cast<int>(job.mesh.points.size());
    }
    set->vertices = FromExport(
        tools::ExportTable(tools::BuildTable(job), *job.refiner, job.options.maxLevel, false),
        static_cast<int>(job.mesh.points.size()));
    set->metadata = tools::GetTableMetadata(o, *job.scheme, job.mesh, false);
    return set;
}

Table FromFile(const isubd_reader::StencilTableData& data,
               const std::vector<std::uint32_t>& faces) {
    io::LoadedTables loaded = io::ToStencilTables(data);
    Table t;
    t.table = std::move(loaded.table);
    t.tableDouble = std::move(loaded.tableDouble);
    t.numControl = static_cast<int>(data.numControlVertices);
    t.lastLevelBegin = static_cast<int>(data.GetLastLevelBegin());
    t.cascading = (data.flags & isubd_reader::kFactorized) == 0;
    t.faces.assign(faces.begin(), faces.end());
    return t;
}

std::unique_ptr<StencilSet> Load(const std::string& path) {
    isubd_reader::StencilFile file;
    std::string error;
    if (!isubd_reader::ReadStencilFile(path.c_str(), file, error)) {
        throw std::invalid_argument(error);
    }
    auto set = std::make_unique<StencilSet>();
    set->vertices = FromFile(file, file.faceVertices);
    if (const isubd_reader::FVarChannel* uv = file.FindChannel("uv")) {
        set->uv = std::make_unique<Table>(FromFile(*uv, uv->faceValues));
    }
    set->metadata = file.metadata;
    return set;
}

template <class REAL>
void WriteSet(const StencilSet& s, const std::string& path,
              const far::StencilTableReal<REAL>& vertices, const far::StencilTableReal<REAL>* uv) {
    io::StencilFileContents contents;
    contents.metadataJson = s.metadata;
    contents.lastLevelFaces = &s.vertices.faces;
    std::vector<io::StencilFileChannel<REAL>> channels;
    if (uv) {
        channels.push_back({"uv", uv, &s.uv->faces});
    }
    io::WriteStencilFile(path, vertices, contents, channels);
}

void Save(const StencilSet& s, const std::string& path, const std::string& precision) {
    const bool useDouble =
        tools::GetPrecisionNames().Parse("precision", precision) == io::Precision::Double;
    py::gil_scoped_release release;
    if (useDouble) {
        Require(s.vertices.tableDouble && (!s.uv || s.uv->tableDouble),
                "this table holds float weights only (it was loaded from a float file)");
        WriteSet<double>(s, path, *s.vertices.tableDouble,
                         s.uv ? s.uv->tableDouble.get() : nullptr);
    } else {
        WriteSet<float>(s, path, *s.vertices.table, s.uv ? s.uv->table.get() : nullptr);
    }
}

// A table's rows as CSR arrays (indptr, indices, data) for scipy.sparse.csr_matrix, with
// `weight(j)` the double weight of entry j.
template <class TABLE, class WEIGHT>
py::tuple ToCsr(const TABLE& table, const WEIGHT& weight) {
    const int n = table.GetNumStencils();
    const auto& sizes = table.GetSizes();
    const auto& offsets = table.GetOffsets();
    const auto& controls = table.GetControlIndices();
    py::array_t<std::int64_t> indptr(n + 1);
    py::array_t<std::int32_t> indices(static_cast<py::ssize_t>(controls.size()));
    py::array_t<double> data(static_cast<py::ssize_t>(controls.size()));
    std::int64_t k = 0;
    indptr.mutable_data()[0] = 0;
    for (int s = 0; s < n; ++s) {
        for (int j = offsets[s]; j < offsets[s] + sizes[s]; ++j, ++k) {
            indices.mutable_data()[k] = controls[j];
            data.mutable_data()[k] = weight(j);
        }
        indptr.mutable_data()[s + 1] = k;
    }
    return py::make_tuple(indptr, indices, data);
}

// The vertex table's matrix, in double weights where the table has them.
py::tuple GetCsr(const Table& t) {
    Require(!t.cascading, "a per-level (cascading) table has no single matrix over the control "
                          "points; build it with isubd.stencils or export it factorized");
    return ToCsr(*t.table, [&t](int j) {
        return t.tableDouble ? t.tableDouble->GetWeights()[j] : double(t.table->GetWeights()[j]);
    });
}

// Every value finite, checked in parallel before a table reads them.
template <class REAL>
void CheckFinite(const REAL* p, std::int64_t count, const char* what) {
    std::int64_t bad = count;
#pragma omp parallel for reduction(min : bad)
    for (std::int64_t i = 0; i < count; ++i) {
        if (!std::isfinite(p[i])) {
            bad = std::min(bad, i);
        }
    }
    Require(bad == count, std::string(what) + " holds a value that is not finite (element " +
                              std::to_string(bad) + ")");
}

// The table applied to (n, d) or (frames, n, d) values, on every core with the GIL released:
// the (…, stencils, d) refined values, of the last level for a cascading table.
template <class REAL, class TABLE>
py::array_t<REAL> ApplyTable(const Table& t, const TABLE& table, const Array<REAL>& values,
                             const std::vector<REAL>* weightsOf = nullptr) {
    Require(values.ndim() == 2 || values.ndim() == 3,
            "values must be (n, d) or (frames, n, d), not " + std::to_string(values.ndim()) +
                "-dimensional");
    const int nd = static_cast<int>(values.ndim());
    const py::ssize_t frames = nd == 3 ? values.shape(0) : 1;
    const py::ssize_t n = values.shape(nd - 2), d = values.shape(nd - 1);
    Require(n == t.numControl, "values have " + std::to_string(n) + " rows, but the table needs " +
                                   std::to_string(t.numControl) + " control points");
    Require(d >= 1 && d <= 64, "values have " + std::to_string(d) + " columns (need 1 to 64)");
    const int numStencils = table.GetNumStencils();
    const py::ssize_t out = numStencils - t.lastLevelBegin;
    std::vector<py::ssize_t> shape = {out, d};
    if (nd == 3) {
        shape.insert(shape.begin(), frames);
    }
    py::array_t<REAL> result(shape);
    const REAL* src = values.data();
    REAL* dst = result.mutable_data();
    {
        py::gil_scoped_release release;
        CheckFinite(src, std::int64_t(frames) * n * d, "values");
        // A cascading table writes every level after the control values it reads.
        std::vector<REAL> scratch;
        for (py::ssize_t f = 0; f < frames; ++f) {
            const REAL* in = src + f * n * d;
            REAL* target = dst + f * out * d;
            OpenSubdiv::Osd::BufferDescriptor srcDesc(0, int(d), int(d));
            OpenSubdiv::Osd::BufferDescriptor dstDesc(0, int(d), int(d));
            const int* sizes = &table.GetSizes()[0];
            const int* offsets = &table.GetOffsets()[0];
            const int* indices = &table.GetControlIndices()[0];
            const REAL* weights = weightsOf ? weightsOf->data() : &table.GetWeights()[0];
            if (!t.cascading) {
                osd::StencilEvaluator::EvalStencils(in, srcDesc, target, dstDesc, sizes, offsets,
                                                    indices, weights, 0, numStencils, 0);
                continue;
            }
            scratch.assign(std::size_t(n + numStencils) * std::size_t(d), REAL(0));
            std::copy(in, in + n * d, scratch.begin());
            // One thread: a level reads the levels before it from the same buffer.
            OpenSubdiv::Osd::BufferDescriptor levelDesc(int(n * d), int(d), int(d));
            osd::StencilEvaluator::EvalStencils(scratch.data(), srcDesc, scratch.data(), levelDesc,
                                                sizes, offsets, indices, weights, 0, numStencils,
                                                1);
            std::copy(scratch.begin() + (n + t.lastLevelBegin) * d, scratch.end(), target);
        }
    }
    return result;
}

// The table classes Python holds (their Python-side wrappers are in isubd/__init__.py).
void BindTables(py::module_& m) {
    py::class_<Table>(m, "_Table")
        .def_property_readonly("num_control", [](const Table& t) { return t.numControl; })
        .def_property_readonly(
            "num_stencils",
            [](const Table& t) { return t.table->GetNumStencils() - t.lastLevelBegin; })
        .def_property_readonly("has_double", [](const Table& t) { return bool(t.tableDouble); })
        .def_property_readonly("cascading", [](const Table& t) { return t.cascading; })
        .def("csr", &GetCsr)
        .def("faces",
             [](const Table& t) {
                 return ToArray(t.faces, {py::ssize_t(t.faces.size() / 4), 4});
             })
        .def("apply_float",
             [](const Table& t, const Array<float>& v) { return ApplyTable(t, *t.table, v); })
        .def("apply_double", [](const Table& t, const Array<double>& v) {
            Require(bool(t.tableDouble), "this table holds float weights only (it was loaded "
                                         "from a float file): apply float32 values");
            return ApplyTable(t, *t.tableDouble, v);
        });

    py::class_<LimitTable>(m, "_LimitTable")
        .def_property_readonly("num_stencils",
                               [](const LimitTable& l) { return l.table->GetNumStencils(); })
        .def("csr",
             [](const LimitTable& l) {
                 // Positions, du, dv: three matrices over the same rows and columns.
                 const far::LimitStencilTableDouble& d = *l.tableDouble;
                 py::list out;
                 for (const std::vector<double>* w :
                      {&d.GetWeights(), &d.GetDuWeights(), &d.GetDvWeights()}) {
                     out.append(ToCsr(d, [w](int j) { return (*w)[j]; }));
                 }
                 return out;
             })
        .def("apply_float",
             [](const LimitTable& l, const Array<float>& v) {
                 const far::LimitStencilTable& t = *l.table;
                 return py::make_tuple(ApplyTable(l.shape, t, v, &t.GetWeights()),
                                       ApplyTable(l.shape, t, v, &t.GetDuWeights()),
                                       ApplyTable(l.shape, t, v, &t.GetDvWeights()));
             })
        .def("apply_double", [](const LimitTable& l, const Array<double>& v) {
            const far::LimitStencilTableDouble& t = *l.tableDouble;
            return py::make_tuple(ApplyTable(l.shape, t, v, &t.GetWeights()),
                                  ApplyTable(l.shape, t, v, &t.GetDuWeights()),
                                  ApplyTable(l.shape, t, v, &t.GetDvWeights()));
        });

    py::class_<StencilSet>(m, "_StencilSet")
        .def_property_readonly(
            "vertices", [](const StencilSet& s) -> const Table& { return s.vertices; },
            py::return_value_policy::reference_internal)
        .def_property_readonly(
            "uv", [](const StencilSet& s) -> const Table* { return s.uv.get(); },
            py::return_value_policy::reference_internal)
        .def_property_readonly(
            "limit", [](const StencilSet& s) -> const LimitTable* { return s.limit.get(); },
            py::return_value_policy::reference_internal)
        .def_readonly("metadata", &StencilSet::metadata)
        .def_readonly("warnings", &StencilSet::warnings)
        .def("save", &Save, py::arg("path"), py::arg("precision"));
}

} // namespace

PYBIND11_MODULE(_isubd, m) {
    m.doc() = "isubd's compiled core; use the isubd package (docs/python.md)";
    // pybind11's translator type takes the pointer by value.
    // NOLINTNEXTLINE(performance-unnecessary-value-param)
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) {
                std::rethrow_exception(p);
            }
        } catch (const std::length_error& e) {
            // The memory estimate's refusal (and any other request too large to hold).
            PyErr_SetString(PyExc_MemoryError, e.what());
        }
    });

    py::class_<MeshArrays>(m, "_Mesh")
        .def(py::init<Array<double>, Array<std::int32_t>, Array<std::int32_t>, Array<std::int32_t>,
                      Array<double>, Array<std::int32_t>, Array<double>, Array<std::int32_t>,
                      Array<double>, Array<std::int32_t>>());

    m.def("refine", &Refine, py::arg("mesh"), py::arg("scheme"), py::arg("levels"),
          py::arg("fvar_linear"), py::arg("split"), py::arg("normals"),
          py::arg("memory_limit_gib"));
    m.def("stencils", &BuildStencils, py::arg("mesh"), py::arg("scheme"), py::arg("levels"),
          py::arg("fvar_linear"), py::arg("split"), py::arg("limit"), py::arg("memory_limit_gib"));
    m.def("load", &Load, py::arg("path"));
    m.def("mask_json", [](int arity, int points, const std::vector<std::string>& tensions,
                          const std::string& vertexParameter) {
        std::vector<mask::Rational> resolved = tools::ParseTensions("tensions", arity, tensions);
        mask::Rational v;
        try {
            v = mask::ParseRational(vertexParameter);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(std::string("vertex_parameter: ") + e.what());
        }
        return tools::GetMaskJson(mask::LagrangeMask(arity, points, resolved, v));
    });

    m.def("check_scheme", [](const py::dict& scheme) {
        // The scheme's parameters as the library takes them: a bad one raises now.
        ToSchemeOptions(scheme).CreateScheme();
    });
    m.def("analyze_json", [](const py::dict& scheme, bool schemeGiven,
                             const std::string& vertexParameter, bool scanTension, int order,
                             int maxSteps, const std::vector<int>& valences,
                             const std::vector<std::string>& given) {
        tools::AnalyzeOptions o;
        o.scheme = ToSchemeOptions(scheme);
        o.schemeGiven = schemeGiven;
        o.vertexParameter = vertexParameter;
        o.scanTension = scanTension;
        o.order = order;
        o.maxSteps = maxSteps;
        o.valences = valences;
        o.format = tools::GetReportFormatNames().GetName(tools::ReportFormat::Json);
        // The keyword arguments by their Python names: "max-steps" is max_steps=.
        tools::CheckAnalysisOptions(o, given, [](const std::string& key) {
            std::string name = key == "valence" ? "valences" : key == "tension" ? "tensions" : key;
            std::replace(name.begin(), name.end(), '-', '_');
            return name + "=";
        });
        std::ostringstream out;
        {
            py::gil_scoped_release release;
            tools::WriteAnalysis(o, out);
        }
        return out.str();
    });

    BindTables(m);
}
