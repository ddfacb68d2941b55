// The unit tests run as the command-line tool does: the process runtime installed and the
// policy of an executable that owns its process in force on the test thread. The library
// alone, as a host process sees it, is tested by tests/host/.
#include <gtest/gtest.h>

#include "meshemd/execution_policy.h"
#include "meshemd/runtime/process_runtime.h"

int main(int argc, char** argv) {
  meshemd::runtime::ProcessRuntimeOptions options;
  options.huge_pages = options.retain_freed_memory = false;  // test_memory.cpp sets them itself
  meshemd::runtime::install(options);
  const meshemd::ScopedExecutionPolicy policy(meshemd::ExecutionPolicy::owning_process());
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
