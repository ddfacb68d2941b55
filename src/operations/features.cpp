#include "meshemd/operations/features.h"

#include "centred.h"
#include "meshemd/operators/topology.h"

namespace meshemd {

const std::vector<Parameter>& feature_parameters() {
  static const std::vector<Parameter> p = [] {
    const FeatureOptions f;
    return std::vector<Parameter>{
        choice_parameter("method",
                         "voting (normal voting tensor with neighbour support, the paper's ref. [37]) or dihedral "
                         "(both ends of every edge sharper than angle)",
                         {"voting", "dihedral"}, "voting"),
        number_parameter("angle", ValueKind::Real, "Edge angle (degrees between face normals) that counts as sharp",
                         number_text(f.dihedral_degrees), 0, 180, true, true),
        number_parameter("normal_iterations", ValueKind::Integer, "Bilateral normal filtering passes (voting)",
                         std::to_string(f.normal_iterations), 0, 1000),
        number_parameter("normal_sigma", ValueKind::Real, "Range width of the normal filter (voting)",
                         number_text(f.normal_sigma), 0, 1e3, true),
        number_parameter("min_support", ValueKind::Integer, "Candidate neighbours needed to keep a candidate (voting)",
                         std::to_string(f.min_support), 0, 1000),
    };
  }();
  return p;
}

FeaturesOutcome features(const Mesh& mesh, const Arguments& args) {
  const std::vector<Parameter>& params = feature_parameters();
  check_arguments(params, args);
  FeaturesOutcome out;
  FeatureOptions& o = out.options;
  for (const Argument& a : args) {
    const Parameter& p = find_parameter(params, a.name);
    if (p.name == "method") o.method = parse_feature_method(choice_value(p, a.value));
    if (p.name == "angle") o.dihedral_degrees = real_value(p, a.value);
    if (p.name == "normal_iterations") o.normal_iterations = static_cast<int>(integer_value(p, a.value));
    if (p.name == "normal_sigma") o.normal_sigma = real_value(p, a.value);
    if (p.name == "min_support") o.min_support = static_cast<int>(integer_value(p, a.value));
  }
  if (const std::string why = o.validate(); !why.empty()) throw InvalidInput(why);  // (checked above)
  validate_mesh(mesh);
  const detail::Centred c = detail::centred(mesh);
  out.vertices = detect_features(c.mesh, build_topology(c.mesh), o);
  out.settings = {{"method", o.method == FeatureMethod::Voting ? "voting" : "dihedral"},
                  {"angle", number_text(o.dihedral_degrees)},
                  {"normal_iterations", std::to_string(o.normal_iterations)},
                  {"normal_sigma", number_text(o.normal_sigma)},
                  {"min_support", std::to_string(o.min_support)}};
  return out;
}

}  // namespace meshemd
