// rand() and srand() of the process runtime: a state per thread, for METIS orderings in two
// threads at once.
//
// Debian's METIS draws its random numbers from the C library's rand(), reseeded by srand() at
// the start of every METIS call. That state is process-wide: two orderings in two threads
// would interleave their draws, and each permutation would depend on the timing.
//
// Defined in the executable, rand and srand take the place of the C library's for the whole
// process (the linker exports them because libmetis imports them). On a thread inside a
// ScopedThreadRand (the library's flag detail::thread_rand_requested()) they draw from and seed
// a state of that thread's own, kept by the C library's own reentrant generator (initstate_r /
// srandom_r / random_r on a 128-byte state: the generator and state size that rand() uses), so
// a METIS call there draws exactly the numbers it would draw alone in the process. Everywhere
// else they forward to the C library's rand and srand.
#include <cstdint>
#include <cstdlib>

#include "linalg/process_hooks.h"
#include "linalg/symbols.h"

namespace {
struct ThreadState {
  random_data data{};
  alignas(std::int32_t) char bytes[128] = {};
  bool ready = false;
};
thread_local ThreadState state;

random_data& thread_state() {
  if (!state.ready) {
    initstate_r(1, state.bytes, sizeof state.bytes,
                &state.data);  // rand()'s state before any srand()
    state.ready = true;
  }
  return state.data;
}

using RandFn = int (*)();
using SrandFn = void (*)(unsigned);
// The C library's definitions (the next ones after this object's), looked up once.
RandFn next_rand() {
  static const auto f = meshemd::detail::next_symbol<RandFn>("rand");
  return f;
}
SrandFn next_srand() {
  static const auto f = meshemd::detail::next_symbol<SrandFn>("srand");
  return f;
}
}  // namespace

extern "C" __attribute__((visibility("default"))) int rand() noexcept {
  const RandFn next = next_rand();
  if (meshemd::detail::thread_rand_requested() || !next) {
    std::int32_t r = 0;
    random_r(&thread_state(), &r);
    return r;
  }
  return next();
}

extern "C" __attribute__((visibility("default"))) void srand(unsigned seed) noexcept {
  const SrandFn next = next_srand();
  if (meshemd::detail::thread_rand_requested() || !next) {
    srandom_r(seed, &thread_state());
    return;
  }
  next(seed);
}

namespace meshemd::runtime::detail {
// Whether the process's rand and srand (what libmetis's calls bind to) are the ones above.
bool thread_rand_in_effect() {
  return meshemd::detail::process_symbol<int (*)()>("rand") == &rand &&
         meshemd::detail::process_symbol<void (*)(unsigned)>("srand") == &srand;
}
}  // namespace meshemd::runtime::detail
