#pragma once
/// \file feature_filter.h
/// Feature-preserving filter design (filter --method fpmd; docs/filters.md): gains on the FPMD
/// levels (§4.2, whose envelopes keep the sharp features in the residue), reconstructed with the
/// feature vertices and their rings held in place and the gains fading to 1 near them, so that
/// the faces along a sharp edge keep their dihedral angle while the smooth regions are filtered.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "meshemd/decompose/fpmd.h"
#include "meshemd/filter/filter.h"

namespace meshemd {

struct FeatureFilterOptions {
  /// FPMD's levels, with FPMD's defaults (as `decompose --method fpmd`: one meaning of τ).
  FpmdOptions fpmd;
  ReconstructionOptions reconstruction;  ///< held_vertices is filled in by the filter
  /// The feature vertices and the vertices within this many rings of them are held with weight
  /// `held_weight` (one ring: every face touching a feature keeps its vertices).
  int hold_rings = 1;
  double held_weight = 10.0;
  /// Width, in mean edge lengths, over which the gains fade from the filter's to 1 towards the
  /// held vertices (smoothstep of the edge distance); 0: no fading.
  double taper = 2.0;
  std::string validate() const;
};

/// One FPMD, one factorisation, any number of filters.
class FeatureFilter {
 public:
  /// `features`: the sharp-feature vertices (detect_features, dihedral_features, or a list).
  /// \throw InvalidInput for bad options or out-of-range vertices.
  FeatureFilter(const Mesh& mesh, const SurfaceOperators& ops, const std::vector<int>& features,
                const FeatureFilterOptions& options = {}, const FpmdProgress& progress = {});
  ~FeatureFilter();
  FeatureFilter(FeatureFilter&&) noexcept;
  FeatureFilter& operator=(FeatureFilter&&) noexcept;
  /// Positions for one gain per level (fading to 1 near the held vertices).
  Eigen::MatrixXd apply(const std::vector<double>& gains, ReconstructionTarget target) const;
  /// Positions for per-vertex gains (#V by levels), e.g. blend_gains of a region.
  Eigen::MatrixXd apply_local(const Eigen::MatrixXd& per_vertex_gains, ReconstructionTarget target) const;
  /// The gains applied for per-vertex gains G: share_i G_ik + 1 - share_i.
  Eigen::MatrixXd shared_gains(const Eigen::MatrixXd& per_vertex_gains) const;
  const Decomposition& decomposition() const;
  const SurfaceReconstructor& reconstructor() const;
  const std::vector<int>& held_vertices() const { return held_; }
  /// 1 away from the held vertices, 0 at them: the share of the requested gain each vertex gets.
  const Eigen::VectorXd& gain_share() const { return share_; }

 private:
  std::vector<int> held_;
  Eigen::VectorXd share_;
  std::unique_ptr<SurfaceFilter> filter_;
};

/// `vertices` and every vertex within `rings` rings of them, ascending.
std::vector<int> grow_rings(const MeshTopology& topology, const std::vector<int>& vertices, int rings);

}  // namespace meshemd
