// Detail transfer, Eq. 20-21, by vertex index or through a closest-point correspondence
// (docs/transfer.md).
#include "meshemd/transfer/transfer.h"

#include "meshemd/filter/filter.h"
#include "meshemd/metrics/compare.h"
#include "meshemd/operators/signal.h"
#include "meshemd/operators/surface_operators.h"
#include "meshemd/operators/vertex_normals.h"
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

// Each target vertex measured against the nearer of the source and its base (its distance, and
// the normal there): a target made like the base lies on it, one made like the source
// (remeshed, or smoothed otherwise) may lie off a base that shrank or off the grooves the base
// filled. `nearer_source`: whether the target lies nearer to the source on average.
MisfitReport misfit_against_nearer(const Mesh& source, const Mesh& base, const SurfaceCorrespondence& on_base,
                                   const Mesh& target, const Eigen::MatrixXd& target_normals,
                                   const MisfitOptions& options, bool& nearer_source) {
  const ClosestPoints on_source = SurfaceDistance(source).closest_points(target.V);
  const Eigen::MatrixXd source_normals = face_normals(source), base_normals = face_normals(base);
  Eigen::VectorXd distances(target.V.rows());
  Eigen::MatrixXd reference_normals(target.V.rows(), 3);
  for (Eigen::Index i = 0; i < target.V.rows(); ++i) {
    const bool source_is_nearer = on_source.distances[i] < on_base.distances[i];
    distances[i] = source_is_nearer ? on_source.distances[i] : on_base.distances[i];
    reference_normals.row(i) =
        source_is_nearer ? source_normals.row(on_source.faces[i]) : base_normals.row(on_base.faces[i]);
  }
  nearer_source = on_source.distances.mean() < on_base.distances.mean();
  return measure_misfit(distances, target_normals, reference_normals, bounding_box_diagonal(source.V), options,
                        "the nearer of the source and its base (the source rebuilt without its detail)");
}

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
    r.misfit =
        misfit_against_nearer(source, r.base, c, target, ops2.normals, options.misfit, r.area_reference_is_source);
    if (!r.misfit.aligned)
      throw MisfitError("the target is not aligned with the source: " + r.misfit.problem, r.misfit);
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
