// GOMP_parallel of the process runtime: CHOLMOD's teams of one, run inline.
//
// With ExecutionPolicy::serial_solver_openmp the library keeps the OpenMP regions that
// CHOLMOD's supernodal factorisation opens (one for every large supernode and update: hundreds
// of thousands per factorisation at 416k vertices) to teams of one. libgomp still starts and
// ends a team for each, and ending one is a futex_wake system call even when the team is the
// calling thread alone. Where a system call costs 1.2 us (the project's virtual machines), a
// factorisation of a 160k-vertex grid bilaplacian made 108k of them: 0.42-0.54 s with the
// regions as teams of one, 0.26-0.31 s with their bodies called directly
// (docs/performance.md).
//
// GOMP_parallel is the entry point GCC compiles `#pragma omp parallel` into (libgomp's ABI
// since GCC 4.9; the only one of libgomp's region entry points CHOLMOD imports, beside
// omp_get_num_threads and omp_get_thread_num for its static schedules). Defined in the
// executable, it takes the place of libgomp's for the whole process, so it forwards every
// region to libgomp's own definition except on a thread inside the library's CHOLMOD calls
// (detail::inline_openmp_regions()) that is not itself in an OpenMP team: there a team of one
// is exactly the body called on the thread, whose omp_get_num_threads() is 1 and
// omp_get_thread_num() 0, so each static loop runs whole and in order (the same factor, bit for
// bit). A thread that is in a team (a caller's own parallel region) goes through libgomp, which
// gives the nested region its team of one.
#include "linalg/process_hooks.h"
#include "linalg/symbols.h"

namespace {
using RegionFn = void (*)(void*);
using ParallelFn = void (*)(RegionFn, void*, unsigned, unsigned);
using CountFn = int (*)();

// libgomp's definitions (the next ones after this object's in the search order), looked up
// once; null without libgomp in the process.
ParallelFn next_parallel() {
  static const auto f = meshemd::detail::next_symbol<ParallelFn>("GOMP_parallel");
  return f;
}
CountFn team_size() {
  static const auto f = meshemd::detail::process_symbol<CountFn>("omp_get_num_threads");
  return f;
}
}  // namespace

extern "C" __attribute__((visibility("default"))) void GOMP_parallel(RegionFn fn, void* data, unsigned num_threads,
                                                                     unsigned flags) {
  const ParallelFn next = next_parallel();
  const CountFn size = team_size();
  if (!next || (meshemd::detail::inline_openmp_regions() && size && size() == 1)) {
    // The team of one, inline (and without a libgomp to forward to, a team of one is all
    // there can be).
    meshemd::detail::count_inline_openmp_region();
    fn(data);
    return;
  }
  next(fn, data, num_threads, flags);
}
