#include "util/vector_exp.h"

#include <cmath>

#ifdef MESHEMD_WITH_LIBMVEC
#include <immintrin.h>
// libmvec's exp (x86-64 vector function ABI): two lanes in SSE2 registers on every x86-64
// processor, four in AVX2 registers where the processor has AVX2 (checked at run time; the
// four-lane variant is called only from code compiled for AVX2). glibc picks the best
// implementation of each for the processor when the library is loaded.
extern "C" __m128d _ZGVbN2v_exp(__m128d);
// (The target attribute, not GCC's target pragma, which clang ignores.)
extern "C" __attribute__((target("avx2"))) __m256d _ZGVdN4v_exp(__m256d);
namespace {
__attribute__((target("avx2"))) std::size_t exp4_in_place(double* x, std::size_t n) {
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) _mm256_storeu_pd(x + k, _ZGVdN4v_exp(_mm256_loadu_pd(x + k)));
  return k;
}
}  // namespace
namespace {
// (__builtin_cpu_init: this initialiser may run before libgcc's own.)
const bool has_avx2 = [] {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") != 0;
}();
}  // namespace
#endif

namespace meshemd {

void exp_in_place(double* x, std::size_t n) {
  std::size_t k = 0;
#ifdef MESHEMD_WITH_LIBMVEC
  if (has_avx2) k = exp4_in_place(x, n);
  for (; k + 2 <= n; k += 2) _mm_storeu_pd(x + k, _ZGVbN2v_exp(_mm_loadu_pd(x + k)));
#endif
  for (; k < n; ++k) x[k] = std::exp(x[k]);
}

bool vector_exp_available() {
#ifdef MESHEMD_WITH_LIBMVEC
  return true;
#else
  return false;
#endif
}

}  // namespace meshemd
