#ifndef ISUBD_BENCH_FVAR_LIMIT_BENCH_H
#define ISUBD_BENCH_FVAR_LIMIT_BENCH_H

namespace isubd_bench {

/// Registers BM_FVarBuild, BM_FVarEval, BM_LimitBuild, BM_LimitEval, BM_LocationBuild and
/// BM_LocationEval (fvarLimitBench.cpp).
void RegisterFVarLimitBenchmarks();

} // namespace isubd_bench

#endif // ISUBD_BENCH_FVAR_LIMIT_BENCH_H
