#pragma once
// The main() of the Google Benchmark programs: as the CLI does, the process runtime and the
// policy of an executable that owns its process, then the benchmarks.
#include <benchmark/benchmark.h>

#include "environment.h"
#include "meshemd/runtime/process_runtime.h"

namespace meshemd::bench {

inline int run_benchmarks(int argc, char** argv) {
  const meshemd::cli::ProcessSetup setup = meshemd::cli::setup_from_environment();
  meshemd::runtime::install(setup.runtime);
  const meshemd::ScopedExecutionPolicy policy(setup.policy);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace meshemd::bench
