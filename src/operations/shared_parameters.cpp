#include "shared_parameters.h"

namespace meshemd::detail {

std::vector<Parameter> emd_parameters(const std::string& levels_help) {
  const EmdOptions e;
  return {
      number_parameter("levels", ValueKind::Integer, levels_help, std::to_string(e.levels), 1, EmdOptions::kMaxLevels),
      number_parameter("sd", ValueKind::Real, "SD: sifting stops when SD falls below this", number_text(e.sd_threshold),
                       1e-15, 1e3),
      number_parameter("max_sift", ValueKind::Integer, "Cap on sifting iterations per IMF", std::to_string(e.max_sift),
                       1, EmdOptions::kMaxSift),
  };
}

bool apply_emd_argument(const Parameter& p, const Value& v, EmdOptions& emd) {
  if (p.name == "levels")
    emd.levels = static_cast<int>(integer_value(p, v));
  else if (p.name == "sd")
    emd.sd_threshold = real_value(p, v);
  else if (p.name == "max_sift")
    emd.max_sift = static_cast<int>(integer_value(p, v));
  else
    return false;
  return true;
}

std::vector<Parameter> reconstruction_parameters() {
  const ReconstructionOptions r;
  return {
      choice_parameter("laplacian_target",
                       "The reconstruction's Laplacian target: delta = Δv + (s'-s)n (exact for s' = s), paper = s'n "
                       "(Eq. 16)",
                       {"delta", "paper"}, "delta"),
      number_parameter("mu", ValueKind::Real, "μ: weight of interior vertex positions", number_text(r.mu), 0,
                       kMaxPositionWeight, true),
      number_parameter("nu", ValueKind::Real, "ν: weight of boundary vertex positions", number_text(r.nu), 0,
                       kMaxPositionWeight, true),
      choice_parameter("boundary_rows", "Boundary Laplacian rows: normal-plane (§3), normal-line, plain",
                       {"normal-plane", "normal-line", "plain"}, boundary_rows_name(r.boundary_rows)),
  };
}

bool apply_reconstruction_argument(const Parameter& p, const Value& v, ReconstructionOptions& options,
                                   ReconstructionTarget& target) {
  if (p.name == "laplacian_target")
    target = parse_reconstruction_target(choice_value(p, v));
  else if (p.name == "mu")
    options.mu = real_value(p, v);
  else if (p.name == "nu")
    options.nu = real_value(p, v);
  else if (p.name == "boundary_rows")
    options.boundary_rows = parse_boundary_rows(choice_value(p, v));
  else
    return false;
  return true;
}

std::vector<std::pair<std::string, std::string>> reconstruction_settings(const ReconstructionOptions& options,
                                                                         ReconstructionTarget target) {
  return {{"laplacian_target", target_name(target)},
          {"mu", number_text(options.mu)},
          {"nu", number_text(options.nu)},
          {"boundary_rows", boundary_rows_name(options.boundary_rows)}};
}

}  // namespace meshemd::detail
