#include "meshemd/operations/transfer.h"

#include "centred.h"
#include "shared_parameters.h"

namespace meshemd {

const std::vector<Parameter>& transfer_parameters() {
  static const std::vector<Parameter> p = [] {
    const MisfitOptions m;
    std::vector<Parameter> v = detail::emd_parameters("k of Eq. 20: the source's IMFs 1..k are the detail");
    v.push_back(choice_parameter("mapping",
                                 "auto: by vertex index for the same connectivity, else closest points on the "
                                 "source's base; closest-point: always",
                                 {"auto", "closest-point"}, "auto"));
    v.push_back(number_parameter("max_misfit", ValueKind::Real,
                                 "Closest points: largest distance of 99% of the target's vertices to the source or "
                                 "its base (the source rebuilt without the detail), whichever is nearer, in the "
                                 "source's bounding-box diagonals",
                                 number_text(m.max_distance), 0, 100));
    v.push_back(number_parameter("max_opposed", ValueKind::Real,
                                 "Closest points: largest share of the target's vertices whose normal is more than "
                                 "90 degrees from that surface's at the closest point",
                                 number_text(m.max_opposed_share), 0, 1));
    v.push_back(choice_parameter("detail_scaling",
                                 "Closest points: resolution scales the detail and mu, nu by the ratio of mean "
                                 "vertex areas (target over base, or source if nearer), none keeps them",
                                 {"resolution", "none"}, detail_scaling_name(DetailScaling::Resolution)));
    const std::vector<Parameter> rec = detail::reconstruction_parameters();
    v.insert(v.end(), rec.begin(), rec.end());
    return v;
  }();
  return p;
}

TransferOutcome transfer(const Mesh& source, const Mesh& target, const Arguments& args,
                         const TransferProgress& progress) {
  const std::vector<Parameter>& params = transfer_parameters();
  check_arguments(params, args);
  TransferOutcome out;
  TransferOptions& o = out.options;
  std::string mapping = "auto";
  for (const Argument& a : args) {
    const Parameter& p = find_parameter(params, a.name);
    if (detail::apply_emd_argument(p, a.value, o.emd) ||
        detail::apply_reconstruction_argument(p, a.value, o.reconstruction, o.target))
      continue;
    if (p.name == "mapping") mapping = choice_value(p, a.value);
    if (p.name == "max_misfit") o.misfit.max_distance = real_value(p, a.value);
    if (p.name == "max_opposed") o.misfit.max_opposed_share = real_value(p, a.value);
    if (p.name == "detail_scaling") o.scaling = parse_detail_scaling(choice_value(p, a.value));
  }
  o.mapping = mapping == "auto" ? TransferMapping::Auto : TransferMapping::ClosestPoint;
  if (const std::string why = o.validate(); !why.empty()) throw InvalidInput(why);  // (checked above)
  // Both meshes moved by the source's centre (the correspondence compares their positions).
  validate_mesh(source);
  validate_mesh(target);
  detail::require_bounded_valence(source);
  detail::require_bounded_valence(target);
  const detail::Centred src = detail::centred(source);
  Mesh dst = target;
  dst.V.rowwise() -= src.offset;
  try {
    out.result = transfer_detail(src.mesh, dst, o, progress);
  } catch (const MisfitError& e) {
    const bool far = e.report().quantile_distance > o.misfit.max_distance;
    throw TargetNotAligned(far ? "max_misfit" : "max_opposed",
                           "is exceeded: the target is not aligned with the source: " + e.report().problem, e.report());
  }
  out.settings = {
      {"levels", std::to_string(o.emd.levels)},           {"sd", number_text(o.emd.sd_threshold)},
      {"max_sift", std::to_string(o.emd.max_sift)},       {"mapping", mapping},
      {"max_misfit", number_text(o.misfit.max_distance)}, {"max_opposed", number_text(o.misfit.max_opposed_share)},
      {"detail_scaling", detail_scaling_name(o.scaling)}};
  const auto rec = detail::reconstruction_settings(o.reconstruction, o.target);
  out.settings.insert(out.settings.end(), rec.begin(), rec.end());
  return out;
}

}  // namespace meshemd
