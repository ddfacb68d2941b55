#include "linalg/execution.h"

#include "linalg/blas_threads.h"
#include "linalg/symbols.h"
#include "util/parallel.h"

namespace meshemd::detail {

namespace {
const ExecutionPolicy kDefault{};
}  // namespace
thread_local const ExecutionPolicy* current_policy = nullptr;

const ExecutionPolicy& execution() { return current_policy ? *current_policy : kDefault; }

ExecutionScope::ExecutionScope(const ExecutionPolicy& policy, bool inherit) : previous_(current_policy) {
  if (current_policy && !inherit) return;
  policy_ = policy;
  current_policy = &policy_;
  installed_ = true;
}

ExecutionScope::~ExecutionScope() {
  if (installed_) current_policy = previous_;
}

}  // namespace meshemd::detail

namespace meshemd {
ScopedExecutionPolicy::ScopedExecutionPolicy(const ExecutionPolicy& policy)
    : previous_(detail::current_policy), policy_(policy) {
  detail::current_policy = &policy_;
}
ScopedExecutionPolicy::~ScopedExecutionPolicy() { detail::current_policy = previous_; }
}  // namespace meshemd

namespace meshemd::detail {

bool concurrent_blas() {
  if (default_threads() < 2) return false;
  return execution().configure_blas_threads || blas_threads() <= 1;
}

bool concurrent_factorizations() {
  if (!concurrent_blas()) return false;
  if (execution().serial_solver_openmp) return true;
  static const bool openmp = process_symbol<int (*)()>("omp_get_max_threads") != nullptr;
  return !openmp;
}

}  // namespace meshemd::detail
