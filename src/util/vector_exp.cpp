#include "meshemd/util/vector_exp.h"

#include <cmath>

#ifdef MESHEMD_WITH_LIBMVEC
#include <emmintrin.h>
// libmvec's two-lane exp (x86-64 vector function ABI, SSE2 registers: every x86-64 processor);
// glibc picks the best implementation for the processor when the library is loaded.
extern "C" __m128d _ZGVbN2v_exp(__m128d);
#endif

namespace meshemd {

void exp_in_place(double* x, std::size_t n) {
  std::size_t k = 0;
#ifdef MESHEMD_WITH_LIBMVEC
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
