#include "meshemd/decompose/emd.h"

#include <cmath>
#include <string>

#include "decompose/context.h"
#include "decompose/envelope.h"
#include "decompose/stability.h"
#include "meshemd/decompose/extrema.h"
#include "meshemd/errors.h"
#include "util/execution.h"

namespace meshemd {

std::string EmdOptions::validate() const {
  if (levels < 1 || levels > kMaxLevels) return "levels must be from 1 to " + std::to_string(kMaxLevels);
  if (!(sd_threshold >= 1e-15) || !std::isfinite(sd_threshold)) return "sd_threshold must be a number >= 1e-15";
  if (!(tie_tolerance >= 0) || !std::isfinite(tie_tolerance)) return "tie_tolerance must be a finite number >= 0";
  if (max_sift < 1 || max_sift > kMaxSift) return "max_sift must be from 1 to " + std::to_string(kMaxSift);
  return {};
}

namespace {

// Per-component maximum or minimum of h: the envelope of a component without extrema.
std::vector<double> component_extreme(const MeshTopology& t, const Eigen::VectorXd& h, bool maximum) {
  std::vector<double> out(static_cast<size_t>(t.num_components),
                          maximum ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity());
  for (int i = 0; i < t.num_vertices; ++i) {
    double& o = out[static_cast<size_t>(t.component[static_cast<size_t>(i)])];
    o = maximum ? std::max(o, h[i]) : std::min(o, h[i]);
  }
  return out;
}

std::vector<char> mask_of(const std::vector<int>& idx, int n) {
  std::vector<char> m(static_cast<size_t>(n), 0);
  for (int v : idx) m[static_cast<size_t>(v)] = 1;
  return m;
}

}  // namespace

Decomposition emd(const SurfaceOperators& ops, const Eigen::VectorXd& g, const EmdOptions& options,
                  const EmdProgress& progress, DecompositionContext* context) {
  if (const std::string why = options.validate(); !why.empty()) throw InvalidInput(why);
  const detail::ExecutionScope execution(options.execution);
  const MeshTopology& t = ops.topology;
  const int n = t.num_vertices;
  if (g.size() != n) throw InvalidInput("emd: the function needs one value per vertex");
  if (!g.allFinite()) throw InvalidInput("emd: the function contains NaN or Inf");

  Decomposition d;
  d.method = "emd";
  d.input = g;
  // One interpolator, one symbolic analysis, for both envelopes and every sifting iteration.
  ThinPlateInterpolator envelopes(ops, detail::execution().reuse_analysis);
  envelopes.set_reduced_systems(detail::execution().reduced_systems);
  const double tol = options.tie_tolerance * (g.size() ? g.cwiseAbs().maxCoeff() : 0.0);
  Eigen::VectorXd r = g;
  for (int k = 1; k <= options.levels; ++k) {
    const Extrema er = find_extrema(t, r, tol);
    if (count_interior_extrema(t, er) == 0) {
      d.stop_reason = "residue is monotonic after " + std::to_string(k - 1) + " IMFs";
      break;
    }
    ImfStats st;
    st.input_maxima = static_cast<int>(er.maxima.size());
    st.input_minima = static_cast<int>(er.minima.size());
    Eigen::VectorXd h = r;
    for (int j = 1; j <= options.max_sift; ++j) {
      const Extrema e = j == 1 ? er : find_extrema(t, h, tol);
      if (count_interior_extrema(t, e) == 0) break;  // h is already monotonic: nothing to sift
      const std::vector<char> cmax = mask_of(e.maxima, n), cmin = mask_of(e.minima, n);
      const std::vector<double> fmax = component_extreme(t, h, true), fmin = component_extreme(t, h, false);
      const auto [U, D] = envelopes.interpolate_pair(h, cmax, fmax, cmin, fmin, detail::execution().parallel_envelopes);
      const Eigen::VectorXd m = 0.5 * (U + D);
      const double denom = h.squaredNorm();
      const double sd = denom > 0 ? m.squaredNorm() / denom : 0.0;  // sum(h_j - h_{j-1})^2 / sum h_{j-1}^2
      h -= m;
      st.sifting_iterations = j;
      st.final_sd = sd;
      if (progress) progress(k, j, sd);
      if (sd < options.sd_threshold) break;
    }
    const Extrema eh = find_extrema(t, h, tol);
    st.maxima = static_cast<int>(eh.maxima.size());
    st.minima = static_cast<int>(eh.minima.size());
    st.energy = h.squaredNorm();
    d.imfs.push_back(h);
    d.stats.push_back(st);
    r = r - h;
  }
  if (d.stop_reason.empty()) d.stop_reason = "extracted the requested " + std::to_string(options.levels) + " IMFs";
  // The residue as Algorithm 1 defines it: r_K = r_{K-1} - f_K, what the last sifting left.
  d.residue = std::move(r);
  detail::warn_if_unstable(d, g, "IMF");
  std::shared_ptr<const SharedAnalysis> analysis = envelopes.release_analysis();  // (frees the factors)
  if (context) detail::ContextAccess::of(*context).analysis = std::move(analysis);
  return d;
}

}  // namespace meshemd
