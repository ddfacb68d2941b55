// The paper's Table 1 on this machine: per-stage wall times (signal, EMD or FPMD,
// reconstruction, total) and peak RSS for one mesh, median of --repeat runs.
// Usage: meshemd_table1 MESH (emd|fpmd) [--t T] [--tau TAU] [--lambda L] [--mu MU] [--nu NU]
//        [--repeat 3] [--parallel]
// Prints one JSON object. scripts/table1.sh runs every row in its own process, so that the
// peak RSS (getrusage) is the row's own.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "meshemd/denoise/denoise.h"
#include "meshemd/meshemd.h"

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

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
  for (int a = 3; a + 1 < argc || (a < argc && std::string(argv[a]) == "--parallel"); ++a) {
    const std::string s = argv[a];
    if (s == "--parallel") {
      eo.parallel_envelopes = fo.parallel_envelopes = true;
      continue;
    }
    const double v = std::atof(argv[a + 1]);
    if (s == "--t") fo.t = v;
    else if (s == "--tau") fo.tau = v;
    else if (s == "--lambda") fo.lambda = v;
    else if (s == "--mu") ro.mu = v;
    else if (s == "--nu") ro.nu = v;
    else if (s == "--repeat") repeat = static_cast<int>(v);
    ++a;
  }
  try {
    const Mesh mesh = read_mesh(path).mesh;
    std::vector<double> t_ops, t_sig, t_dec, t_rec, t_total;
    int levels = 0;
    for (int r = 0; r < repeat; ++r) {
      const double t0 = now();
      const SurfaceOperators ops = build_surface_operators(mesh);
      const double t1 = now();
      const Eigen::VectorXd s = mean_curvature_signal(ops, mesh.V);
      const double t2 = now();
      Decomposition d;
      if (method == "emd") {
        d = emd(ops, s, eo);
      } else {
        const std::vector<int> feat = detect_features(mesh, ops.topology);
        d = fpmd(ops, s, feat, fo);
      }
      const double t3 = now();
      const SurfaceReconstructor rec(mesh, ops, ro);
      const Eigen::MatrixXd V = rec.reconstruct(d.residue, ReconstructionTarget::Delta);
      const double t4 = now();
      levels = static_cast<int>(d.imfs.size());
      t_ops.push_back(t1 - t0);
      t_sig.push_back(t2 - t1);
      t_dec.push_back(t3 - t2);
      t_rec.push_back(t4 - t3);
      t_total.push_back(t4 - t0);
      if (!V.allFinite()) throw SolverError("non-finite reconstruction");
    }
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("{\"mesh\": \"%s\", \"vertices\": %d, \"method\": \"%s\", \"levels\": %d, \"repeat\": %d, "
                "\"operators_s\": %.4f, \"signal_s\": %.4f, \"decomposition_s\": %.4f, \"reconstruction_s\": %.4f, "
                "\"total_s\": %.4f, \"peak_rss_mb\": %.1f}\n",
                path.c_str(), mesh.num_vertices(), method.c_str(), levels, repeat, median(t_ops), median(t_sig),
                median(t_dec), median(t_rec), median(t_total), static_cast<double>(ru.ru_maxrss) / 1024.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshemd_table1: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
