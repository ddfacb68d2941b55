#pragma once
/// \file operations/compare.h
/// Quality against a reference as one call (the front door: `meshemd compare`, Python
/// `compare`): Ea, Ev, the largest distance and the flipped faces (metrics/compare.h), the sharp
/// edges' turn and the corners' position and angle defect, and, given both, the precision and
/// recall of detected feature vertices. Every parameter is declared once (compare_parameters()).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "meshemd/mesh.h"
#include "meshemd/metrics/compare.h"
#include "meshemd/operations/parameters.h"

namespace meshemd {

/// sharp_angle, features, reference_features.
const std::vector<Parameter>& compare_parameters();

struct CompareOutcome {
  QualityMetrics quality;
  SharpFeatureFidelity sharp;
  double sharp_angle = 30;                ///< the angle sharp edges were found with (degrees)
  std::optional<FeatureScores> features;  ///< with features and reference_features
};

/// `result` against `reference` (the same faces) as `arguments` say.
/// \throw InvalidArgument naming the parameter for a bad argument; InvalidInput for meshes that
/// are invalid or of different connectivity.
CompareOutcome compare(const Mesh& result, const Mesh& reference, const Arguments& arguments);

}  // namespace meshemd
