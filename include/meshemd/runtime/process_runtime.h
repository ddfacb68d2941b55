#pragma once
/// \file process_runtime.h
/// The process runtime (CMake target meshemd::runtime): speed-ups that act on the whole
/// process, for executables that own theirs (the command-line tool and the benchmarks link it)
/// and for hosts that choose to. The library (meshemd::meshemd) does none of this by itself and
/// runs correct and deterministic without it.
///
/// Linking the runtime puts three definitions into the executable, which the dynamic linker
/// then prefers to the system's for the whole process:
/// - `rand` and `srand`: the C library's own generator and results, except on a thread inside
///   the library's ScopedThreadRand, where they use a state of that thread's own (glibc's
///   random_r on a 128-byte state, the generator rand() uses). METIS draws from rand(), so only
///   then can the library order the two halves of a nested dissection in two threads and still
///   get the same ordering every run. glibc only.
/// - `GOMP_parallel` (libgomp's entry for `#pragma omp parallel`): every region goes to libgomp,
///   except a team of one opened by a thread inside the library's CHOLMOD calls (with
///   ExecutionPolicy::serial_solver_openmp) that is not itself in a team: its body runs
///   directly, without libgomp's team start and end (a system call each on virtual machines;
///   CHOLMOD opens one per large supernode).
/// - `signal` and `__sysv_signal`: the C library's, except for the signals keep_signal_handlers() names, whose
///   handlers a shared library then cannot replace (GKlib, inside METIS, sets a SIGTERM handler
///   around each ordering that jumps to its own thread's stack: reached on another thread, it
///   crashed the process).
/// Caveats: a host that defines rand, srand, GOMP_parallel or signal itself cannot link the runtime; a
/// shared module that links it does not get these definitions used unless the executable
/// exports them (install() then reports them off and the library falls back).
///
/// install() also sets the C library's allocator for long runs on large meshes (retained heap,
/// huge pages; memory.h), if asked.
#include <cstddef>
#include <initializer_list>

namespace meshemd::runtime {

struct ProcessRuntimeOptions {
  /// retain_freed_memory(): freed blocks stay in one heap (glibc mallopt), all threads.
  bool retain_freed_memory = true;
  /// heap_on_huge_pages(): the heap's next half of the physical memory marked for transparent
  /// huge pages (implies retain_freed_memory).
  bool huge_pages = true;
  /// The library's background helper threads run at the lowest priority (Linux nice 19 for
  /// that thread), so that they take what the other threads leave of the cores.
  bool lower_background_priority = true;
};

struct ProcessRuntimeStatus {
  bool thread_local_rand = false;   ///< the process's rand/srand are the runtime's
  bool inline_openmp = false;       ///< the process's GOMP_parallel is the runtime's
  bool retained_heap = false;       ///< retain_freed_memory() took effect
  std::size_t huge_page_bytes = 0;  ///< bytes of heap marked for huge pages
};

/// Tells the library what the runtime provides, and applies the allocator settings. Call once,
/// first thing in main(), before any thread is started.
ProcessRuntimeStatus install(const ProcessRuntimeOptions& options = {});

/// The handlers installed now (with sigaction) for these signals stay: signal() calls for them
/// from anywhere in the process are answered with the current handler and change nothing.
void keep_signal_handlers(std::initializer_list<int> signals);

/// Number of OpenMP regions the calling thread has run inline (for tests and diagnostics).
long inline_openmp_regions_run();

}  // namespace meshemd::runtime
