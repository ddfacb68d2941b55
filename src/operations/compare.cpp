#include "meshemd/operations/compare.h"

#include <string>

#include "centred.h"

namespace meshemd {

const std::vector<Parameter>& compare_parameters() {
  static const std::vector<Parameter> p{
      number_parameter("sharp_angle", ValueKind::Real,
                       "Edges of the reference whose face normals differ by more than this (degrees) are sharp: "
                       "their turn and the corners' (>= 3 sharp edges) position and angle defect are compared",
                       "30", 0, 180, true, true),
      number_parameter("features", ValueKind::Indices, "Detected feature vertices, for precision and recall", ""),
      number_parameter("reference_features", ValueKind::Indices, "The reference's feature vertices", ""),
  };
  return p;
}

CompareOutcome compare(const Mesh& result, const Mesh& reference, const Arguments& args) {
  const std::vector<Parameter>& params = compare_parameters();
  check_arguments(params, args);
  CompareOutcome out;
  std::optional<std::vector<int>> detected, truth;
  for (const Argument& a : args) {
    const Parameter& p = find_parameter(params, a.name);
    if (p.name == "sharp_angle") out.sharp_angle = real_value(p, a.value);
    if (p.name == "features") detected = indices_value(p, a.value);
    if (p.name == "reference_features") truth = indices_value(p, a.value);
  }
  if (detected.has_value() != truth.has_value())
    throw InvalidArgument(detected ? "reference_features" : "features",
                          "is missing: give both features and reference_features");
  validate_mesh(result);
  validate_mesh(reference);
  if (result.num_vertices() != reference.num_vertices() || result.F != reference.F)
    throw InvalidInput("the result's connectivity differs from the reference's");
  const int n = result.num_vertices();
  for (const auto& [name, list] : {std::pair{"features", &detected}, std::pair{"reference_features", &truth}})
    if (*list)
      for (int i : **list)
        if (i < 0 || i >= n)
          throw InvalidArgument(
              name, "vertex " + std::to_string(i) + " is out of range for " + std::to_string(n) + " vertices");
  // Both moved by the reference's centre: distances between far-off coordinates lose digits.
  const detail::Centred ref = detail::centred(reference);
  Mesh res = result;
  res.V.rowwise() -= ref.offset;
  out.quality = compare_meshes(res, ref.mesh);
  out.sharp = compare_sharp_features(res, ref.mesh, out.sharp_angle);
  if (detected) out.features = compare_features(*detected, *truth);
  return out;
}

}  // namespace meshemd
