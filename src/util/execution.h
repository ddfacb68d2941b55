#pragma once
// The execution policy in force on the calling thread (meshemd/execution_policy.h). A public entry point (emd, fpmd,
// denoise, the reconstructor) installs its options' policy for the duration of the call unless an enclosing call
// already installed one (the outermost call's policy governs); the library's own worker threads take their parent's.
#include <string>

#include "meshemd/execution_policy.h"

namespace meshemd::detail {

// The calling thread's policy: the installed one, else the default ExecutionPolicy.
const ExecutionPolicy& execution();

// Notes a numerical fallback in the policy's Diagnostics, if it has one.
void warn(const std::string& message);

// Installs `policy` on the calling thread for its lifetime, unless one is installed already
// (then nothing changes), or always with `inherit` (a worker thread taking its parent's).
class ExecutionScope {
 public:
  explicit ExecutionScope(const ExecutionPolicy& policy, bool inherit = false);
  ~ExecutionScope();
  ExecutionScope(const ExecutionScope&) = delete;
  ExecutionScope& operator=(const ExecutionScope&) = delete;

 private:
  const ExecutionPolicy* previous_;
  bool installed_ = false;
  ExecutionPolicy policy_;
};

}  // namespace meshemd::detail
