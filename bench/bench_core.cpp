// Benchmarks of the core stages (signal, reconstruction precompute and solve) on generated and
// CGAL meshes. Run: build/bench/meshemd_bench_core --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>

#include "meshemd/meshemd.h"

namespace {

using namespace meshemd;

Mesh bench_mesh(int which) {
  // 0: icosphere 10k, 1: icosphere 41k, 2: icosphere 164k, 3: fandisk, 4: lion
  switch (which) {
    case 0: return icosphere(5);
    case 1: return icosphere(6);
    case 2: return icosphere(7);
    case 3: return read_mesh(std::string(MESHEMD_DATA_DIR) + "/fandisk.off").mesh;
    default: return read_mesh(std::string(MESHEMD_DATA_DIR) + "/lion.off").mesh;
  }
}

void BM_Operators(benchmark::State& state) {
  const Mesh m = bench_mesh(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(build_surface_operators(m));
  state.counters["vertices"] = m.num_vertices();
}

void BM_Signal(benchmark::State& state) {
  const Mesh m = bench_mesh(static_cast<int>(state.range(0)));
  const SurfaceOperators ops = build_surface_operators(m);
  for (auto _ : state) benchmark::DoNotOptimize(mean_curvature_signal(ops, m.V));
  state.counters["vertices"] = m.num_vertices();
}

void BM_ReconstructPrecompute(benchmark::State& state) {
  const Mesh m = bench_mesh(static_cast<int>(state.range(0)));
  const SurfaceOperators ops = build_surface_operators(m);
  for (auto _ : state) {
    SurfaceReconstructor rec(m, ops);
    benchmark::DoNotOptimize(rec.signal().data());
  }
  state.counters["vertices"] = m.num_vertices();
}

void BM_ReconstructSolve(benchmark::State& state) {
  const Mesh m = bench_mesh(static_cast<int>(state.range(0)));
  const SurfaceOperators ops = build_surface_operators(m);
  const SurfaceReconstructor rec(m, ops);
  const Eigen::VectorXd s = 1.5 * rec.signal();
  for (auto _ : state) benchmark::DoNotOptimize(rec.reconstruct(s, ReconstructionTarget::Delta));
  state.counters["vertices"] = m.num_vertices();
}

}  // namespace

BENCHMARK(BM_Operators)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Signal)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReconstructPrecompute)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReconstructSolve)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
