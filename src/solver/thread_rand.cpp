// rand() and srand() with a state per thread, for METIS orderings in two threads at once.
//
// Debian's METIS draws its random numbers from the C library's rand(), reseeded by srand() at
// the start of every METIS call. That state is process-wide: two orderings in two threads
// would interleave their draws, and each permutation would depend on the timing. The nested
// dissection therefore ordered the two halves of a split in two child processes (a state
// each), which on this project's virtual machines costs the fork, the copy-on-write faults
// and the first touch of the children's memory (lion-30k: 0.148 s with two children against
// 0.170 s in one process; BENCHMARKS.md, fourteenth session).
//
// Defined here, rand and srand take the place of the C library's for the whole process (the
// executable's definitions come first in the dynamic linker's search, and the linker exports
// them because libmetis imports them). On a thread inside a ScopedThreadRand they draw from
// and seed a state of that thread's own, kept by the C library's own reentrant generator
// (initstate_r / srandom_r / random_r on a 128-byte state: the generator and state size that
// rand() uses), so a METIS call there draws exactly the numbers it would draw alone in the
// process. Everywhere else they forward to the C library's rand and srand.
#include <cstdint>
#include <cstdlib>

#include "meshemd/solver/ordering.h"
#include "symbols.h"

namespace {
thread_local bool own_state = false;

struct ThreadState {
  random_data data{};
  alignas(std::int32_t) char bytes[128] = {};
  bool ready = false;
};
thread_local ThreadState state;

random_data& thread_state() {
  if (!state.ready) {
    initstate_r(1, state.bytes, sizeof state.bytes, &state.data);  // rand()'s state before any srand()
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
  if (own_state || !next) {
    std::int32_t r = 0;
    random_r(&thread_state(), &r);
    return r;
  }
  return next();
}

extern "C" __attribute__((visibility("default"))) void srand(unsigned seed) noexcept {
  const SrandFn next = next_srand();
  if (own_state || !next) {
    srandom_r(seed, &thread_state());
    return;
  }
  next(seed);
}

namespace meshemd {

ScopedThreadRand::ScopedThreadRand() : previous_(own_state) { own_state = true; }
ScopedThreadRand::~ScopedThreadRand() { own_state = previous_; }

bool thread_rand_available() {
  // Whether the process's rand (what libmetis's calls bind to) is the one above.
  static const bool ours = detail::process_symbol<int (*)()>("rand") == &rand &&
                           detail::process_symbol<void (*)(unsigned)>("srand") == &srand;
  return ours;
}

}  // namespace meshemd
