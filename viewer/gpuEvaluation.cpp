#include <glad/gl.h> // before Osd's GL headers, which include GL/gl.h

#include "gpuEvaluation.h"

#include "isubd/tools/names.h"

#include <opensubdiv/osd/bufferDescriptor.h>
#include <opensubdiv/osd/glComputeEvaluator.h>
#include <opensubdiv/osd/glVertexBuffer.h>
#include <opensubdiv/osd/glXFBEvaluator.h>

#include <stdexcept>

namespace isubd {
namespace viewer {

namespace Osd = OpenSubdiv::Osd;

namespace {

const tools::NameTable<GpuEvaluatorKind> kGpuEvaluatorNames(
    {{"osd-glcompute", GpuEvaluatorKind::GLCompute}, {"osd-glxfb", GpuEvaluatorKind::GLXFB}});

} // namespace

bool ParseGpuEvaluator(const std::string& name, GpuEvaluatorKind& kind) {
    const GpuEvaluatorKind* k = kGpuEvaluatorNames.Find(name);
    if (k) {
        kind = *k;
    }
    return k != nullptr;
}

const char* GetGpuEvaluatorName(GpuEvaluatorKind kind) {
    return kGpuEvaluatorNames.GetName(kind);
}

std::vector<std::string> GetGpuEvaluatorNames() {
    return kGpuEvaluatorNames.GetNames();
}

namespace {

std::vector<float> ReadBuffer(Osd::GLVertexBuffer* buffer) {
    std::vector<float> values;
    if (!buffer) {
        return values;
    }
    values.resize(std::size_t(buffer->GetNumVertices()) * std::size_t(buffer->GetNumElements()));
    glBindBuffer(GL_ARRAY_BUFFER, buffer->BindVBO());
    glGetBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(values.size() * sizeof(float)),
                       values.data());
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    return values;
}

Osd::GLVertexBuffer* CreateBuffer(int numVertices) {
    Osd::GLVertexBuffer* buffer = Osd::GLVertexBuffer::Create(3, numVertices);
    if (!buffer) {
        throw std::runtime_error("Osd::GLVertexBuffer::Create failed for " +
                                 std::to_string(numVertices) + " vertices");
    }
    return buffer;
}

} // namespace

struct GpuEvaluation::Impl {
    virtual ~Impl() = default;
    virtual void Evaluate() = 0;
    std::unique_ptr<Osd::GLVertexBuffer> control, positions, du, dv;
};

namespace {

// EVALUATOR is Osd::GLComputeEvaluator with Osd::GLStencilTableSSBO, or Osd::GLXFBEvaluator
// with Osd::GLStencilTableTBO: the two have the same interface.
template <class EVALUATOR, class TABLE>
struct EvaluatorImpl : GpuEvaluation::Impl {
    const Osd::BufferDescriptor desc{0, 3, 3};
    std::unique_ptr<EVALUATOR> evaluator;
    std::unique_ptr<TABLE> table;

    template <class FAR_TABLE>
    EvaluatorImpl(const char* name, const FAR_TABLE& farTable, bool tangents,
                  int numControlPoints) {
        const Osd::BufferDescriptor none;
        // First the evaluator, then the table's GL copy.
        evaluator.reset(
            EVALUATOR::Create(desc, desc, tangents ? desc : none, tangents ? desc : none));
        if (!evaluator) {
            throw std::runtime_error(std::string(name) +
                                     " could not compile its kernel in this context (needs "
                                     "OpenGL 4.3 compute shaders or 3.3 transform feedback)");
        }
        table.reset(TABLE::Create(&farTable));
        control.reset(CreateBuffer(numControlPoints));
        positions.reset(CreateBuffer(farTable.GetNumStencils()));
        if (tangents) {
            du.reset(CreateBuffer(farTable.GetNumStencils()));
            dv.reset(CreateBuffer(farTable.GetNumStencils()));
        }
    }
    void Evaluate() override {
        const bool ok =
            du ? evaluator->EvalStencils(control.get(), desc, positions.get(), desc, du.get(), desc,
                                         dv.get(), desc, table.get())
               : evaluator->EvalStencils(control.get(), desc, positions.get(), desc, table.get());
        if (!ok) {
            throw std::runtime_error("Osd's GL evaluator refused the stencil table");
        }
        // Osd's compute kernel only orders texture fetches; we draw from and read these.
        if (glMemoryBarrier) {
            glMemoryBarrier(GL_VERTEX_ATTRIB_ARRAY_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
        }
    }
};

template <class FAR_TABLE>
std::unique_ptr<GpuEvaluation::Impl> CreateImpl(GpuEvaluatorKind kind, const FAR_TABLE& table,
                                                bool tangents, int numControlPoints) {
    if (kind == GpuEvaluatorKind::GLCompute) {
        return std::make_unique<EvaluatorImpl<Osd::GLComputeEvaluator, Osd::GLStencilTableSSBO>>(
            "Osd::GLComputeEvaluator", table, tangents, numControlPoints);
    }
    return std::make_unique<EvaluatorImpl<Osd::GLXFBEvaluator, Osd::GLStencilTableTBO>>(
        "Osd::GLXFBEvaluator", table, tangents, numControlPoints);
}

} // namespace

GpuEvaluation::GpuEvaluation(GpuEvaluatorKind kind, const far::StencilTable* vertexTable,
                             const far::LimitStencilTable* limitTable, int numControlPoints) {
    if (limitTable) {
        _impl = CreateImpl(kind, *limitTable, true, numControlPoints);
    } else if (vertexTable) {
        _impl = CreateImpl(kind, *vertexTable, false, numControlPoints);
    } else {
        throw std::invalid_argument("GpuEvaluation needs a stencil table (level >= 1)");
    }
}

GpuEvaluation::~GpuEvaluation() = default;

void GpuEvaluation::Evaluate(const std::vector<float>& controlPoints) {
    _impl->control->UpdateData(controlPoints.data(), 0, int(controlPoints.size() / 3));
    _impl->Evaluate();
}

void GpuEvaluation::Finish() {
    glFinish();
}

int GpuEvaluation::GetNumVertices() const {
    return _impl->positions->GetNumVertices();
}

unsigned GpuEvaluation::GetPositionBuffer() const {
    return _impl->positions->BindVBO();
}
unsigned GpuEvaluation::GetDuBuffer() const {
    return _impl->du ? _impl->du->BindVBO() : 0;
}
unsigned GpuEvaluation::GetDvBuffer() const {
    return _impl->dv ? _impl->dv->BindVBO() : 0;
}

std::vector<float> GpuEvaluation::ReadPositions() const {
    return ReadBuffer(_impl->positions.get());
}
std::vector<float> GpuEvaluation::ReadDu() const {
    return ReadBuffer(_impl->du.get());
}
std::vector<float> GpuEvaluation::ReadDv() const {
    return ReadBuffer(_impl->dv.get());
}

} // namespace viewer
} // namespace isubd
