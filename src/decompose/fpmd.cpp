#include "meshemd/decompose/fpmd.h"

#include <cmath>
#include <limits>
#include <memory>

#include "decompose/context.h"
#include "decompose/envelope.h"
#include "decompose/fpmd_envelope.h"
#include "decompose/stability.h"
#include "linalg/gram.h"
#include "meshemd/decompose/extrema.h"
#include "meshemd/errors.h"
#include "meshemd/operators/kring.h"
#include "util/execution.h"
#include "util/parallel.h"

namespace meshemd {

std::string FpmdOptions::validate() const {
  if (levels < 1 || levels > kMaxLevels) return "levels must be from 1 to " + std::to_string(kMaxLevels);
  if (!(t > 0 && t <= 1)) return "t must be in (0, 1]";
  if (!(tau > 0) || !std::isfinite(tau)) return "tau must be a finite number > 0";
  if (!(lambda >= 0) || !(lambda <= 1e12)) return "lambda must be a number >= 0 and <= 1e12";
  if (!(weight_floor >= 0 && weight_floor <= 1)) return "weight_floor must be in [0, 1]";
  if (!(tie_tolerance >= 0)) return "tie_tolerance must be >= 0";
  return {};
}

FpmdOptions level_everywhere(FpmdOptions o) {
  o.feature_target = o.sigma_signal = o.difference_signal = FpmdSignal::Level;
  o.coupling = FeatureCoupling::OneSided;
  o.features_in_rings = true;
  return o;
}

FpmdSignal parse_fpmd_signal(const std::string& name) {
  if (name == "original") return FpmdSignal::Original;
  if (name == "level") return FpmdSignal::Level;
  throw InvalidInput("'" + name + "' is not original or level");
}
const char* fpmd_signal_name(FpmdSignal s) { return s == FpmdSignal::Original ? "original" : "level"; }

FeatureCoupling parse_feature_coupling(const std::string& name) {
  if (name == "one-sided") return FeatureCoupling::OneSided;
  if (name == "separate") return FeatureCoupling::Separate;
  throw InvalidInput("'" + name + "' is not one-sided or separate");
}
const char* feature_coupling_name(FeatureCoupling c) {
  return c == FeatureCoupling::OneSided ? "one-sided" : "separate";
}

Extrema kring_extrema(const MeshTopology& t, const Eigen::VectorXd& g, int k, double frac, double tol,
                      const std::vector<char>* uncounted) {
  // Vertices are independent: flags on both cores (one collector per chunk), lists in order.
  const int n = t.num_vertices;
  std::vector<char> flag(static_cast<size_t>(n), 0);  // bit 0: maximum, bit 1: minimum
  parallel_chunks(n, [&](std::int64_t i0, std::int64_t i1) {
    KRingCollector kr(t);
    for (auto i = static_cast<int>(i0); i < static_cast<int>(i1); ++i) {
      const std::vector<int>& ring = kr.collect(i, k);
      int ge = 0, le = 0, size = 0;
      for (int j : ring) {
        if (uncounted && (*uncounted)[static_cast<size_t>(j)]) continue;
        ++size;
        if (g[i] >= g[j] - tol) ++ge;
        if (g[i] <= g[j] + tol) ++le;
      }
      if (size == 0) continue;
      const double need = frac * static_cast<double>(size);
      flag[static_cast<size_t>(i)] = static_cast<char>((ge >= need ? 1 : 0) | (le >= need ? 2 : 0));
    }
  });
  return extrema_from_flags(flag);
}

namespace {
// Eq. 13-14 by rows: row i holds {i} and its 1-ring (ascending, as vv is), written directly in
// compressed rows, the rows on both cores. sigma_i from `sg`, the differences from `g`.
Eigen::SparseMatrix<double, Eigen::RowMajor> edge_aware_rows(const SurfaceOperators& ops, const Eigen::VectorXd& sg,
                                                             const Eigen::VectorXd& g,
                                                             const std::vector<char>& is_feature,
                                                             const FpmdOptions& o) {
  const MeshTopology& t = ops.topology;
  const int n = t.num_vertices;
  const double scale = sg.size() ? sg.cwiseAbs().maxCoeff() : 0.0;
  const double tiny = std::max(1e-12 * scale, 1e-300);
  Eigen::SparseMatrix<double, Eigen::RowMajor> R(n, n);
  R.resizeNonZeros(static_cast<Eigen::Index>(t.vv.size()) + n);
  int* outer = R.outerIndexPtr();
  for (int i = 0; i <= n; ++i) outer[i] = t.vv_offsets[static_cast<size_t>(i)] + i;
  int* cols = R.innerIndexPtr();
  double* vals = R.valuePtr();
  parallel_chunks(n, [&](std::int64_t i0, std::int64_t i1) {
    for (auto i = static_cast<int>(i0); i < static_cast<int>(i1); ++i) {
      const auto nb = t.neighbors(i);
      const bool fi = is_feature[static_cast<size_t>(i)];
      auto coupled = [&](int j) {
        const bool fj = is_feature[static_cast<size_t>(j)];
        return fi ? fj : (fj ? o.coupling == FeatureCoupling::OneSided : true);
      };
      // sigma_i: standard deviation of sg over {i} and its 1-ring (or the neighbours row i weighs).
      double mean = sg[i];
      int count = 1;
      for (int j : nb)
        if (!o.sigma_over_coupled || coupled(j)) mean += sg[j], ++count;
      mean /= static_cast<double>(count);
      double var = (sg[i] - mean) * (sg[i] - mean);
      for (int j : nb)
        if (!o.sigma_over_coupled || coupled(j)) var += (sg[j] - mean) * (sg[j] - mean);
      var = std::max(var / static_cast<double>(count), tiny * tiny);
      double sum = 0;
      int q = outer[i], diag = -1;
      for (int j : nb) {
        if (diag < 0 && j > i) diag = q++;
        double w = 0;
        // Eq. 14: a feature row weighs its feature neighbours only; Separate: a non-feature row
        // its non-feature neighbours only.
        if (coupled(j)) {
          const double d = g[i] - g[j];
          // var is 0 only for a signal that is 0 everywhere (tiny^2 underflows).
          w = var > 0 ? std::max(std::exp(-d * d / (2 * o.tau * var)), o.weight_floor) : 1.0;
        }
        cols[q] = j;
        vals[q++] = -w;  // explicit zeros keep the pattern fixed
        sum += w;
      }
      if (diag < 0) diag = q;
      cols[diag] = i;
      vals[diag] = sum;
    }
  });
  return R;
}
}  // namespace

Eigen::SparseMatrix<double> edge_aware_laplacian(const SurfaceOperators& ops, const Eigen::VectorXd& g,
                                                 const std::vector<char>& is_feature, const FpmdOptions& o) {
  return Eigen::SparseMatrix<double>(edge_aware_rows(ops, g, g, is_feature, o));
}

namespace {
// Eq. 15's system: L with sigma_i from `sg` and the differences from `dg`, the soft constraints
// towards `target`; the product through `plan` when it is given (every level has the 1-ring
// pattern, so the product's pattern is analysed once per decomposition).
FpmdEnvelopeSystem envelope_system(const SurfaceOperators& ops, const Eigen::VectorXd& sg, const Eigen::VectorXd& dg,
                                   const Eigen::VectorXd& target, const std::vector<char>& is_feature,
                                   const FpmdOptions& o, std::unique_ptr<GramProduct>* plan) {
  const Eigen::Index n = sg.size();
  const Eigen::SparseMatrix<double, Eigen::RowMajor> R = edge_aware_rows(ops, sg, dg, is_feature, o);
  if (plan && !*plan) *plan = std::make_unique<GramProduct>(R);
  FpmdEnvelopeSystem sys{plan ? (**plan)(R) : gram(R), Eigen::VectorXd::Zero(n)};
  // lambda^2 on the features' diagonal entries (present: every column of L has its diagonal).
  for (Eigen::Index v = 0; v < n; ++v)
    if (is_feature[static_cast<size_t>(v)]) {
      sys.A.coeffRef(v, v) += o.lambda * o.lambda;
      sys.b[v] = o.lambda * o.lambda * target[v];
    }
  return sys;
}
}  // namespace

FpmdEnvelopeSystem fpmd_envelope_system(const SurfaceOperators& ops, const Eigen::VectorXd& g,
                                        const std::vector<char>& is_feature, const FpmdOptions& o) {
  return envelope_system(ops, g, g, g, is_feature, o, nullptr);
}

Decomposition fpmd(const SurfaceOperators& ops, const Eigen::VectorXd& g, const std::vector<int>& features,
                   const FpmdOptions& o, const FpmdProgress& progress, DecompositionContext* context) {
  if (const std::string why = o.validate(); !why.empty()) throw InvalidInput(why);
  const detail::ExecutionScope execution(o.execution);
  const MeshTopology& t = ops.topology;
  const int n = t.num_vertices;
  if (g.size() != n) throw InvalidInput("fpmd: the function needs one value per vertex");
  if (!g.allFinite()) throw InvalidInput("fpmd: the function contains NaN or Inf");
  std::vector<char> is_feature(static_cast<size_t>(n), 0);
  for (int v : features) {
    if (v < 0 || v >= n) throw InvalidInput("feature vertex " + std::to_string(v) + " is out of range");
    is_feature[static_cast<size_t>(v)] = 1;
  }
  const double tol = o.tie_tolerance * (n ? g.cwiseAbs().maxCoeff() : 0.0);
  Decomposition d;
  d.method = "fpmd";
  d.input = g;
  Eigen::VectorXd r = g;
  // The regions the envelope energy couples: the mesh's components, and with the separate
  // coupling the feature lines apart from the faces. A region with neither an extremum nor
  // (lambda > 0) a feature soft constraint gets a constant envelope: its max / min.
  std::vector<int> region(static_cast<size_t>(n), -1);
  int regions = 0;
  {
    std::vector<int> queue;
    for (int s = 0; s < n; ++s) {
      if (region[static_cast<size_t>(s)] >= 0) continue;
      region[static_cast<size_t>(s)] = regions;
      queue.assign(1, s);
      for (size_t q = 0; q < queue.size(); ++q)
        for (int j : t.neighbors(queue[q]))
          if (region[static_cast<size_t>(j)] < 0 &&
              (o.coupling == FeatureCoupling::OneSided ||
               is_feature[static_cast<size_t>(j)] == is_feature[static_cast<size_t>(queue[q])])) {
            region[static_cast<size_t>(j)] = regions;
            queue.push_back(j);
          }
      ++regions;
    }
  }
  const std::vector<char>* anchored = o.lambda > 0 ? &is_feature : nullptr;
  std::unique_ptr<ConstrainedQuadraticSolver> envelopes;  // one analysis for every level
  std::unique_ptr<GramProduct> product;                   // one product pattern for every level
  for (int k = 1; k <= o.levels; ++k) {
    Extrema e = kring_extrema(t, r, k, o.t, tol, o.features_in_rings ? nullptr : &is_feature);
    auto drop_features = [&](std::vector<int>& v) {
      v.erase(std::remove_if(v.begin(), v.end(), [&](int i) { return is_feature[static_cast<size_t>(i)] != 0; }),
              v.end());
    };
    drop_features(e.maxima);
    drop_features(e.minima);
    auto pick = [&](FpmdSignal which) -> const Eigen::VectorXd& { return which == FpmdSignal::Original ? g : r; };
    FpmdEnvelopeSystem sys = envelope_system(ops, pick(o.sigma_signal), pick(o.difference_signal),
                                             pick(o.feature_target), is_feature, o, o.levels > 1 ? &product : nullptr);
    const Eigen::VectorXd& b = sys.b;
    if (!envelopes) {
      envelopes = std::make_unique<ConstrainedQuadraticSolver>(std::move(sys.A), &t);  // swapped in
      envelopes->set_reuse_analysis(detail::execution().reuse_analysis);
      envelopes->set_reduced_systems(detail::execution().reduced_systems);
    } else {
      envelopes->set_matrix(std::move(sys.A));    // swapped in, no copy of the 2-ring matrix
      Eigen::SparseMatrix<double>().swap(sys.A);  // the previous level's, freed before the pair
    }
    std::vector<char> cmax(static_cast<size_t>(n), 0), cmin(static_cast<size_t>(n), 0);
    for (int v : e.maxima) cmax[static_cast<size_t>(v)] = 1;
    for (int v : e.minima) cmin[static_cast<size_t>(v)] = 1;
    std::vector<double> fmax(static_cast<size_t>(regions), -std::numeric_limits<double>::infinity()),
        fmin(static_cast<size_t>(regions), std::numeric_limits<double>::infinity());
    for (int i = 0; i < n; ++i) {
      const auto c = static_cast<size_t>(region[static_cast<size_t>(i)]);
      fmax[c] = std::max(fmax[c], r[i]);
      fmin[c] = std::min(fmin[c], r[i]);
    }
    Eigen::VectorXd vmax = r, vmin = r;
    pin_free_regions(region, cmax, vmax, fmax, anchored);
    pin_free_regions(region, cmin, vmin, fmin, anchored);
    const auto [U, D] = envelopes->solve_pair(b, cmax, vmax, cmin, vmin, detail::execution().parallel_envelopes);
    const Eigen::VectorXd m = 0.5 * (U + D);
    const Eigen::VectorXd detail = r - m;
    ImfStats st;
    st.sifting_iterations = 1;
    st.input_maxima = static_cast<int>(e.maxima.size());
    st.input_minima = static_cast<int>(e.minima.size());
    const Extrema ed = find_extrema(t, detail, tol);
    st.maxima = static_cast<int>(ed.maxima.size());
    st.minima = static_cast<int>(ed.minima.size());
    st.energy = detail.squaredNorm();
    d.imfs.push_back(detail);
    d.stats.push_back(st);
    if (progress) progress(k, st.input_maxima, st.input_minima);
    r = m;
  }
  d.stop_reason = "extracted the requested " + std::to_string(o.levels) + " levels";
  // The residue as Algorithm 2 defines it: the last level's envelope mean r_N = m_N.
  d.residue = std::move(r);
  detail::warn_if_unstable(d, g, "FPMD level");
  if (envelopes) {
    std::shared_ptr<const SharedAnalysis> analysis = envelopes->release_analysis();  // (frees the factors)
    if (context) detail::ContextAccess::of(*context).analysis = std::move(analysis);
  }
  return d;
}

}  // namespace meshemd
