// Benchmarks of the core stages (signal, reconstruction precompute and solve, EMD, CHOLMOD
// orderings) on generated and CGAL meshes. Run: build/bench/meshemd_bench_core --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "bench_main.h"
#include "decompose/fpmd_envelope.h"
#include "environment.h"
#include "linalg/constrained_quadratic_solver.h"
#include "linalg/sparse_cholesky.h"
#include "meshemd/meshemd.h"
#include "meshemd/runtime/process_runtime.h"

namespace {

using namespace meshemd;

Mesh bench_mesh(int which) {
  // 0: icosphere 10k, 1: icosphere 41k, 2: icosphere 164k, 3: fandisk, 4: lion
  switch (which) {
    case 0:
      return icosphere(5);
    case 1:
      return icosphere(6);
    case 2:
      return icosphere(7);
    case 3:
      return read_mesh(std::string(MESHEMD_DATA_DIR) + "/fandisk.off").mesh;
    default:
      return read_mesh(std::string(MESHEMD_DATA_DIR) + "/lion.off").mesh;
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

// Symbolic analysis + numeric factorisation of L^T L + mu^2 I (2-ring pattern) by ordering:
// arg 0 = CHOLMOD default, 1 = AMD, 2 = METIS. Counters: analysis and refactorisation seconds.
void BM_FactorizeOrdering(benchmark::State& state) {
  const Mesh m = bench_mesh(static_cast<int>(state.range(0)));
  const SurfaceOperators ops = build_surface_operators(m);
  Eigen::SparseMatrix<double> I(m.num_vertices(), m.num_vertices());
  I.setIdentity();
  const Eigen::SparseMatrix<double> A = Eigen::SparseMatrix<double>(ops.L.transpose()) * ops.L + 0.01 * I;
  const Ordering ord = state.range(1) == 1 ? Ordering::Amd : state.range(1) == 2 ? Ordering::Metis : Ordering::Default;
  double analyze = 0, refactor = 0;
  for (auto _ : state) {
    SparseCholesky s(ord);
    auto t0 = std::chrono::steady_clock::now();
    s.analyze(A);
    auto t1 = std::chrono::steady_clock::now();
    s.factorize(A);
    auto t2 = std::chrono::steady_clock::now();
    s.factorize(A);
    auto t3 = std::chrono::steady_clock::now();
    analyze = std::chrono::duration<double>(t1 - t0).count();
    refactor = std::chrono::duration<double>(t3 - t2).count();
    (void)t2;
  }
  state.counters["analyze_s"] = analyze;
  state.counters["refactorize_s"] = refactor;
  state.counters["vertices"] = m.num_vertices();
}

// EMD of the signal (3 IMFs, default options).
void BM_Emd(benchmark::State& state) {
  const Mesh m = bench_mesh(static_cast<int>(state.range(0)));
  const SurfaceOperators ops = build_surface_operators(m);
  const Eigen::VectorXd s = mean_curvature_signal(ops, m.V);
  for (auto _ : state) benchmark::DoNotOptimize(emd(ops, s).residue.data());
  state.counters["vertices"] = m.num_vertices();
}

// The interactive case: a further filter on an already decomposed mesh (the decomposition and
// the reconstruction's factorisation are set up once, outside the timing; the first filter is
// run before timing too). arg 0: armadillo Loop x1 (104,002 vertices, closed), 1:
// mannequin-devil Loop x1 (51,841, open: Woodbury path), 2: bunny00 Loop x1 (150,818,
// closed); arg 1: the reconstruction's analysis, 0 = the decomposition's copied from its
// DecompositionContext (as `meshemd filter` does), 1 = its own with AMD (the reconstructor's
// default), 2 = its own with METIS; arg 2: k of the solve tolerance 10^-k (11, the default;
// 13: one refinement solve more).
void BM_SecondFilter(benchmark::State& state) {
  static std::map<int64_t, Decomposition> decompositions;
  static std::map<int64_t, DecompositionContext> contexts;
  static std::map<int64_t, std::unique_ptr<SurfaceFilter>> cache;
  auto& filter = cache[state.range(0) * 1000 + state.range(1) * 100 + state.range(2)];
  if (!filter) {
    const std::string name = state.range(0) == 0   ? "/armadillo.off"
                             : state.range(0) == 1 ? "/mannequin-devil.off"
                                                   : "/bunny00.off";
    const Mesh m = loop_subdivide(read_mesh(std::string(MESHEMD_DATA_DIR) + name).mesh, 1);
    const SurfaceOperators ops = build_surface_operators(m);
    const Eigen::VectorXd s = mean_curvature_signal(ops, m.V);
    auto& d = decompositions[state.range(0)];
    DecompositionContext& context = contexts[state.range(0)];
    if (d.imfs.empty()) d = emd(ops, s, {}, {}, &context);
    // Ordering of M: 0 the decomposition's analysis copied (what `meshemd filter` does), 1 AMD,
    // 2 METIS (ReconstructionOptions::ordering).
    ReconstructionOptions ro;
    ro.ordering = state.range(1) == 2 ? Ordering::Metis : Ordering::Amd;
    ro.cg_tolerance = std::pow(10.0, -static_cast<double>(state.range(2)));
    filter = std::make_unique<SurfaceFilter>(m, ops, d, ro, state.range(1) == 0 ? &context : nullptr);
    benchmark::DoNotOptimize(filter->apply({0, 1, 1}, ReconstructionTarget::Delta).data());
  }
  double gain = 0;
  for (auto _ : state) {
    gain = gain > 2 ? 0 : gain + 0.5;  // a different filter each time
    benchmark::DoNotOptimize(filter->apply({gain, 1, 1}, ReconstructionTarget::Delta).data());
  }
  state.counters["vertices"] = static_cast<double>(filter->decomposition().residue.size());
  state.counters["cg_iterations"] = filter->reconstructor().last_stats().cg_iterations;
}

// Armadillo Loop x2 (416,002 vertices), its signal and its detected features, built once.
struct Armadillo416 {
  Mesh m;
  SurfaceOperators ops;
  Eigen::VectorXd s;
  std::vector<char> is_feature;
  FpmdOptions o;
};
const Armadillo416& armadillo416() {
  static const Armadillo416 a = [] {
    Armadillo416 x;
    x.m = loop_subdivide(read_mesh(std::string(MESHEMD_DATA_DIR) + "/armadillo.off").mesh, 2);
    x.ops = build_surface_operators(x.m);
    x.s = mean_curvature_signal(x.ops, x.m.V);
    x.is_feature.assign(static_cast<size_t>(x.m.num_vertices()), 0);
    for (int v : detect_features(x.m, x.ops.topology)) x.is_feature[static_cast<size_t>(v)] = 1;
    x.o.t = 0.6;  // Table 1's armadillo row
    x.o.tau = 0.6;
    return x;
  }();
  return a;
}

// One FPMD level's envelope system A = L_w^T L_w + λ² D_G (edge-aware weights, Eq. 13-15)
// on armadillo-416k, built from the signal.
void BM_FpmdLevelSystem(benchmark::State& state) {
  const Armadillo416& a = armadillo416();
  for (auto _ : state) benchmark::DoNotOptimize(fpmd_envelope_system(a.ops, a.s, a.is_feature, a.o).A.nonZeros());
  state.counters["vertices"] = a.m.num_vertices();
}

// One FPMD level's pair of envelopes on armadillo-416k (level 1: the 1-ring extrema of the
// signal, features free): constraints eliminated, two numeric factorisations (in two threads
// with range(0) = 1, one after the other with 0) and solves; range(1) = 1: on the free
// vertices' systems alone (the library's default here: 27 % of the vertices fixed), 0: on the
// full fixed pattern. The symbolic analysis is done once, outside the timing, as in fpmd().
void BM_FpmdEnvelopePair(benchmark::State& state) {
  const Armadillo416& a = armadillo416();
  const auto [A, b] = fpmd_envelope_system(a.ops, a.s, a.is_feature, a.o);
  const int n = a.m.num_vertices();
  Extrema e = kring_extrema(a.ops.topology, a.s, 1, a.o.t, 0.0);
  std::vector<char> cmax(static_cast<size_t>(n), 0), cmin(static_cast<size_t>(n), 0);
  for (int v : e.maxima) cmax[static_cast<size_t>(v)] = a.is_feature[static_cast<size_t>(v)] ? 0 : 1;
  for (int v : e.minima) cmin[static_cast<size_t>(v)] = a.is_feature[static_cast<size_t>(v)] ? 0 : 1;
  ConstrainedQuadraticSolver solver(A, &a.ops.topology);
  solver.set_reduced_systems(state.range(1) != 0);
  for (auto _ : state) {
    const auto [U, D] = solver.solve_pair(b, cmax, a.s, cmin, a.s, state.range(0) != 0);
    benchmark::DoNotOptimize(U.data());
    benchmark::DoNotOptimize(D.data());
  }
  state.counters["vertices"] = n;
}

// Feature detection (bilateral normal filtering, 10 passes, then voting; paper §6.3) on
// armadillo-416k.
void BM_DetectFeatures(benchmark::State& state) {
  const Armadillo416& a = armadillo416();
  for (auto _ : state) benchmark::DoNotOptimize(detect_features(a.m, a.ops.topology).size());
  state.counters["vertices"] = a.m.num_vertices();
}

}  // namespace

BENCHMARK(BM_FpmdLevelSystem)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FpmdEnvelopePair)->ArgsProduct({{1, 0}, {1, 0}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DetectFeatures)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SecondFilter)->ArgsProduct({{0, 1, 2}, {0, 1, 2}, {11, 13}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FactorizeOrdering)->ArgsProduct({{2}, {0, 1, 2}})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Emd)->Arg(3)->Arg(4)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Operators)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Signal)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReconstructPrecompute)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReconstructSolve)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
int main(int argc, char** argv) { return meshemd::bench::run_benchmarks(argc, argv); }
