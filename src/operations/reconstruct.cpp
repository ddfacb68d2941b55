#include "meshemd/operations/reconstruct.h"

#include "centred.h"
#include "meshemd/errors.h"
#include "meshemd/operators/surface_operators.h"
#include "shared_parameters.h"

namespace meshemd {

const std::vector<Parameter>& reconstruction_parameters() {
  static const std::vector<Parameter> p = detail::reconstruction_parameters();
  return p;
}

ReconstructOutcome reconstruct(const Mesh& mesh, const Eigen::VectorXd& signal, const Arguments& args) {
  const std::vector<Parameter>& params = reconstruction_parameters();
  check_arguments(params, args);
  ReconstructionOptions o;
  ReconstructionTarget target = ReconstructionTarget::Delta;
  for (const Argument& a : args)
    detail::apply_reconstruction_argument(find_parameter(params, a.name), a.value, o, target);
  validate_mesh(mesh);
  if (signal.size() != mesh.num_vertices())
    throw InvalidInput("the signal has " + std::to_string(signal.size()) + " values for " +
                       std::to_string(mesh.num_vertices()) + " vertices");
  if (!signal.allFinite()) throw InvalidInput("the signal contains NaN or Inf");
  detail::require_bounded_valence(mesh);
  const detail::Centred c = detail::centred(mesh);
  const SurfaceOperators ops = build_surface_operators(c.mesh);
  const SurfaceReconstructor rec(c.mesh, ops, o);
  ReconstructOutcome out;
  out.mesh = Mesh{detail::moved_back(rec.reconstruct(signal, target), mesh.V, c.offset), mesh.F};
  out.stats = rec.last_stats();
  out.displacement = displacement_stats(mesh.V, out.mesh.V, ops.boundary_vertices);
  out.mean_edge_length = ops.mean_edge_length;
  out.settings = detail::reconstruction_settings(o, target);
  return out;
}

}  // namespace meshemd
