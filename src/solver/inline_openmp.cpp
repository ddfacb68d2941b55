// CHOLMOD's OpenMP regions, run inline on the calling thread.
//
// Debian's CHOLMOD opens an OpenMP region (`#pragma omp parallel for ... if (...)`) for every
// large supernode and every large update in its supernodal factorisation: hundreds of
// thousands per factorisation at 416k vertices. ScopedNoOpenMP already makes each of them a
// team of one (max-active-levels 0: more threads cost more than they gave), but libgomp still
// starts and ends a team for each, and ending one is a futex_wake system call even when the
// team is the calling thread alone. On this project's virtual machines a system call costs
// 1.2 us and a factorisation of a 160k-vertex grid bilaplacian made 108k of them: 0.44-0.54 s
// with the regions as teams of one, 0.26-0.31 s with their bodies called directly
// (BENCHMARKS.md, thirteenth session).
//
// GOMP_parallel is the entry point GCC compiles `#pragma omp parallel` into (libgomp's ABI
// since GCC 4.9; the only one of libgomp's region entry points CHOLMOD imports, beside
// omp_get_num_threads and omp_get_thread_num for its static schedules). Defined here, it
// takes the place of libgomp's for the whole process (the executable's definition comes
// first in the dynamic linker's search), so it forwards every region to libgomp's own
// definition except on a thread inside a ScopedNoOpenMP that is not itself in an OpenMP team:
// there a team of one is exactly the body called on the thread, whose omp_get_num_threads()
// is 1 and omp_get_thread_num() 0, so each static loop runs whole and in order (the same
// factor, bit for bit). A thread that is in a team (a caller's own parallel region) goes
// through libgomp, which gives the nested region its team of one.
#include "inline_openmp.h"

#include "symbols.h"

namespace meshemd::detail {

namespace {
thread_local bool inline_here = false;
thread_local long inline_count = 0;  // per thread: no shared cache line on this hot path
}  // namespace

bool inline_openmp_regions() { return inline_here; }
void set_inline_openmp_regions(bool on) { inline_here = on; }
long inline_openmp_region_count() { return inline_count; }
void count_inline_openmp_region() { ++inline_count; }

}  // namespace meshemd::detail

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
