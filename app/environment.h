#pragma once
// The executables' only reader of the environment: MESHEMD_THREADS, MESHEMD_ORDERING,
// MESHEMD_AMALGAMATION and MESHEMD_HUGE_PAGES mapped onto the execution policy and the process
// runtime's options (README.md, "Environment").
#include "meshemd/execution_policy.h"
#include "meshemd/runtime/process_runtime.h"

namespace meshemd::cli {

struct ProcessSetup {
  ExecutionPolicy policy = ExecutionPolicy::owning_process();
  runtime::ProcessRuntimeOptions runtime;
};

// The setup of an executable that owns its process, with the environment's overrides.
// \throw InvalidInput naming the variable for a value it does not take.
ProcessSetup setup_from_environment();

}  // namespace meshemd::cli
