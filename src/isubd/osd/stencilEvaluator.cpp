#include "isubd/osd/stencilEvaluator.h"

#include <algorithm>
#include <vector>

#include <omp.h>

namespace isubd {
namespace osd {

namespace {

using OpenSubdiv::Osd::BufferDescriptor;

// DIM floats per vertex, known at compile time: the accumulators live in registers and
// two entries are in flight at once (the gathers of one overlap the sums of the other).
// dst holds stencil `first`; stencils [begin, end) are written.
template <int DIM>
void Kernel(const float* src, int srcStride, float* dst, int dstStride, int first, const int* sizes,
            const int* indices, const float* weights, int begin, int end) {
    for (int s = begin; s < end; ++s) {
        const int n = sizes[s];
        float a[DIM] = {}, b[DIM] = {};
        int k = 0;
        for (; k + 1 < n; k += 2) {
            const float* p = src + static_cast<std::ptrdiff_t>(indices[k]) * srcStride;
            const float* q = src + static_cast<std::ptrdiff_t>(indices[k + 1]) * srcStride;
            const float wp = weights[k], wq = weights[k + 1];
            for (int c = 0; c < DIM; ++c) {
                a[c] += wp * p[c];
                b[c] += wq * q[c];
            }
        }
        if (k < n) {
            const float* p = src + static_cast<std::ptrdiff_t>(indices[k]) * srcStride;
            for (int c = 0; c < DIM; ++c) {
                a[c] += weights[k] * p[c];
            }
        }
        float* out = dst + static_cast<std::ptrdiff_t>(s - first) * dstStride;
        for (int c = 0; c < DIM; ++c) {
            out[c] = a[c] + b[c];
        }
        indices += n;
        weights += n;
    }
}

// Any length: one accumulator array per stencil.
void KernelAny(int length, const float* src, int srcStride, float* dst, int dstStride, int first,
               const int* sizes, const int* indices, const float* weights, int begin, int end) {
    std::vector<float> acc(length);
    for (int s = begin; s < end; ++s) {
        std::fill(acc.begin(), acc.end(), 0.0f);
        for (int k = 0; k < sizes[s]; ++k) {
            const float* p = src + static_cast<std::ptrdiff_t>(indices[k]) * srcStride;
            for (int c = 0; c < length; ++c) {
                acc[c] += weights[k] * p[c];
            }
        }
        std::copy(acc.begin(), acc.end(), dst + static_cast<std::ptrdiff_t>(s - first) * dstStride);
        indices += sizes[s];
        weights += sizes[s];
    }
}

void Run(const float* src, int srcStride, float* dst, int dstStride, int first, int length,
         const int* sizes, const int* indices, const float* weights, int begin, int end) {
    switch (length) {
    case 3:
        Kernel<3>(src, srcStride, dst, dstStride, first, sizes, indices, weights, begin, end);
        break;
    case 4:
        Kernel<4>(src, srcStride, dst, dstStride, first, sizes, indices, weights, begin, end);
        break;
    case 1:
        Kernel<1>(src, srcStride, dst, dstStride, first, sizes, indices, weights, begin, end);
        break;
    default:
        KernelAny(length, src, srcStride, dst, dstStride, first, sizes, indices, weights, begin,
                  end);
    }
}

} // namespace

bool StencilEvaluator::EvalStencils(const float* src, const BufferDescriptor& srcDesc, float* dst,
                                    const BufferDescriptor& dstDesc, const int* sizes,
                                    const int* offsets, const int* indices, const float* weights,
                                    int start, int end, int numThreads) {
    if (end <= start) {
        return true;
    }
    if (srcDesc.length < 1 || srcDesc.length != dstDesc.length || srcDesc.length > srcDesc.stride ||
        dstDesc.length > dstDesc.stride) {
        return false;
    }
    src += srcDesc.offset;
    dst += dstDesc.offset; // Osd writes stencil `start` at the destination offset

    const int threads = numThreads > 0 ? numThreads : omp_get_max_threads();
    const long long total =
        static_cast<long long>(offsets[end - 1]) + sizes[end - 1] - offsets[start];
    if (threads == 1 || end - start < 4096) {
        Run(src, srcDesc.stride, dst, dstDesc.stride, start, srcDesc.length, sizes,
            indices + offsets[start], weights + offsets[start], start, end);
        return true;
    }
#pragma omp parallel num_threads(threads)
    {
        // A contiguous block of about total/threads weights, its ends moved to multiples
        // of 16 stencils so that neighbouring threads never write the same cache line.
        const int t = omp_get_thread_num(), n = omp_get_num_threads();
        auto boundary = [&](int i) {
            if (i == 0) {
                return start;
            }
            if (i == n) {
                return end;
            }
            const long long target = offsets[start] + total * i / n;
            const int* at = std::lower_bound(offsets + start, offsets + end, target);
            int s = static_cast<int>(at - offsets);
            s = start + ((s - start) & ~15);
            return std::min(std::max(s, start), end);
        };
        const int begin = boundary(t), stop = boundary(t + 1);
        if (stop > begin) {
            Run(src, srcDesc.stride, dst, dstDesc.stride, start, srcDesc.length, sizes,
                indices + offsets[begin], weights + offsets[begin], begin, stop);
        }
    }
    return true;
}

} // namespace osd
} // namespace isubd
