// The paper's Table 1 on this machine: per-stage wall times (signal, EMD or FPMD,
// reconstruction, total) and peak RSS for one mesh, median of --repeat runs.
// Usage: meshemd_table1 MESH (emd|fpmd) [--t T] [--tau TAU] [--lambda L] [--mu MU] [--nu NU]
//        [--repeat 3] [--mode optimised|serial|naive] [--own-analysis] [--no-reduced]
//        [--policy owning|default|blas|openmp]
// Modes: optimised (the library's defaults under the policy of an executable that owns its
// process, with the process runtime: what the CLI runs), serial (envelopes one after the
// other, one shared analysis), naive (every envelope system analysed and factorised from
// scratch, one thread, BLAS, orderings and loops included, CHOLMOD's own supernodal
// amalgamation). The program meshemd_table1_library is the same without the process runtime
// and with the library's default ExecutionPolicy (mode "library": what a host that only links
// the library gets); --policy sets the ExecutionPolicy's two switches (configure_blas_threads,
// serial_solver_openmp: both, neither, or one) in either program. Also
// measures the floor: one analysis + factorisation + solve of the decomposition's first
// envelope system (the cost of a single direct solve of that matrix).
// Prints one JSON object. scripts/table1.sh runs every row in its own process, so that the
// peak RSS (getrusage) is the row's own.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "decompose/envelope.h"
#include "decompose/fpmd_envelope.h"
#include "meshemd/decompose/extrema.h"
#include "meshemd/denoise/denoise.h"
#include "meshemd/meshemd.h"
#ifdef MESHEMD_TABLE1_RUNTIME
#include "environment.h"
#include "linalg/constrained_quadratic_solver.h"
#include "meshemd/runtime/memory.h"
#include "meshemd/runtime/process_runtime.h"
#endif
#include <dlfcn.h>

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// One direct solve of the first envelope system of the decomposition (upper envelope of
// level 1), analysis included.
double floor_seconds(const meshemd::Mesh& mesh, const meshemd::SurfaceOperators& ops, const Eigen::VectorXd& s,
                     const std::string& method, const meshemd::FpmdOptions& fo, bool reduced) {
  using namespace meshemd;
  const int n = static_cast<int>(s.size());
  const double tol = 1e-9 * s.cwiseAbs().maxCoeff();
  std::vector<char> fixed(static_cast<size_t>(n), 0);
  if (method == "emd") {
    for (int v : find_extrema(ops.topology, s, tol).maxima) fixed[static_cast<size_t>(v)] = 1;
    const std::vector<double> fallback(static_cast<size_t>(ops.topology.num_components), s.maxCoeff());
    const double t0 = now();
    ThinPlateInterpolator tp(ops);
    tp.set_reduced_systems(reduced);
    const Eigen::VectorXd e = tp.interpolate(s, fixed, fallback);
    const double t = now() - t0;
    if (!e.allFinite()) throw SolverError("non-finite floor solve");
    return t;
  }
  const std::vector<int> feat = detect_features(mesh, ops.topology);
  std::vector<char> is_feature(static_cast<size_t>(n), 0);
  for (int v : feat) is_feature[static_cast<size_t>(v)] = 1;
  for (int v : kring_extrema(ops.topology, s, 1, fo.t, tol).maxima)
    if (!is_feature[static_cast<size_t>(v)]) fixed[static_cast<size_t>(v)] = 1;
  const auto [A, b] = fpmd_envelope_system(ops, s, is_feature, fo);
  std::vector<double> fallback(static_cast<size_t>(ops.topology.num_components), s.maxCoeff());
  Eigen::VectorXd values = s;
  pin_free_components(ops.topology, fixed, values, fallback, &is_feature);
  const double t0 = now();
  ConstrainedQuadraticSolver solver(A, &ops.topology);
  solver.set_reduced_systems(reduced);
  const Eigen::VectorXd e = solver.solve(b, fixed, values);
  const double t = now() - t0;
  if (!e.allFinite()) throw SolverError("non-finite floor solve");
  return t;
}

}  // namespace

// The two switches of ExecutionPolicy by name; false (with a message) for an unknown one.
bool apply_policy(const std::string& name, meshemd::ExecutionPolicy& p) {
  if (name != "owning" && name != "default" && name != "blas" && name != "openmp") {
    std::fprintf(stderr, "meshemd_table1: --policy takes owning, default, blas or openmp, not %s\n", name.c_str());
    return false;
  }
  p.configure_blas_threads = name == "owning" || name == "blas";
  p.serial_solver_openmp = name == "owning" || name == "openmp";
  return true;
}

int main(int argc, char** argv) {
  using namespace meshemd;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MESH emd|fpmd [options]\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1], method = argv[2];
  FpmdOptions fo;
  fo.tau = 0.3;
  EmdOptions eo;
  ReconstructionOptions ro;
  int repeat = 3;
#ifdef MESHEMD_TABLE1_RUNTIME
  std::string mode = "optimised";
#else
  std::string mode = "library";
#endif
  bool share_analysis = true, reduced = true;
  // --policy owning|default|blas|openmp: the ExecutionPolicy's two switches (both, neither, one);
  // default: owning with the process runtime, default without.
  std::string policy_name;
  for (int a = 3; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--own-analysis") {  // the reconstruction analyses M itself (for A/B runs)
      share_analysis = false;
      continue;
    }
    if (s == "--no-reduced") {  // every envelope on the full fixed pattern (for A/B runs)
      reduced = false;
      continue;
    }
    if (a + 1 >= argc) break;
    if (s == "--mode") {
      mode = argv[++a];
      continue;
    }
    if (s == "--policy") {
      policy_name = argv[++a];
      continue;
    }
    const double v = std::atof(argv[a + 1]);
    if (s == "--t")
      fo.t = v;
    else if (s == "--tau")
      fo.tau = v;
    else if (s == "--lambda")
      fo.lambda = v;
    else if (s == "--mu")
      ro.mu = v;
    else if (s == "--nu")
      ro.nu = v;
    else if (s == "--repeat")
      repeat = static_cast<int>(v);
    ++a;
  }
#ifdef MESHEMD_TABLE1_RUNTIME
  if (mode != "optimised" && mode != "serial" && mode != "naive") {
    std::fprintf(stderr, "meshemd_table1: unknown mode %s\n", mode.c_str());
    return 2;
  }
  cli::ProcessSetup setup;
  try {
    setup = cli::setup_from_environment();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshemd_table1: error: %s\n", e.what());
    return 2;
  }
  setup.policy.parallel_envelopes = mode == "optimised";
  setup.policy.reuse_analysis = mode != "naive";
  setup.policy.reduced_systems = reduced;
  if (mode == "naive") {
    // Orderings, loops and the BLAS on one thread; CHOLMOD's own supernodal amalgamation
    // (cholesky.h): the library's wider one up to 200k rows pays for two factorisations at once
    // on one heap, and made this pipeline, whose factors are faulted in afresh each time, 25-50 %
    // slower at 30k vertices. The allocator of the C library's default.
    setup.policy.threads = 1;
    setup.policy.wide_supernodes = false;
    setup.runtime.huge_pages = setup.runtime.retain_freed_memory = false;
    if (const auto set = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
  }
  const runtime::ProcessRuntimeStatus status = runtime::install(setup.runtime);
  const std::size_t huge_heap = status.huge_page_bytes;
  const bool retained = status.retained_heap;
  if (!policy_name.empty() && !apply_policy(policy_name, setup.policy)) return 2;
  const ScopedExecutionPolicy policy(setup.policy);
#else
  if (mode != "library") {
    std::fprintf(stderr, "meshemd_table1_library: only mode library\n");
    return 2;
  }
  const std::size_t huge_heap = 0;
  const bool retained = false;
  ExecutionPolicy library_policy;
  library_policy.reduced_systems = reduced;
  if (!policy_name.empty() && !apply_policy(policy_name, library_policy)) return 2;
  const ScopedExecutionPolicy policy(library_policy);
#endif
  try {
    const Mesh mesh = read_mesh(path).mesh;
    std::vector<double> t_ops, t_sig, t_dec, t_rec, t_total, t_floor;
    int levels = 0;
    for (int r = 0; r < repeat; ++r) {
      const double t0 = now();
      const SurfaceOperators ops = build_surface_operators(mesh);
      const double t1 = now();
      const Eigen::VectorXd s = mean_curvature_signal(ops, mesh.V);
      const double t2 = now();
      Decomposition d;
      DecompositionContext context;
      if (method == "emd") {
        d = emd(ops, s, eo, {}, &context);
      } else {
        const std::vector<int> feat = detect_features(mesh, ops.topology);
        d = fpmd(ops, s, feat, fo, {}, &context);
      }
      const double t3 = now();
      const SurfaceReconstructor rec(mesh, ops, ro, share_analysis ? &context : nullptr);
      const Eigen::MatrixXd V = rec.reconstruct(d.residue, ReconstructionTarget::Delta);
      const double t4 = now();
      levels = static_cast<int>(d.imfs.size());
      t_ops.push_back(t1 - t0);
      t_sig.push_back(t2 - t1);
      t_dec.push_back(t3 - t2);
      t_rec.push_back(t4 - t3);
      t_total.push_back(t4 - t0);
      if (!V.allFinite()) throw SolverError("non-finite reconstruction");
      t_floor.push_back(floor_seconds(mesh, ops, s, method, fo, reduced));
    }
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf(
        "{\"mesh\": \"%s\", \"vertices\": %d, \"method\": \"%s\", \"mode\": \"%s\", \"levels\": %d, "
        "\"repeat\": %d, \"operators_s\": %.4f, \"signal_s\": %.4f, \"decomposition_s\": %.4f, "
        "\"reconstruction_s\": %.4f, \"total_s\": %.4f, \"floor_s\": %.4f, \"peak_rss_mb\": %.1f, "
        "\"retained_memory\": %s, \"huge_page_heap_mb\": %.0f}\n",
        path.c_str(), mesh.num_vertices(), method.c_str(), mode.c_str(), levels, repeat, median(t_ops), median(t_sig),
        median(t_dec), median(t_rec), median(t_total), median(t_floor), static_cast<double>(ru.ru_maxrss) / 1024.0,
        retained ? "true" : "false", static_cast<double>(huge_heap) / (1 << 20));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshemd_table1: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
