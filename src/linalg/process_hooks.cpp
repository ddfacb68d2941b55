#include "linalg/process_hooks.h"

#include <atomic>

namespace meshemd::detail {

namespace {
thread_local bool thread_rand_here = false;
thread_local bool inline_here = false;
thread_local long inline_count = 0;  // per thread: no shared cache line on this hot path
ProcessHooks hooks;
}  // namespace

bool thread_rand_requested() { return thread_rand_here; }
void set_thread_rand_requested(bool on) { thread_rand_here = on; }

bool inline_openmp_regions() { return inline_here; }
void set_inline_openmp_regions(bool on) { inline_here = on; }
long inline_openmp_region_count() { return inline_count; }
void count_inline_openmp_region() { ++inline_count; }

void set_process_hooks(const ProcessHooks& h) {
  hooks = h;
  std::atomic_thread_fence(std::memory_order_release);
}
const ProcessHooks& process_hooks() { return hooks; }

}  // namespace meshemd::detail
