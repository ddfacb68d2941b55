// Detail transfer, Eq. 20-21, by vertex index or through a closest-point correspondence
// (docs/transfer.md).
#include "meshemd/transfer/transfer.h"

#include "meshemd/filter/filter.h"
#include "meshemd/metrics/compare.h"
#include "meshemd/operators/signal.h"
#include "meshemd/operators/surface_operators.h"
#include "meshemd/operators/voronoi_areas.h"

namespace meshemd {

DetailScaling parse_detail_scaling(const std::string& name) {
  if (name == "resolution") return DetailScaling::Resolution;
  if (name == "none") return DetailScaling::None;
  throw InvalidInput("unknown detail scaling '" + name + "' (use resolution or none)");
}

const char* detail_scaling_name(DetailScaling scaling) {
  return scaling == DetailScaling::Resolution ? "resolution" : "none";
}

std::string TransferOptions::validate() const {
  if (std::string why = emd.validate(); !why.empty()) return why;
  if (std::string why = reconstruction.validate(); !why.empty()) return why;
  return misfit.validate();
}

bool same_connectivity(const Mesh& a, const Mesh& b) {
  return a.V.rows() == b.V.rows() && a.F.rows() == b.F.rows() && a.F == b.F;
}

namespace {

// Both entry points: `given` is the source's decomposition, or null to compute it.
TransferResult transfer(const Mesh& source, const Decomposition* given, const Mesh& target,
                        const TransferOptions& options, const TransferProgress& progress) {
  if (const std::string why = options.validate(); !why.empty()) throw InvalidInput(why);
  auto stage = [&](const char* name) {
    if (progress.stage) progress.stage(name);
  };
  TransferResult r;
  r.same_connectivity = options.mapping == TransferMapping::Auto && same_connectivity(source, target);
  stage("operators");
  const SurfaceOperators ops1 = build_surface_operators(source);
  const SurfaceOperators ops2 = build_surface_operators(target);
  if (given && given->input.size() != source.V.rows())
    throw InvalidInput("the source's decomposition has " + std::to_string(given->input.size()) +
                       " values, the source " + std::to_string(source.V.rows()) + " vertices");
  stage("signal");
  SignalOptions so;
  so.boundary_rows = options.reconstruction.boundary_rows;
  const Eigen::VectorXd s2 = mean_curvature_signal(ops2, target.V, so);
  DecompositionContext context;
  if (given) {
    r.decomposition = *given;
  } else {
    const Eigen::VectorXd s1 = mean_curvature_signal(ops1, source.V, so);
    stage("emd");
    r.decomposition = emd(ops1, s1, options.emd, progress.emd, &context);
  }
  const Eigen::VectorXd d = detail_signal(r.decomposition, options.emd.levels);
  ReconstructionOptions reconstruction = options.reconstruction;  // the target's
  if (r.same_connectivity) {
    r.detail = d;
  } else {
    // The detail is what separates the source from its base (the source rebuilt without it);
    // the target is expected to lie on the base, not on the detailed surface, whose closest
    // points from a smooth target gather on ridges and miss the grooves (docs/transfer.md).
    stage("base");
    const SurfaceReconstructor source_rec(source, ops1, options.reconstruction, &context);
    r.base = Mesh{source_rec.reconstruct(r.decomposition.input - d, options.target), source.F};
    stage("correspondence");
    const SurfaceCorrespondence c = surface_correspondence(r.base, target.V);
    // Aligned: near the source or near its base. A target made like the base lies on it, one
    // made like the source (remeshed, or smoothed otherwise) may be off a base that shrank.
    const Eigen::VectorXd to_source = SurfaceDistance(source).distances(target.V);
    SurfaceCorrespondence nearer = c;
    nearer.distances = c.distances.cwiseMin(to_source);
    r.misfit = measure_misfit(nearer, r.base, target, options.misfit,
                              "the nearer of the source and its base (the source rebuilt without its detail)");
    if (!r.misfit.aligned)
      throw MisfitError("the target is not aligned with the source: " + r.misfit.problem, r.misfit);
    r.area_reference_is_source = to_source.mean() < c.distances.mean();
    r.detail = interpolate(c, d);
    if (options.scaling == DetailScaling::Resolution) {
      // Mean vertex areas of the target and of the mesh it lies nearer to on average: a base
      // that shrank has smaller ones, a source with deep detail larger ones.
      const Eigen::VectorXd ref = r.area_reference_is_source ? ops1.areas : voronoi_areas(r.base);
      r.area_ratio =
          (ops2.areas.sum() / static_cast<double>(ops2.areas.size())) / (ref.sum() / static_cast<double>(ref.size()));
      r.detail *= r.area_ratio;
      reconstruction.mu *= r.area_ratio;
      reconstruction.nu *= r.area_ratio;
      if (const std::string why = reconstruction.validate(); !why.empty())
        throw InvalidInput("the target's vertex areas are " + std::to_string(r.area_ratio) +
                           " times the source's, and mu and nu scaled by it are out of range: " + why);
    }
  }
  stage("reconstruct");
  r.signal = s2 + r.detail;
  // The context's analysis is copied only if its pattern is the target's (same connectivity).
  const SurfaceReconstructor rec(target, ops2, reconstruction, &context);
  r.mu = reconstruction.mu;
  r.nu = reconstruction.nu;
  r.mesh = Mesh{rec.reconstruct(r.signal, options.target), target.F};
  return r;
}

}  // namespace

TransferResult transfer_detail(const Mesh& source, const Mesh& target, const TransferOptions& options,
                               const TransferProgress& progress) {
  return transfer(source, nullptr, target, options, progress);
}

TransferResult transfer_detail(const Mesh& source, const Decomposition& source_decomposition, const Mesh& target,
                               const TransferOptions& options, const TransferProgress& progress) {
  return transfer(source, &source_decomposition, target, options, progress);
}

}  // namespace meshemd
