#pragma once
/// \file blas_threads.h
/// The number of threads of the BLAS that CHOLMOD's supernodal factorisation calls.
///
/// Two envelope factorisations run at once on two cores only pay if each one's BLAS stays on
/// its own core: with OpenBLAS's default (one thread per core) the two oversubscribe the
/// machine (measured: EMD of lion-30k 7.36 s in parallel vs 3.74 s serially), with one BLAS
/// thread each they win (2.85 s). The BLAS is whatever libblas.so.3 the system selected, so
/// OpenBLAS's control functions are looked up at run time; with another BLAS this does nothing.
namespace meshemd {

/// Current number of BLAS threads, or 0 if the BLAS offers no way to tell (not OpenBLAS).
int blas_threads();

/// Sets the number of BLAS threads for its lifetime (process-wide: the setting is global), and
/// restores the previous number afterwards; the same for the OpenMP threads of the calling
/// thread (CHOLMOD's own parallel loops), which is a per-thread setting: a worker thread that
/// factorises makes its own instance. Does nothing for a BLAS other than OpenBLAS, or without
/// OpenMP in the process. `threads` <= 0 leaves both settings as they are.
class ScopedBlasThreads {
 public:
  explicit ScopedBlasThreads(int threads);
  ~ScopedBlasThreads();
  ScopedBlasThreads(const ScopedBlasThreads&) = delete;
  ScopedBlasThreads& operator=(const ScopedBlasThreads&) = delete;

 private:
  int previous_ = 0;
  int omp_previous_ = 0;
};

/// Makes the OpenMP parallel regions opened by the calling thread run on that thread alone
/// (max-active-levels 0) for its lifetime. CholeskySolver wraps CHOLMOD's calls in it: Debian's
/// CHOLMOD opens OpenMP regions in its supernodal factorisation, and on this 2-core machine
/// they cost more than they give (EMD of lion-30k, serial envelopes: 2.91 s with them, 1.83 s
/// with OMP_THREAD_LIMIT=1; BENCHMARKS.md). The BLAS's own threads are not affected. Where
/// libgomp is the OpenMP runtime, a region opened inside the guard by a thread that is not in
/// a team of its own runs its body directly on the thread (the library's GOMP_parallel,
/// solver/inline_openmp.cpp): a team of one without libgomp's per-region system call.
class ScopedNoOpenMP {
 public:
  ScopedNoOpenMP();
  ~ScopedNoOpenMP();
  ScopedNoOpenMP(const ScopedNoOpenMP&) = delete;
  ScopedNoOpenMP& operator=(const ScopedNoOpenMP&) = delete;

 private:
  int previous_ = -1;
  bool inline_previous_ = false;
};

/// Number of OpenMP regions the calling thread has run inline inside a ScopedNoOpenMP (0 where
/// the runtime is not libgomp or nothing opened one): for tests and diagnostics.
long inline_openmp_regions_run();

}  // namespace meshemd
