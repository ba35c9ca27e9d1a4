# sdfdem_simd: an interface target with the solver's instruction set and floating-point rules.
#
# The pair-force batches (solver/engine/pair_force_batch.h) run kPairLanes contacts per instruction;
# AVX2 holds all four lanes in one register, the x86-64 baseline (SSE2) in two. As GROMACS
# does, the default builds for the machine that builds: SDFDEM_SIMD=AUTO takes AVX2
# (-march=x86-64-v3) when this machine runs it, else the baseline. A binary built with AVX2
# does not run on a processor without it; build with -DSDFDEM_SIMD=SSE2 to carry it elsewhere.
#
# -ffp-contract=off always: with FMA available, GCC would otherwise fuse a*b + c where it
# pleases, differently in the scalar and the batched code. Without fusing, every lane does the
# scalar law's IEEE operations, so the results are the same bits for any SIMD level (and, as
# before, for any thread count).
set(SDFDEM_SIMD AUTO CACHE STRING "Solver SIMD level: AUTO (the build machine's best), AVX2 or SSE2")
set_property(CACHE SDFDEM_SIMD PROPERTY STRINGS AUTO AVX2 SSE2)

set(_sdfdem_simd ${SDFDEM_SIMD})
if(_sdfdem_simd STREQUAL "AUTO")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS -march=x86-64-v3)
  check_cxx_source_runs("
    #include <immintrin.h>
    int main() {
      if (!__builtin_cpu_supports(\"avx2\") || !__builtin_cpu_supports(\"fma\")) return 1;
      volatile double a[4] = {1, 2, 3, 4};
      __m256d v = _mm256_loadu_pd(const_cast<double*>(a));
      v = _mm256_sqrt_pd(_mm256_mul_pd(v, v));
      double r[4];
      _mm256_storeu_pd(r, v);
      return r[3] == 4.0 ? 0 : 1;
    }" SDFDEM_HOST_RUNS_AVX2)
  unset(CMAKE_REQUIRED_FLAGS)
  if(SDFDEM_HOST_RUNS_AVX2)
    set(_sdfdem_simd AVX2)
  else()
    set(_sdfdem_simd SSE2)
  endif()
endif()
if(NOT _sdfdem_simd MATCHES "^(AVX2|SSE2)$")
  message(FATAL_ERROR "SDFDEM_SIMD='${SDFDEM_SIMD}': use AUTO, AVX2 or SSE2")
endif()
message(STATUS "sdfdem solver SIMD: ${_sdfdem_simd} (SDFDEM_SIMD=${SDFDEM_SIMD})")
set(SDFDEM_SIMD_LEVEL ${_sdfdem_simd})

add_library(sdfdem_simd INTERFACE)
target_compile_options(sdfdem_simd INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>
  $<$<STREQUAL:${_sdfdem_simd},AVX2>:-march=x86-64-v3>)
target_compile_definitions(sdfdem_simd INTERFACE SDFDEM_SIMD_LEVEL="${_sdfdem_simd}")
