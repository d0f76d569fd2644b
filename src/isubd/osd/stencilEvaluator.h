#ifndef ISUBD_OSD_STENCIL_EVALUATOR_H
#define ISUBD_OSD_STENCIL_EVALUATOR_H

#include <opensubdiv/osd/bufferDescriptor.h>

namespace isubd {
namespace osd {

/// \brief isubd's stencil evaluator: the call shape of Osd::CpuEvaluator::EvalStencils,
/// for any Far::StencilTable, several times faster.
///
/// Osd::CpuEvaluator reaches a small fraction of the memory bandwidth on xyz data, and
/// Osd::OmpEvaluator slows down with more threads (its per-thread accumulators share cache
/// lines). This evaluator walks the stencils in order with kernels specialised for 3 and
/// 4 floats (independent accumulators, no per-entry function calls), and splits a range
/// into contiguous, weight-balanced blocks, one per thread, whose boundaries are aligned so
/// that no two threads write one cache line. Results equal Osd::CpuEvaluator's up to float
/// rounding (the order of the sums differs). docs/performance.md has the figures.
class StencilEvaluator {
public:
    /// Applies stencils [start, end) (end < 0: all) of `table`, writing stencil `start` to
    /// dstDesc.offset as Osd does. numThreads <= 0: OpenMP's default. Returns false for
    /// descriptors it cannot serve (length < 1 or larger than the stride).
    template <class SRC_BUFFER, class DST_BUFFER, class STENCIL_TABLE>
    static bool
    EvalStencils(SRC_BUFFER* srcBuffer, const OpenSubdiv::Osd::BufferDescriptor& srcDesc,
                 DST_BUFFER* dstBuffer, const OpenSubdiv::Osd::BufferDescriptor& dstDesc,
                 const STENCIL_TABLE* table, int numThreads = 1, int start = 0, int end = -1) {
        if (end < 0) {
            end = table->GetNumStencils();
        }
        if (end <= start) {
            return true;
        }
        return EvalStencils(srcBuffer->BindCpuBuffer(), srcDesc, dstBuffer->BindCpuBuffer(),
                            dstDesc, &table->GetSizes()[0], &table->GetOffsets()[0],
                            &table->GetControlIndices()[0], &table->GetWeights()[0], start, end,
                            numThreads);
    }

    /// The same on raw arrays (Osd::CpuEvaluator's second form).
    static bool EvalStencils(const float* src, const OpenSubdiv::Osd::BufferDescriptor& srcDesc,
                             float* dst, const OpenSubdiv::Osd::BufferDescriptor& dstDesc,
                             const int* sizes, const int* offsets, const int* indices,
                             const float* weights, int start, int end, int numThreads = 1);

    /// Double precision, for Far::StencilTableReal<double> (which Osd cannot evaluate).
    static bool EvalStencils(const double* src, const OpenSubdiv::Osd::BufferDescriptor& srcDesc,
                             double* dst, const OpenSubdiv::Osd::BufferDescriptor& dstDesc,
                             const int* sizes, const int* offsets, const int* indices,
                             const double* weights, int start, int end, int numThreads = 1);
};

} // namespace osd
} // namespace isubd

#endif // ISUBD_OSD_STENCIL_EVALUATOR_H
