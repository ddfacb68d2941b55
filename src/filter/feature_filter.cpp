#include "meshemd/filter/feature_filter.h"

#include <cmath>

#include "meshemd/errors.h"
#include "meshemd/operators/signal.h"

namespace meshemd {

std::string FeatureFilterOptions::validate() const {
  if (std::string w = fpmd.validate(); !w.empty()) return w;
  if (std::string w = reconstruction.validate(); !w.empty()) return w;
  if (hold_rings < 0 || hold_rings > 10) return "hold_rings must be from 0 to 10";
  if (!(held_weight > 0) || !(held_weight <= kMaxPositionWeight)) return "held_weight must be a number > 0 and <= 1e12";
  if (!(taper >= 0) || !std::isfinite(taper)) return "taper must be a finite number >= 0";
  return {};
}

std::vector<int> grow_rings(const MeshTopology& t, const std::vector<int>& vertices, int rings) {
  const int n = t.num_vertices;
  std::vector<int> depth(static_cast<size_t>(n), -1), frontier;
  for (int v : vertices) {
    if (v < 0 || v >= n) throw InvalidInput("vertex " + std::to_string(v) + " is out of range");
    if (depth[static_cast<size_t>(v)] < 0) frontier.push_back(v);
    depth[static_cast<size_t>(v)] = 0;
  }
  for (int r = 1; r <= rings; ++r) {
    std::vector<int> next;
    for (int v : frontier)
      for (int j : t.neighbors(v))
        if (depth[static_cast<size_t>(j)] < 0) {
          depth[static_cast<size_t>(j)] = r;
          next.push_back(j);
        }
    frontier.swap(next);
  }
  std::vector<int> out;
  for (int i = 0; i < n; ++i)
    if (depth[static_cast<size_t>(i)] >= 0) out.push_back(i);
  return out;
}

FeatureFilter::FeatureFilter(const Mesh& mesh, const SurfaceOperators& ops, const std::vector<int>& features,
                             const FeatureFilterOptions& o, const FpmdProgress& progress) {
  if (const std::string why = o.validate(); !why.empty()) throw InvalidInput(why);
  held_ = grow_rings(ops.topology, features, o.hold_rings);
  share_ = held_.empty() || o.taper == 0
               ? Eigen::VectorXd::Ones(mesh.num_vertices())
               : Eigen::VectorXd(
                     (1.0 - region_weights_vertices(mesh, ops.topology, held_, o.taper * ops.mean_edge_length).array())
                         .matrix());
  if (o.taper == 0)
    for (int v : held_) share_[v] = 0;
  SignalOptions so;
  so.boundary_rows = o.reconstruction.boundary_rows;
  DecompositionContext context;
  Decomposition d = fpmd(ops, mean_curvature_signal(ops, mesh.V, so), features, o.fpmd, progress, &context);
  ReconstructionOptions ro = o.reconstruction;
  ro.held_vertices = held_;
  ro.held_weight = o.held_weight;
  filter_ = std::make_unique<SurfaceFilter>(mesh, ops, std::move(d), ro, &context);
}

FeatureFilter::~FeatureFilter() = default;
FeatureFilter::FeatureFilter(FeatureFilter&&) noexcept = default;
FeatureFilter& FeatureFilter::operator=(FeatureFilter&&) noexcept = default;

Eigen::MatrixXd FeatureFilter::shared_gains(const Eigen::MatrixXd& G) const {
  if (G.rows() != share_.size()) throw InvalidInput("per-vertex gains need one row per vertex");
  Eigen::MatrixXd H(G.rows(), G.cols());
  for (Eigen::Index k = 0; k < G.cols(); ++k)
    H.col(k) = (share_.array() * G.col(k).array() + 1.0 - share_.array()).matrix();
  return H;
}

Eigen::MatrixXd FeatureFilter::apply(const std::vector<double>& gains, ReconstructionTarget target) const {
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(share_.size());
  return filter_->apply_local(shared_gains(blend_gains(ones, gains, gains)), target);
}

Eigen::MatrixXd FeatureFilter::apply_local(const Eigen::MatrixXd& G, ReconstructionTarget target) const {
  return filter_->apply_local(shared_gains(G), target);
}

const Decomposition& FeatureFilter::decomposition() const { return filter_->decomposition(); }
const SurfaceReconstructor& FeatureFilter::reconstructor() const { return filter_->reconstructor(); }

}  // namespace meshemd
