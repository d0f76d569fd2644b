#include "isubd/osd/stencilEvaluator.h"

#include <algorithm>
#include <type_traits>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <omp.h>

namespace isubd {
namespace osd {

namespace {

using OpenSubdiv::Osd::BufferDescriptor;

// DIM floats per vertex, known at compile time: the accumulators live in registers and
// two entries are in flight at once (the gathers of one overlap the sums of the other).
// dst holds stencil `first`; stencils [begin, end) are written.
template <int DIM, class REAL>
void Kernel(const REAL* __restrict src, int srcStride, REAL* __restrict dst, int dstStride,
            int first, const int* __restrict sizes, const int* __restrict indices,
            const REAL* __restrict weights, int begin, int end) {
    for (int s = begin; s < end; ++s) {
        const int n = sizes[s];
        // Four entries in flight: their gathers overlap, and the four sums are independent.
        REAL a[DIM] = {}, b[DIM] = {}, c[DIM] = {}, d[DIM] = {};
        int k = 0;
        for (; k + 3 < n; k += 4) {
            const REAL* p0 = src + static_cast<std::ptrdiff_t>(indices[k]) * srcStride;
            const REAL* p1 = src + static_cast<std::ptrdiff_t>(indices[k + 1]) * srcStride;
            const REAL* p2 = src + static_cast<std::ptrdiff_t>(indices[k + 2]) * srcStride;
            const REAL* p3 = src + static_cast<std::ptrdiff_t>(indices[k + 3]) * srcStride;
            const REAL w0 = weights[k], w1 = weights[k + 1], w2 = weights[k + 2],
                       w3 = weights[k + 3];
            for (int i = 0; i < DIM; ++i) {
                a[i] += w0 * p0[i];
                b[i] += w1 * p1[i];
                c[i] += w2 * p2[i];
                d[i] += w3 * p3[i];
            }
        }
        for (; k < n; ++k) {
            const REAL* p = src + static_cast<std::ptrdiff_t>(indices[k]) * srcStride;
            for (int i = 0; i < DIM; ++i) {
                a[i] += weights[k] * p[i];
            }
        }
        REAL* out = dst + static_cast<std::ptrdiff_t>(s - first) * dstStride;
        for (int i = 0; i < DIM; ++i) {
            out[i] = (a[i] + b[i]) + (c[i] + d[i]);
        }
        indices += n;
        weights += n;
    }
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ISUBD_XYZ_AVX2 1

// A vertex's x, y, z as lanes 0-2 (lane 3 zero) in one masked load, which never reads
// past z (the last vertex of a buffer may end a page).
__attribute__((target("avx2"))) inline __m128 LoadXyz(const float* p) {
    return _mm_maskload_ps(p, _mm_setr_epi32(-1, -1, -1, 0));
}

// Kernel<3, float> with two entries per 256-bit operation: lanes 0-2 hold sum a (entries
// 0 mod 4) or c (2 mod 4), lanes 4-6 sum b or d. Each lane does the scalar kernel's own
// multiply and add in the same order (no fused multiply-add: "fma" is not targeted), so
// the values are Kernel<3, float>'s bit for bit. Run where the CPU has AVX2.
// STRIDE is the source stride if known at compile time (else 0): the index arithmetic is
// then shifts and adds, not multiplies (one multiplier; four multiplies per four entries
// would bound the loop).
template <int STRIDE>
__attribute__((target("avx2"))) void
KernelXyzAvx2(const float* __restrict src, int srcStride, float* __restrict dst, int dstStride,
              int first, const int* __restrict sizes, const int* __restrict indices,
              const float* __restrict weights, int begin, int end) {
    const std::ptrdiff_t stride = STRIDE > 0 ? STRIDE : srcStride;
    const __m256i lo = _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1);
    const __m256i hi = _mm256_setr_epi32(2, 2, 2, 2, 3, 3, 3, 3);
    for (int s = begin; s < end; ++s) {
        const int n = sizes[s];
        __m256 ab = _mm256_setzero_ps(), cd = _mm256_setzero_ps();
        int k = 0;
        for (; k + 3 < n; k += 4) {
            const float* p0 = src + static_cast<std::ptrdiff_t>(indices[k]) * stride;
            const float* p1 = src + static_cast<std::ptrdiff_t>(indices[k + 1]) * stride;
            const float* p2 = src + static_cast<std::ptrdiff_t>(indices[k + 2]) * stride;
            const float* p3 = src + static_cast<std::ptrdiff_t>(indices[k + 3]) * stride;
            const __m256 w = _mm256_castps128_ps256(_mm_loadu_ps(weights + k));
            const __m256 p01 = _mm256_set_m128(LoadXyz(p1), LoadXyz(p0));
            const __m256 p23 = _mm256_set_m128(LoadXyz(p3), LoadXyz(p2));
            ab = _mm256_add_ps(ab, _mm256_mul_ps(_mm256_permutevar8x32_ps(w, lo), p01));
            cd = _mm256_add_ps(cd, _mm256_mul_ps(_mm256_permutevar8x32_ps(w, hi), p23));
        }
        alignas(32) float sumsAB[8], sumsCD[8];
        _mm256_store_ps(sumsAB, ab);
        _mm256_store_ps(sumsCD, cd);
        for (; k < n; ++k) {
            const float* p = src + static_cast<std::ptrdiff_t>(indices[k]) * stride;
            for (int i = 0; i < 3; ++i) {
                sumsAB[i] += weights[k] * p[i];
            }
        }
        float* out = dst + static_cast<std::ptrdiff_t>(s - first) * dstStride;
        for (int i = 0; i < 3; ++i) {
            out[i] = (sumsAB[i] + sumsAB[4 + i]) + (sumsCD[i] + sumsCD[4 + i]);
        }
        indices += n;
        weights += n;
    }
}

bool HasAvx2() {
    static const bool has = __builtin_cpu_supports("avx2");
    return has;
}
#endif

// DIM floats, summed in entry order as KernelAny does (the same values, bit for bit), with
// the accumulators in registers.
template <int DIM, class REAL>
void KernelInOrder(const REAL* __restrict src, int srcStride, REAL* __restrict dst, int dstStride,
                   int first, const int* __restrict sizes, const int* __restrict indices,
                   const REAL* __restrict weights, int begin, int end) {
    for (int s = begin; s < end; ++s) {
        const int n = sizes[s];
        REAL a[DIM] = {};
        for (int k = 0; k < n; ++k) {
            const REAL* p = src + static_cast<std::ptrdiff_t>(indices[k]) * srcStride;
            for (int i = 0; i < DIM; ++i) {
                a[i] += weights[k] * p[i];
            }
        }
        REAL* out = dst + static_cast<std::ptrdiff_t>(s - first) * dstStride;
        for (int i = 0; i < DIM; ++i) {
            out[i] = a[i];
        }
        indices += n;
        weights += n;
    }
}

// Any length: one accumulator array per stencil.
template <class REAL>
void KernelAny(int length, const REAL* src, int srcStride, REAL* dst, int dstStride, int first,
               const int* sizes, const int* indices, const REAL* weights, int begin, int end) {
    std::vector<REAL> acc(length);
    for (int s = begin; s < end; ++s) {
        std::fill(acc.begin(), acc.end(), REAL(0));
        for (int k = 0; k < sizes[s]; ++k) {
            const REAL* p = src + static_cast<std::ptrdiff_t>(indices[k]) * srcStride;
            for (int c = 0; c < length; ++c) {
                acc[c] += weights[k] * p[c];
            }
        }
        std::copy(acc.begin(), acc.end(), dst + static_cast<std::ptrdiff_t>(s - first) * dstStride);
        indices += sizes[s];
        weights += sizes[s];
    }
}

template <class REAL>
void Run(const REAL* src, int srcStride, REAL* dst, int dstStride, int first, int length,
         const int* sizes, const int* indices, const REAL* weights, int begin, int end) {
    switch (length) {
    case 3:
#ifdef ISUBD_XYZ_AVX2
        if (std::is_same<REAL, float>::value && HasAvx2()) {
            const auto kernel = srcStride == 3   ? KernelXyzAvx2<3>
                                : srcStride == 4 ? KernelXyzAvx2<4>
                                                 : KernelXyzAvx2<0>;
            kernel(reinterpret_cast<const float*>(src), srcStride, reinterpret_cast<float*>(dst),
                   dstStride, first, sizes, indices, reinterpret_cast<const float*>(weights), begin,
                   end);
            break;
        }
#endif
        Kernel<3, REAL>(src, srcStride, dst, dstStride, first, sizes, indices, weights, begin, end);
        break;
    case 4:
        Kernel<4, REAL>(src, srcStride, dst, dstStride, first, sizes, indices, weights, begin, end);
        break;
    case 2: // texture coordinates: in order, so that they keep the generic path's values
        KernelInOrder<2, REAL>(src, srcStride, dst, dstStride, first, sizes, indices, weights,
                               begin, end);
        break;
    case 1:
        Kernel<1, REAL>(src, srcStride, dst, dstStride, first, sizes, indices, weights, begin, end);
        break;
    default:
        KernelAny(length, src, srcStride, dst, dstStride, first, sizes, indices, weights, begin,
                  end);
    }
}

template <class REAL>
bool Evaluate(const REAL* src, const BufferDescriptor& srcDesc, REAL* dst,
              const BufferDescriptor& dstDesc, const int* sizes, const int* offsets,
              const int* indices, const REAL* weights, int start, int end, int numThreads) {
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

} // namespace

bool StencilEvaluator::EvalStencils(const float* src, const BufferDescriptor& srcDesc, float* dst,
                                    const BufferDescriptor& dstDesc, const int* sizes,
                                    const int* offsets, const int* indices, const float* weights,
                                    int start, int end, int numThreads) {
    return Evaluate(src, srcDesc, dst, dstDesc, sizes, offsets, indices, weights, start, end,
                    numThreads);
}

bool StencilEvaluator::EvalStencils(const double* src, const BufferDescriptor& srcDesc, double* dst,
                                    const BufferDescriptor& dstDesc, const int* sizes,
                                    const int* offsets, const int* indices, const double* weights,
                                    int start, int end, int numThreads) {
    return Evaluate(src, srcDesc, dst, dstDesc, sizes, offsets, indices, weights, start, end,
                    numThreads);
}

} // namespace osd
} // namespace isubd
