#pragma once
// Internal: a decomposition whose detail functions dwarf the signal they decompose. The
// envelopes interpolate the signal's extrema, so a detail function is of the signal's size on
// any reasonable mesh; orders of magnitude more (fuzzed meshes with zero-area triangles and
// coordinates from 1 to 1e34 give 1e11 times) means the interpolation was ill-conditioned. The
// sum is still the signal, but the levels say little: noted as a warning (docs/robustness.md).
#include <Eigen/Core>
#include <string>

#include "meshemd/decompose/decomposition.h"
#include "util/execution.h"

namespace meshemd::detail {

inline constexpr double kUnstableDetailRatio = 1e6;

inline void warn_if_unstable(const Decomposition& d, const Eigen::VectorXd& g, const std::string& what) {
  const double scale = g.size() > 0 ? g.cwiseAbs().maxCoeff() : 0.0;
  for (size_t k = 0; k < d.imfs.size(); ++k)
    if (const double m = d.imfs[k].size() > 0 ? d.imfs[k].cwiseAbs().maxCoeff() : 0.0;
        m > kUnstableDetailRatio * scale && m > 0) {
      warn(what + " " + std::to_string(k + 1) + " is " +
           std::to_string(static_cast<long long>(m / (scale > 0 ? scale : 1))) +
           " times larger than the signal: the envelopes' interpolation is ill-conditioned on this mesh (zero-area "
           "triangles or extreme edge-length ratios? see meshemd info); the levels are not meaningful");
      return;
    }
}

}  // namespace meshemd::detail
