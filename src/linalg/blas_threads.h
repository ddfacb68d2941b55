#pragma once
// The BLAS's and CHOLMOD's OpenMP threads around the solver's calls, as the execution policy
// allows (meshemd/execution_policy.h). Reading a setting is always allowed; changing one only
// where the policy says so.
namespace meshemd {

// Current number of BLAS threads, or 0 if the BLAS offers no way to tell (not OpenBLAS). The
// BLAS is whatever libblas.so.3 the system selected, so OpenBLAS's control functions are
// looked up at run time.
int blas_threads();

// With ExecutionPolicy::configure_blas_threads: sets the number of BLAS threads (a
// process-wide setting) and the calling thread's OpenMP thread count for its lifetime, and
// restores both afterwards. Otherwise, or with `threads` <= 0, or for a BLAS other than
// OpenBLAS, nothing.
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

// With ExecutionPolicy::serial_solver_openmp: the OpenMP parallel regions opened by the calling
// thread run as teams of one for its lifetime (the thread's max-active-levels 0), and the
// process runtime, where installed, runs them inline (runtime/inline_openmp.cpp). SparseCholesky
// wraps CHOLMOD's calls in it. Otherwise nothing.
class ScopedNoOpenMP {
 public:
  ScopedNoOpenMP();
  ~ScopedNoOpenMP();
  ScopedNoOpenMP(const ScopedNoOpenMP&) = delete;
  ScopedNoOpenMP& operator=(const ScopedNoOpenMP&) = delete;

 private:
  int previous_ = -1;
  bool inline_previous_ = false;
  bool active_ = false;
};

namespace detail {
// Whether two threads may each make BLAS calls at once: two or more threads allowed, and the
// BLAS set to one thread each (the policy lets the library do it, or the BLAS runs on one
// thread already); else they would oversubscribe the cores.
bool concurrent_blas();
// Whether two CHOLMOD factorisations may run at once: concurrent_blas(), and CHOLMOD's OpenMP
// regions kept to teams of one (the policy lets the library do it, or there is no OpenMP
// runtime in the process).
bool concurrent_factorizations();

}  // namespace detail

}  // namespace meshemd
