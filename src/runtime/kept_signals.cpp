// signal() of the process runtime: the C library's, except for the signals the executable has
// kept (keep_signal_handlers), whose handlers a shared library can then not replace. GKlib (in
// METIS) sets its own SIGTERM handler around every ordering and jumps from it to a buffer of the
// thread that started that ordering: a SIGTERM delivered meanwhile to any other thread (the
// BLAS's, a second ordering's) crashed the process instead of reaching the executable's handler.
// Debian's GKlib calls __sysv_signal (System V semantics: the handler is reset when it runs, the
// signal not blocked in it), so that entry is the runtime's too. Both are implemented with
// sigaction as glibc's are.
#include <signal.h>

#include <atomic>
#include <initializer_list>

#include "meshemd/runtime/process_runtime.h"

namespace {

std::atomic<unsigned long> kept{0};  // bit s: signal s is kept
bool is_kept(int s) { return s > 0 && s < 64 && (kept.load() >> s & 1UL); }

sighandler_t set_handler(int s, sighandler_t handler, int flags) {
  struct sigaction now {};
  if (is_kept(s)) {  // the request is answered as if granted; nothing changes
    if (sigaction(s, nullptr, &now) != 0) return SIG_ERR;
    return now.sa_handler;
  }
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = flags;
  if (sigaction(s, &sa, &now) != 0) return SIG_ERR;
  return now.sa_handler;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) sighandler_t signal(int s, sighandler_t handler) noexcept {
  return set_handler(s, handler, SA_RESTART);
}

extern "C" __attribute__((visibility("default"))) sighandler_t __sysv_signal(int s, sighandler_t handler) noexcept {
  return set_handler(s, handler, SA_RESETHAND | SA_NODEFER);
}

namespace meshemd::runtime {

void keep_signal_handlers(std::initializer_list<int> signals) {
  for (int s : signals)
    if (s > 0 && s < 64) kept.fetch_or(1UL << s);
}

}  // namespace meshemd::runtime
