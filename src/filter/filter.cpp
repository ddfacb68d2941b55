#include "meshemd/filter/filter.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "meshemd/errors.h"
#include "meshemd/operators/edge_distance.h"

namespace meshemd {

std::vector<std::string> preset_names() { return {"low-pass", "high-enhancement", "band-stop", "band-enhancement"}; }

std::vector<double> preset_gains(const std::string& name, int K) {
  if (K < 1 || K > EmdOptions::kMaxLevels)
    throw InvalidInput("preset: levels must be from 1 to " + std::to_string(EmdOptions::kMaxLevels) + ", not " +
                       std::to_string(K));
  std::vector<double> g(static_cast<size_t>(K));
  const double mid = 0.5 * (K + 1);  // middle IMF index (1-based)
  for (int i = 1; i <= K; ++i) {
    const double u = K > 1 ? (i - 1.0) / (K - 1.0) : 1.0;                  // 0 .. 1
    const double tri = K > 1 ? 1.0 - std::abs(i - mid) / (mid - 1.0) : 1;  // 0 at ends, 1 middle
    double v;
    if (name == "low-pass")
      v = u;
    else if (name == "high-enhancement")
      v = 1.0 + 1.5 * (1.0 - u);
    else if (name == "band-stop")
      v = 1.0 - tri;
    else if (name == "band-enhancement")
      v = 1.0 + 1.5 * tri;
    else
      throw InvalidInput("unknown filter preset '" + name +
                         "' (use low-pass, high-enhancement, band-stop or band-enhancement)");
    g[static_cast<size_t>(i - 1)] = v;
  }
  return g;
}

std::vector<double> parse_gains(const std::string& text) {
  std::vector<double> g;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(v))
      throw InvalidInput("bad gain '" + item + "' in '" + text + "' (expected numbers like 1,2.5,1)");
    g.push_back(v);
  }
  if (g.empty()) throw InvalidInput("no gains given");
  if (text.find_last_not_of(" \t") != std::string::npos && text[text.find_last_not_of(" \t")] == ',')
    throw InvalidInput("bad gains '" + text + "': a comma ends the list (expected numbers like 1,2.5,1)");
  return g;
}

Eigen::VectorXd apply_gains(const Decomposition& d, const std::vector<double>& gains) {
  Eigen::VectorXd s = d.residue;
  for (size_t i = 0; i < d.imfs.size(); ++i) s += (i < gains.size() ? gains[i] : 1.0) * d.imfs[i];
  return s;
}

Eigen::VectorXd apply_local_gains(const Decomposition& d, const Eigen::MatrixXd& G) {
  if (G.rows() != d.residue.size()) throw InvalidInput("per-vertex gains need one row per vertex");
  Eigen::VectorXd s = d.residue;
  for (size_t i = 0; i < d.imfs.size(); ++i) {
    if (static_cast<Eigen::Index>(i) < G.cols())
      s += G.col(static_cast<Eigen::Index>(i)).cwiseProduct(d.imfs[i]);
    else
      s += d.imfs[i];
  }
  return s;
}

Eigen::MatrixXd blend_gains(const Eigen::VectorXd& w, const std::vector<double>& in, const std::vector<double>& out) {
  const size_t K = std::max(in.size(), out.size());
  Eigen::MatrixXd G(w.size(), static_cast<Eigen::Index>(K));
  for (size_t k = 0; k < K; ++k) {
    const double a = k < in.size() ? in[k] : 1.0, b = k < out.size() ? out[k] : 1.0;
    G.col(static_cast<Eigen::Index>(k)) = (w.array() * a + (1.0 - w.array()) * b).matrix();
  }
  return G;
}

namespace {
double smoothstep_falloff(double d, double width) {
  if (d <= 0) return 1.0;
  if (!(width > 0) || d >= width) return 0.0;
  const double x = 1.0 - d / width;
  return x * x * (3.0 - 2.0 * x);
}
}  // namespace

Eigen::VectorXd region_weights_vertices(const Mesh& mesh, const MeshTopology& t, const std::vector<int>& vertices,
                                        double width) {
  for (int v : vertices)
    if (v < 0 || v >= mesh.num_vertices())
      throw InvalidInput("region vertex " + std::to_string(v) + " is out of range (mesh has " +
                         std::to_string(mesh.num_vertices()) + " vertices)");
  const Eigen::VectorXd dist = edge_distance(mesh, t, vertices, width);
  Eigen::VectorXd w(mesh.num_vertices());
  for (Eigen::Index i = 0; i < w.size(); ++i) w[i] = smoothstep_falloff(dist[i], width);
  return w;
}

Eigen::VectorXd region_weights_sphere(const Mesh& mesh, const Eigen::Vector3d& c, double radius, double width) {
  Eigen::VectorXd w(mesh.num_vertices());
  for (Eigen::Index i = 0; i < w.size(); ++i)
    w[i] = smoothstep_falloff((mesh.V.row(i).transpose() - c).norm() - radius, width);
  return w;
}

Eigen::MatrixXd apply_gains(const CoordinateDecomposition& d, const std::vector<double>& gains) {
  Eigen::MatrixXd V(d.axis[0].input.size(), 3);
  for (int c = 0; c < 3; ++c) V.col(c) = apply_gains(d.axis[static_cast<size_t>(c)], gains);
  return V;
}

Eigen::MatrixXd apply_local_gains(const CoordinateDecomposition& d, const Eigen::MatrixXd& G) {
  Eigen::MatrixXd V(d.axis[0].input.size(), 3);
  for (int c = 0; c < 3; ++c) V.col(c) = apply_local_gains(d.axis[static_cast<size_t>(c)], G);
  return V;
}

Eigen::VectorXd detail_signal(const Decomposition& d, int k) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(d.input.size());
  for (int i = 0; i < std::min<int>(k, static_cast<int>(d.imfs.size())); ++i) s += d.imfs[static_cast<size_t>(i)];
  return s;
}

SurfaceFilter::SurfaceFilter(const Mesh& mesh, const SurfaceOperators& ops, Decomposition decomposition,
                             const ReconstructionOptions& options, const DecompositionContext* context)
    : decomposition_(std::move(decomposition)), reconstructor_(mesh, ops, options, context) {}

Eigen::MatrixXd SurfaceFilter::apply(const std::vector<double>& gains, ReconstructionTarget target) const {
  return reconstructor_.reconstruct(apply_gains(decomposition_, gains), target);
}

Eigen::MatrixXd SurfaceFilter::apply_local(const Eigen::MatrixXd& G, ReconstructionTarget target) const {
  return reconstructor_.reconstruct(apply_local_gains(decomposition_, G), target);
}

}  // namespace meshemd
