#pragma once
// What the library offers the process runtime (target meshemd::runtime,
// meshemd/runtime/process_runtime.h), and what the runtime tells the library once installed.
// The library alone defines no symbol of another library: these are thread-local flags it
// sets around its own calls, which the runtime's definitions of rand/srand and GOMP_parallel
// read, and a record of what the runtime provides.
namespace meshemd::detail {

// Set by ScopedThreadRand (src/linalg/ordering.h) on the calling thread: its METIS calls are to
// draw from a rand() state of the thread's own. Only the runtime's rand() reads it.
bool thread_rand_requested();
void set_thread_rand_requested(bool on);

// Set by ScopedNoOpenMP on the calling thread: the teams of one its OpenMP regions get may run
// inline. Only the runtime's GOMP_parallel reads it; it counts the regions it inlined here.
bool inline_openmp_regions();
void set_inline_openmp_regions(bool on);
long inline_openmp_region_count();
void count_inline_openmp_region();

struct ProcessHooks {
  // The process's rand() and srand() are the runtime's (a state per thread inside a
  // ScopedThreadRand): METIS calls in two threads at once stay deterministic.
  bool thread_local_rand = false;
  // Called first on a helper thread that works in the background (the envelopes' symbolic
  // analysis), e.g. to lower its priority.
  void (*background_thread_started)() = nullptr;
};
// Called by the runtime's install(), before the library starts threads.
void set_process_hooks(const ProcessHooks& hooks);
const ProcessHooks& process_hooks();

}  // namespace meshemd::detail
