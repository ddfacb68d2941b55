// Example 3: the paper's comparisons between EMD of the signal (ours) and EMD of the
// coordinates (Wang et al. 2012), measured on CGAL meshes; prints the Markdown tables of
// docs/emd.md. Usage: meshemd_example_emd_report OPEN_MESH... -- CLOSED_MESH...
//  (a) Fig. 7: boundary error of the meshes of residues 1-3 on open meshes (relative to the
//      bounding-box diagonal, mean and max over boundary vertices), coordinate EMD vs ours
//      with ν = μ ("without ν") vs ours with ν = 1.
//  (b) Fig. 8: pose dependence: filter a rotated mesh, compare with the rotated result.
//  (c) Scale of each IMF: mean edge-path distance from each extremum to its nearest
//      neighbouring extremum, in mean edge lengths, for both methods.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>

#include "meshemd/meshemd.h"

using namespace meshemd;

namespace {

std::string base(const std::string& p) { return p.substr(p.find_last_of('/') + 1); }

// (c): mean distance from each extremum to its nearest neighbouring extremum. Plateau
// vertices (every neighbour equal within 1e-9 max|f|, e.g. the flat faces of CAD models where
// an IMF is 0) are not counted as extrema here.
double extremum_spacing(const Mesh& m, const MeshTopology& t, const Eigen::VectorXd& f) {
  const Extrema e = find_strict_extrema(t, f, 1e-9 * f.cwiseAbs().maxCoeff());
  std::vector<int> src = e.maxima;
  src.insert(src.end(), e.minima.begin(), e.minima.end());
  std::sort(src.begin(), src.end());
  src.erase(std::unique(src.begin(), src.end()), src.end());
  if (src.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd dist;
  std::vector<int> owner;
  edge_voronoi(m, t, src, dist, owner);
  std::map<int, double> nearest;
  for (int u = 0; u < t.num_vertices; ++u)
    for (int w : t.neighbors(u)) {
      const int a = owner[static_cast<size_t>(u)], b = owner[static_cast<size_t>(w)];
      if (a < 0 || b < 0 || a == b) continue;
      const double d = dist[u] + (m.V.row(u) - m.V.row(w)).norm() + dist[w];
      for (int s : {a, b}) {
        auto it = nearest.find(s);
        if (it == nearest.end() || d < it->second) nearest[s] = d;
      }
    }
  double sum = 0;
  for (const auto& [s, d] : nearest) sum += d;
  return nearest.empty() ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(nearest.size());
}

Eigen::Matrix3d rotation(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q.toRotationMatrix();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> open, closed;
  bool second = false;
  for (int a = 1; a < argc; ++a) {
    if (std::string(argv[a]) == "--")
      second = true;
    else
      (second ? closed : open).push_back(argv[a]);
  }
  std::printf("### (a) Boundary error of the residue meshes (Fig. 7), per boundary vertex / bbox diagonal\n\n");
  std::printf(
      "| mesh | #V | #B | residue | coordinate EMD mean | max | ours ν = μ mean | max | ours ν = 1 mean | max |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& p : open) {
    const Mesh m = read_mesh(p).mesh;
    const SurfaceOperators ops = build_surface_operators(m);
    const double diag = bounding_box_diagonal(m.V);
    const Decomposition d = emd(ops, mean_curvature_signal(ops, m.V));
    const CoordinateDecomposition c = emd_coordinates(ops, m.V);
    ReconstructionOptions nu_mu;
    nu_mu.nu = nu_mu.mu;
    const SurfaceReconstructor rec_mu(m, ops, nu_mu), rec_nu(m, ops);
    for (int k = 1; k <= 3; ++k) {
      Eigen::VectorXd r = d.input;
      for (int i = 0; i < std::min<int>(k, static_cast<int>(d.imfs.size())); ++i) r -= d.imfs[static_cast<size_t>(i)];
      const DisplacementStats sc = displacement_stats(m.V, coordinate_residue(c, k), ops.boundary_vertices);
      const DisplacementStats s1 =
          displacement_stats(m.V, rec_mu.reconstruct(r, ReconstructionTarget::Delta), ops.boundary_vertices);
      const DisplacementStats s2 =
          displacement_stats(m.V, rec_nu.reconstruct(r, ReconstructionTarget::Delta), ops.boundary_vertices);
      std::printf("| %s | %d | %zu | r%d | %.2e | %.2e | %.2e | %.2e | %.2e | %.2e |\n", base(p).c_str(),
                  m.num_vertices(), ops.boundary_vertices.size(), k, sc.boundary_mean / diag, sc.boundary_max / diag,
                  s1.boundary_mean / diag, s1.boundary_max / diag, s2.boundary_mean / diag, s2.boundary_max / diag);
    }
  }
  std::printf("\n### (b) Pose dependence (Fig. 8): ‖F(R V + t) − (R F(V) + t)‖ / ‖V − mean(V)‖, gains (1, 2.5, 1)\n\n");
  std::printf("| mesh | ours (signal EMD) | coordinate EMD |\n|---|---|---|\n");
  std::vector<std::string> all = open;
  all.insert(all.end(), closed.begin(), closed.end());
  const std::vector<double> gains{1, 2.5, 1};
  for (const auto& p : all) {
    const Mesh m = read_mesh(p).mesh;
    Mesh moved = m;
    const Eigen::Matrix3d R = rotation(7);
    const Eigen::RowVector3d t(0.25, -0.5, 1.0);
    moved.V = (m.V * R.transpose()).rowwise() + t;
    auto ours = [&](const Mesh& x) {
      const SurfaceOperators ops = build_surface_operators(x);
      return SurfaceFilter(x, ops, emd(ops, mean_curvature_signal(ops, x.V))).apply(gains, ReconstructionTarget::Delta);
    };
    auto coords = [&](const Mesh& x) {
      const SurfaceOperators ops = build_surface_operators(x);
      return apply_gains(emd_coordinates(ops, x.V), gains);
    };
    const double scale = (m.V.rowwise() - m.V.colwise().mean()).norm();
    const Eigen::MatrixXd a = (ours(m) * R.transpose()).rowwise() + t;
    const Eigen::MatrixXd b = (coords(m) * R.transpose()).rowwise() + t;
    std::printf("| %s | %.2e | %.2e |\n", base(p).c_str(), (a - ours(moved)).norm() / scale,
                (b - coords(moved)).norm() / scale);
  }
  std::printf(
      "\n### (c) Scale of each IMF: mean distance to the nearest neighbouring extremum (mean edge lengths)\n\n");
  std::printf(
      "| mesh | ours IMF 1 | IMF 2 | IMF 3 | coordinates IMF 1 | IMF 2 | IMF 3 | coords IMF2/IMF3 extrema "
      "|\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& p : all) {
    const Mesh m = read_mesh(p).mesh;
    const SurfaceOperators ops = build_surface_operators(m);
    const double h = ops.mean_edge_length;
    const Decomposition d = emd(ops, mean_curvature_signal(ops, m.V));
    const CoordinateDecomposition c = emd_coordinates(ops, m.V);
    double ours[3] = {NAN, NAN, NAN}, co[3] = {NAN, NAN, NAN};
    int cext[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      if (k < static_cast<int>(d.imfs.size()))
        ours[k] = extremum_spacing(m, ops.topology, d.imfs[static_cast<size_t>(k)]) / h;
      if (k < c.levels()) {
        double s = 0;
        for (int a = 0; a < 3; ++a) {
          const Eigen::VectorXd& f = c.axis[static_cast<size_t>(a)].imfs[static_cast<size_t>(k)];
          s += extremum_spacing(m, ops.topology, f) / h / 3;
          const Extrema e = find_strict_extrema(ops.topology, f, 1e-9 * f.cwiseAbs().maxCoeff());
          cext[k] += static_cast<int>(e.maxima.size() + e.minima.size());
        }
        co[k] = s;
      }
    }
    auto cell = [](double v) { return std::isnan(v) ? std::string("–") : std::to_string(v).substr(0, 5); };
    std::printf("| %s | %s | %s | %s | %s | %s | %s | %d / %d |\n", base(p).c_str(), cell(ours[0]).c_str(),
                cell(ours[1]).c_str(), cell(ours[2]).c_str(), cell(co[0]).c_str(), cell(co[1]).c_str(),
                cell(co[2]).c_str(), cext[1], cext[2]);
    std::printf("|   IMFs extracted | %zu | | | x %zu, y %zu, z %zu | | | |\n", d.imfs.size(), c.axis[0].imfs.size(),
                c.axis[1].imfs.size(), c.axis[2].imfs.size());
  }
  return 0;
}
