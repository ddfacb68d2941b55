#include "linalg/blas_threads.h"

#include "linalg/process_hooks.h"
#include "linalg/symbols.h"
#include "util/execution.h"
#include "util/parallel.h"

namespace meshemd {

namespace {
using GetFn = int (*)();
using SetFn = void (*)(int);
// Looked up once; null if the process has no such symbol (another BLAS, no OpenMP).
using detail::process_symbol;
GetFn get_fn() {
  static const GetFn f = process_symbol<GetFn>("openblas_get_num_threads");
  return f;
}
SetFn set_fn() {
  static const SetFn f = process_symbol<SetFn>("openblas_set_num_threads");
  return f;
}
// CHOLMOD's supernodal factorisation also opens OpenMP regions (Debian builds it with libgomp).
// The OpenMP settings used here are those of the calling thread.
GetFn omp_get_fn() {
  static const GetFn f = process_symbol<GetFn>("omp_get_max_threads");
  return f;
}
SetFn omp_set_fn() {
  static const SetFn f = process_symbol<SetFn>("omp_set_num_threads");
  return f;
}
GetFn omp_get_levels_fn() {
  static const GetFn f = process_symbol<GetFn>("omp_get_max_active_levels");
  return f;
}
SetFn omp_set_levels_fn() {
  static const SetFn f = process_symbol<SetFn>("omp_set_max_active_levels");
  return f;
}
}  // namespace

ScopedNoOpenMP::ScopedNoOpenMP() {
  if (!detail::execution().serial_solver_openmp) return;
  active_ = true;
  inline_previous_ = detail::inline_openmp_regions();
  detail::set_inline_openmp_regions(true);
  const GetFn get = omp_get_levels_fn();
  const SetFn set = omp_set_levels_fn();
  if (!get || !set) return;
  previous_ = get();
  if (previous_ != 0) set(0);
}

ScopedNoOpenMP::~ScopedNoOpenMP() {
  if (!active_) return;
  detail::set_inline_openmp_regions(inline_previous_);
  if (previous_ > 0)
    if (const SetFn set = omp_set_levels_fn(); set) set(previous_);
}

int blas_threads() {
  const GetFn get = get_fn();
  return get ? get() : 0;
}

ScopedBlasThreads::ScopedBlasThreads(int threads) {
  if (threads <= 0 || !detail::execution().configure_blas_threads) return;
  if (const GetFn oget = omp_get_fn(); oget)
    if (const SetFn oset = omp_set_fn(); oset) {
      omp_previous_ = oget();
      if (omp_previous_ != threads) oset(threads);
    }
  const GetFn get = get_fn();
  const SetFn set = set_fn();
  if (!get || !set) return;
  previous_ = get();
  if (previous_ != threads) set(threads);
}

ScopedBlasThreads::~ScopedBlasThreads() {
  if (omp_previous_ > 0)
    if (const SetFn os = omp_set_fn(); os) os(omp_previous_);
  if (previous_ <= 0) return;
  if (const SetFn set = set_fn(); set && blas_threads() != previous_) set(previous_);
}

namespace detail {

bool concurrent_blas() {
  if (default_threads() < 2) return false;
  return execution().configure_blas_threads || blas_threads() <= 1;
}

bool concurrent_factorizations() {
  if (!concurrent_blas()) return false;
  if (execution().serial_solver_openmp) return true;
  static const bool openmp = process_symbol<int (*)()>("omp_get_max_threads") != nullptr;
  return !openmp;
}

}  // namespace detail

}  // namespace meshemd
