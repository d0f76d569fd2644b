#include "isubd/osd/evaluator.h"

#include "isubd/osd/stencilEvaluator.h"

#include <opensubdiv/osd/bufferDescriptor.h>
#include <opensubdiv/osd/cpuEvaluator.h>
#include <opensubdiv/osd/cpuVertexBuffer.h>
#include <opensubdiv/osd/ompEvaluator.h>

#include <memory>
#include <stdexcept>

namespace isubd {
namespace osd {

namespace {

using OpenSubdiv::Osd::BufferDescriptor;
using OpenSubdiv::Osd::CpuVertexBuffer;

// dim floats per vertex, seen through the point facade that Far's UpdateValues expects.
class PrimvarArray {
public:
    struct Ref {
        float* p;
        int dim;
        void Clear() {
            for (int i = 0; i < dim; ++i) {
                p[i] = 0;
            }
        }
        void AddWithWeight(const Ref& src, float w) {
            for (int i = 0; i < dim; ++i) {
                p[i] += w * src.p[i];
            }
        }
    };
    PrimvarArray(float* base, int dim)
        : _base(base)
        , _dim(dim) {}
    Ref operator[](int i) const { return Ref{_base + static_cast<std::ptrdiff_t>(i) * _dim, _dim}; }

private:
    float* _base;
    int _dim;
};

void EvalRange(const far::StencilTable& table, EvaluatorKind kind, CpuVertexBuffer* buffer,
               const BufferDescriptor& src, int dstBase, int dim, int begin, int end) {
    // Osd writes stencil `begin` to the descriptor's offset: shift it there ourselves.
    const BufferDescriptor dst(dstBase * dim + begin * dim, dim, dim);
    float* data = buffer->BindCpuBuffer();
    const bool whole = begin == 0 && end == table.GetNumStencils();
    switch (kind) {
    case EvaluatorKind::OsdCpu:
        if (whole) {
            OpenSubdiv::Osd::CpuEvaluator::EvalStencils(buffer, src, buffer, dst, &table);
        } else {
            OpenSubdiv::Osd::CpuEvaluator::EvalStencils(
                data, src, data, dst, &table.GetSizes()[0], &table.GetOffsets()[0],
                &table.GetControlIndices()[0], &table.GetWeights()[0], begin, end);
        }
        break;
    case EvaluatorKind::OsdOmp:
        if (whole) {
            OpenSubdiv::Osd::OmpEvaluator::EvalStencils(buffer, src, buffer, dst, &table);
        } else {
            OpenSubdiv::Osd::OmpEvaluator::EvalStencils(
                data, src, data, dst, &table.GetSizes()[0], &table.GetOffsets()[0],
                &table.GetControlIndices()[0], &table.GetWeights()[0], begin, end);
        }
        break;
    case EvaluatorKind::Isubd:
        StencilEvaluator::EvalStencils(data, src, data, dst, &table.GetSizes()[0],
                                       &table.GetOffsets()[0], &table.GetControlIndices()[0],
                                       &table.GetWeights()[0], begin, end, 0);
        break;
    case EvaluatorKind::FarUpdateValues: {
        PrimvarArray srcValues(data + src.offset, dim);
        PrimvarArray dstValues(data + dstBase * dim, dim);
        table.UpdateValues(srcValues, dstValues, begin, end);
        break;
    }
    }
}

void CheckControlPoints(const std::vector<float>& controlPoints, int numControl, int dim) {
    if (controlPoints.size() != static_cast<std::size_t>(numControl) * dim) {
        throw std::invalid_argument("the table needs " + std::to_string(numControl) +
                                    " control points, got " +
                                    std::to_string(controlPoints.size() / dim));
    }
}

} // namespace

const char* GetEvaluatorName(EvaluatorKind kind) {
    switch (kind) {
    case EvaluatorKind::OsdCpu:
        return "osd-cpu";
    case EvaluatorKind::OsdOmp:
        return "osd-omp";
    case EvaluatorKind::FarUpdateValues:
        return "far";
    case EvaluatorKind::Isubd:
        return "isubd";
    }
    return "?";
}

struct StencilTableEvaluation::Buffer {
    std::unique_ptr<CpuVertexBuffer> vertices;
};

StencilTableEvaluation::StencilTableEvaluation(const far::StencilTable& table, int dim)
    : _table(table)
    , _dim(dim)
    , _buffer(new Buffer) {
    const far::StencilLayout& layout = table.GetLayout();
    const int numControl = table.GetNumControlVertices();
    // One buffer: the control points, then the table's output.
    _buffer->vertices.reset(CpuVertexBuffer::Create(dim, numControl + table.GetNumStencils()));
    // Where the table's stencil 0 lands in the buffer. A cascading table with control-vertex
    // stencils maps stencil i onto buffer vertex i, so its identity stencils would rewrite
    // the control points in place (which Far's UpdateValues cannot do: it clears the
    // destination first); the buffer already holds them, so they are skipped. Every other
    // table writes after the control points.
    _dstBase = (!layout.factorized && layout.controlVertexStencils) ? 0 : numControl;
}

StencilTableEvaluation::~StencilTableEvaluation() = default;

void StencilTableEvaluation::Evaluate(EvaluatorKind kind, const std::vector<float>& controlPoints,
                                      std::vector<float>& refined) {
    const far::StencilLayout& layout = _table.GetLayout();
    const int numControl = _table.GetNumControlVertices();
    const int numStencils = _table.GetNumStencils();
    CheckControlPoints(controlPoints, numControl, _dim);
    CpuVertexBuffer* buffer = _buffer->vertices.get();
    buffer->UpdateData(controlPoints.data(), 0, numControl);
    const BufferDescriptor src(0, _dim, _dim);
    if (layout.factorized) {
        EvalRange(_table, kind, buffer, src, _dstBase, _dim, 0, numStencils);
    } else {
        // Cascading: level k reads levels < k of the same buffer, so levels go in order.
        for (std::size_t i = 0; i + 1 < layout.levelBegin.size(); ++i) {
            EvalRange(_table, kind, buffer, src, _dstBase, _dim, layout.levelBegin[i],
                      layout.levelBegin[i + 1]);
        }
    }
    const float* data = buffer->BindCpuBuffer() + static_cast<std::size_t>(_dstBase) * _dim;
    refined.assign(data, data + static_cast<std::size_t>(numStencils) * _dim);
}

std::vector<float> EvaluateStencils(const far::StencilTable& table, EvaluatorKind kind,
                                    const std::vector<float>& controlPoints, int dim) {
    std::vector<float> refined;
    StencilTableEvaluation(table, dim).Evaluate(kind, controlPoints, refined);
    return refined;
}

LimitEvaluation EvaluateLimitStencils(const far::LimitStencilTable& table, EvaluatorKind kind,
                                      const std::vector<float>& controlPoints, int dim) {
    const int numControl = table.GetNumControlVertices();
    const int n = table.GetNumStencils();
    CheckControlPoints(controlPoints, numControl, dim);
    LimitEvaluation out;
    const std::size_t size = static_cast<std::size_t>(n) * dim;
    out.positions.assign(size, 0.0f);
    out.du.assign(size, 0.0f);
    out.dv.assign(size, 0.0f);
    if (n == 0) {
        return out;
    }
    const BufferDescriptor desc(0, dim, dim);
    const float* src = controlPoints.data();
    const int* sizes = &table.GetSizes()[0];
    const int* offsets = &table.GetOffsets()[0];
    const int* indices = &table.GetControlIndices()[0];
    const float* w = &table.GetWeights()[0];
    const float* wu = &table.GetDuWeights()[0];
    const float* wv = &table.GetDvWeights()[0];
    switch (kind) {
    case EvaluatorKind::OsdCpu:
        OpenSubdiv::Osd::CpuEvaluator::EvalStencils(src, desc, out.positions.data(), desc,
                                                    out.du.data(), desc, out.dv.data(), desc, sizes,
                                                    offsets, indices, w, wu, wv, 0, n);
        break;
    case EvaluatorKind::OsdOmp:
        OpenSubdiv::Osd::OmpEvaluator::EvalStencils(src, desc, out.positions.data(), desc,
                                                    out.du.data(), desc, out.dv.data(), desc, sizes,
                                                    offsets, indices, w, wu, wv, 0, n);
        break;
    case EvaluatorKind::Isubd: {
        const float* weights[3] = {w, wu, wv};
        float* dst[3] = {out.positions.data(), out.du.data(), out.dv.data()};
        for (int i = 0; i < 3; ++i) {
            StencilEvaluator::EvalStencils(src, desc, dst[i], desc, sizes, offsets, indices,
                                           weights[i], 0, n, 0);
        }
        break;
    }
    case EvaluatorKind::FarUpdateValues: {
        std::vector<float> control(controlPoints);
        PrimvarArray srcValues(control.data(), dim);
        PrimvarArray p(out.positions.data(), dim), u(out.du.data(), dim), v(out.dv.data(), dim);
        table.UpdateValues(srcValues, p);
        table.UpdateDerivs(srcValues, u, v);
        break;
    }
    }
    return out;
}

} // namespace osd
} // namespace isubd
