#pragma once
/// \file operations/features.h
/// Sharp-feature detection as one call (the front door: `meshemd features`, Python `features`):
/// normal voting with neighbour support (the paper's ref. [37]) or the dihedral angle
/// (denoise/features.h), every parameter declared once (feature_parameters()) and checked here.
#include <string>
#include <utility>
#include <vector>

#include "meshemd/denoise/features.h"
#include "meshemd/mesh.h"
#include "meshemd/operations/parameters.h"

namespace meshemd {

/// method, angle, normal_iterations, normal_sigma, min_support.
const std::vector<Parameter>& feature_parameters();

struct FeaturesOutcome {
  std::vector<int> vertices;  ///< the feature vertices, ascending
  FeatureOptions options;     ///< what ran
  /// The value of every parameter as it ran, by the names of feature_parameters().
  std::vector<std::pair<std::string, std::string>> settings;
};

/// The sharp-feature vertices of `mesh` as `arguments` say (the rest default).
/// \throw InvalidArgument naming the parameter for a bad argument, InvalidInput for a bad mesh.
FeaturesOutcome features(const Mesh& mesh, const Arguments& arguments);

}  // namespace meshemd
