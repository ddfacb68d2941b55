#include "meshemd/runtime/process_runtime.h"

#include "linalg/process_hooks.h"
#include "linalg/symbols.h"
#include "meshemd/runtime/memory.h"

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

extern "C" void GOMP_parallel(void (*)(void*), void*, unsigned, unsigned);

namespace meshemd::runtime {

namespace detail {
bool thread_rand_in_effect();  // thread_rand.cpp
}

namespace {
// Linux keeps a nice value per thread; PRIO_PROCESS with a thread id sets that thread's.
// Cannot be undone by the thread (raising a priority needs privileges): for threads that end
// with their task, as the library's background helpers do.
void lower_this_thread_priority() {
#if defined(__linux__)
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  (void)setpriority(PRIO_PROCESS, tid, 19);  // best effort: the work is the same either way
#endif
}
}  // namespace

ProcessRuntimeStatus install(const ProcessRuntimeOptions& options) {
  ProcessRuntimeStatus status;
  meshemd::detail::ProcessHooks hooks;
  hooks.thread_local_rand = status.thread_local_rand = detail::thread_rand_in_effect();
  if (options.lower_background_priority) hooks.background_thread_started = &lower_this_thread_priority;
  meshemd::detail::set_process_hooks(hooks);
  using ParallelFn = void (*)(void (*)(void*), void*, unsigned, unsigned);
  status.inline_openmp = meshemd::detail::process_symbol<ParallelFn>("GOMP_parallel") == &GOMP_parallel;
  if (options.huge_pages) status.huge_page_bytes = heap_on_huge_pages();
  if (options.huge_pages || options.retain_freed_memory) status.retained_heap = retain_freed_memory();
  return status;
}

long inline_openmp_regions_run() { return meshemd::detail::inline_openmp_region_count(); }

}  // namespace meshemd::runtime
