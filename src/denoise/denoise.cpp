#include "meshemd/denoise/denoise.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "linalg/sparse_cholesky.h"
#include "meshemd/errors.h"
#include "meshemd/operators/signal.h"
#include "meshemd/operators/surface_operators.h"
#include "meshemd/operators/vertex_normals.h"
#include "util/execution.h"

namespace meshemd {

namespace {

// The range width the vertex update filters `mesh`'s normals with (VertexUpdateOptions).
double vertex_update_width(const Mesh& mesh, const MeshTopology& t, const VertexUpdateOptions& o) {
  return o.sigma_scale > 0 ? std::clamp(o.sigma_scale * median_normal_difference(mesh, t),
                                        std::min(o.sigma_floor, o.normal_sigma), o.normal_sigma)
                           : o.normal_sigma;
}

// Marks `features` in `flags` (one per vertex); throws InvalidInput for an index out of range.
void mark_features(const std::vector<int>& features, std::vector<char>& flags) {
  for (int v : features) {
    if (v < 0 || static_cast<size_t>(v) >= flags.size())
      throw InvalidInput("feature vertex " + std::to_string(v) + " is out of range");
    flags[static_cast<size_t>(v)] = 1;
  }
}

}  // namespace

std::string VertexUpdateOptions::validate() const {
  if (iterations < 0 || iterations > 1000) return "vertex_update.iterations must be from 0 to 1000";
  if (normal_iterations < 0 || normal_iterations > 1000)
    return "vertex_update.normal_iterations must be from 0 to 1000";
  if (!(normal_sigma > 0) || !std::isfinite(normal_sigma))
    return "vertex_update.normal_sigma must be a finite number > 0";
  if (!(sigma_scale >= 0) || !std::isfinite(sigma_scale))
    return "vertex_update.sigma_scale must be a finite number >= 0";
  if (!(sigma_floor > 0) || !std::isfinite(sigma_floor)) return "vertex_update.sigma_floor must be a finite number > 0";
  if (guide_iterations < 0 || guide_iterations > 1000) return "vertex_update.guide_iterations must be from 0 to 1000";
  return {};
}

std::string TangentialOptions::validate() const {
  if (iterations < 0 || iterations > 1000) return "tangential.iterations must be from 0 to 1000";
  if (!(step > 0 && step <= 1)) return "tangential.step must be a number in (0, 1]";
  if (!(max_move > 0) || !std::isfinite(max_move) || max_move > 1e3)
    return "tangential.max_move must be a number > 0 and at most 1000";
  return {};
}

std::string NoiseBoundOptions::validate() const {
  if (!(sigma >= 0) || !std::isfinite(sigma) || sigma > 1e3)
    return "noise_bound.sigma must be a number from 0 to 1000 (mean edge lengths)";
  if (!(factor > 0) || !std::isfinite(factor) || factor > 1e3)
    return "noise_bound.factor must be a number > 0 and at most 1000";
  if (!(vertex_factor > 0) || !std::isfinite(vertex_factor) || vertex_factor > 1e3)
    return "noise_bound.vertex_factor must be a number > 0 and at most 1000";
  return level.validate();
}

std::string DenoiseOptions::validate() const {
  for (const std::string& w :
       {fpmd.validate(), reconstruction.validate(), feature_options.validate(), vertex_update.validate(),
        tangential.validate(), noise_bound.validate(), detail_gate.validate()})
    if (!w.empty()) return w;
  if (passes < 1 || passes > 10) return "passes must be from 1 to 10";
  if (high_noise_passes < 0 || high_noise_passes > 10) return "high_noise_passes must be from 0 to 10";
  if (!(high_noise_sigma >= 0) || !std::isfinite(high_noise_sigma))
    return "high_noise_sigma must be a finite number >= 0";
  return {};
}

DenoiseOptions paper_pipeline(DenoiseOptions o) {
  o.vertex_update.iterations = 0;
  o.tangential.iterations = 0;
  o.detail_gate.enabled = false;
  o.high_noise_passes = 0;
  return o;
}

DenoiseOptions denoise_preset(DenoisePreset p) {
  DenoiseOptions o;
  if (p == DenoisePreset::Flat || p == DenoisePreset::Scan) o.fpmd = level_everywhere(o.fpmd);
  if (p == DenoisePreset::Flat) {
    o.high_noise_passes = 0;  // the octahedron's Ev at K = 0.3 rose (docs/denoise.md)
    o.fpmd.tau = 0.3;         // τ 0.6 measured no better on the planar models (docs/denoise.md)
    o.vertex_update.normal_iterations = 80;
    o.vertex_update.normal_sigma = 0.3;
    o.vertex_update.iterations = 80;
    o.vertex_update.sigma_scale = 0;  // fixed width: the adaptive one, measured, no better here
  }
  if (p == DenoisePreset::Scan) {
    o.vertex_update.sigma_scale = 0;
    o.features = FeatureSource::None;
    o.fpmd.tau = 0.3;
    o.reconstruction.mu = 3.0;  // bunny00's best; no one μ suits organic meshes (docs/denoise.md)
    o.vertex_update.iterations = 5;
    o.vertex_update.normal_iterations = 2;
    o.detail_gate.enabled = true;  // docs/denoise.md, "The detail gate"
  }
  return o;
}

DenoisePreset parse_denoise_preset(const std::string& name) {
  if (name == "cad") return DenoisePreset::Cad;
  if (name == "flat") return DenoisePreset::Flat;
  if (name == "scan") return DenoisePreset::Scan;
  throw InvalidInput("unknown denoise preset '" + name + "' (cad, flat or scan)");
}

const char* preset_name(DenoisePreset p) {
  switch (p) {
    case DenoisePreset::Flat:
      return "flat";
    case DenoisePreset::Scan:
      return "scan";
    case DenoisePreset::Cad:
      break;
  }
  return "cad";
}

namespace {

// Vertex normals from face normals N (area-weighted), then the feature-aware 1-ring average.
Eigen::MatrixXd updated_normals(const Mesh& m, const MeshTopology& t, const Eigen::MatrixXd& N,
                                const std::vector<char>& is_feature) {
  const int n = m.num_vertices();
  Eigen::MatrixXd vn = Eigen::MatrixXd::Zero(n, 3);
  Eigen::VectorXd area = Eigen::VectorXd::Zero(n);
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    for (int k = 0; k < 3; ++k) {
      vn.row(m.F(f, k)) += A * N.row(f);
      area[m.F(f, k)] += A / 3;
    }
  }
  for (int i = 0; i < n; ++i) {
    const double l = vn.row(i).norm();
    if (l > 0) vn.row(i) /= l;
  }
  Eigen::MatrixXd out(n, 3);
  for (int i = 0; i < n; ++i) {
    Eigen::RowVector3d s = area[i] * vn.row(i);
    const bool fi = is_feature[static_cast<size_t>(i)];
    for (int j : t.neighbors(i))
      if (!fi || is_feature[static_cast<size_t>(j)]) s += area[j] * vn.row(j);
    const double l = s.norm();
    out.row(i) = l > 0 ? Eigen::RowVector3d(s / l) : vn.row(i);
  }
  return out;
}

// The noise bound. No vertex may move further than vertex_factor x sigma, and the whole move at
// most factor x sigma in root mean square. Gaussian noise moves hardly
// any vertex beyond 6 sigma. When only a few vertices (at most 1 %) of the pipeline's move D went
// further, they are artefacts: they are held there, and the RMS bound then scales the rest (s x D
// with each vertex held, s the largest scale in (0, 1] that meets it, by bisection: the RMS grows
// with s), so that they do not pull the whole result back. When more went further, the move as a
// whole is too large: it is scaled to the RMS bound, which keeps a smooth move smooth (holding
// the 13 % of clean lion's vertices that went further instead roughened it from 0.5 to 1.2
// degrees), and any vertex still beyond the largest move is held there (docs/denoise.md).
void apply_noise_bound(const Mesh& noisy, const std::function<const NoiseLevel&()>& measured, double h,
                       const DenoiseOptions& o, DenoiseResult& res) {
  if (noisy.num_vertices() == 0 || !(h > 0)) return;
  Eigen::MatrixXd D = res.mesh.V - noisy.V;
  const Eigen::VectorXd len = D.rowwise().norm();
  const auto n = static_cast<double>(len.size());
  res.moved = std::sqrt(len.squaredNorm() / n) / h;
  const NoiseBoundOptions& nb = o.noise_bound;
  if (nb.source == NoiseBound::None) return;
  if (nb.source == NoiseBound::Given) {
    res.noise_sigma = nb.sigma;
  } else {
    const NoiseLevel& level = measured();
    res.noise_measured = level.measured;
    if (level.measured < nb.min_measured) {  // an estimate not to trust: nothing moves
      res.noise_unmeasurable = true;
      res.mesh.V = noisy.V;
      res.kept = 0;
      return;
    }
    res.noise_sigma = level.sigma;
  }
  res.noise_bound_applied = true;
  const double largest = nb.vertex_factor * res.noise_sigma * h;
  const double bound = nb.factor * res.noise_sigma;
  auto rms = [&](double s) {  // of s x D, each vertex held at `largest`
    double sum = 0;
    for (Eigen::Index i = 0; i < len.size(); ++i) {
      const double l = std::min(s * len[i], largest);
      sum += l * l;
    }
    return std::sqrt(sum / n) / h;
  };
  const auto beyond = static_cast<double>((len.array() > largest).count());
  double s = 1;
  if (beyond > 0.01 * n) {
    if (res.moved > bound) s = bound / res.moved;
  } else if (rms(1) > bound) {
    double lo = 0, hi = 1;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (rms(mid) > bound ? hi : lo) = mid;
    }
    s = lo;
  }
  for (Eigen::Index i = 0; i < len.size(); ++i) {
    const double l = s * len[i];
    if (l > largest) ++res.held_vertices;
    D.row(i) *= l > largest ? largest / len[i] : s;
  }
  if (res.held_vertices == 0 && s == 1) return;
  res.mesh.V = noisy.V + D;
  res.kept = res.moved > 0 ? rms(s) / res.moved : 1.0;
}

}  // namespace

DenoiseResult denoise_fpmd(const Mesh& noisy, const DenoiseOptions& o, const std::vector<int>& given) {
  if (const std::string why = o.validate(); !why.empty()) throw InvalidInput(why);
  const detail::ExecutionScope execution(o.execution);
  validate_mesh(noisy);
  DenoiseResult res;
  res.mesh = noisy;
  if (o.features == FeatureSource::Given) res.features = given;
  std::vector<char> is_feature(static_cast<size_t>(noisy.num_vertices()), 0);
  mark_features(res.features, is_feature);
  MeshTopology topology;            // of the first pass, for the bound and the relaxation (the faces never change)
  std::optional<NoiseLevel> level;  // the input's noise, measured once where a step needs it
  auto measured = [&]() -> const NoiseLevel& {
    if (!level) level = estimate_noise_level(noisy, topology, o.noise_bound.level);
    return *level;
  };
  int passes = o.passes;
  bool redetect = o.redetect_features;
  for (int pass = 0; pass < passes; ++pass) {
    const SurfaceOperators ops = build_surface_operators(res.mesh);
    if (pass == 0) {
      topology = ops.topology;
      if (o.high_noise_passes > 0 && o.features != FeatureSource::None) {
        const double sigma = o.noise_bound.source == NoiseBound::Given ? o.noise_bound.sigma : measured().sigma;
        if (sigma >= o.high_noise_sigma) {
          passes += o.high_noise_passes;
          redetect = true;
        }
      }
    }
    // Filtered face normals: for the feature detector and the normal update. (Later passes
    // re-detect also when the first pass's features were given: the CLI and Python hand the
    // automatic preset's detection over as given.)
    const bool detect = o.features != FeatureSource::None &&
                        ((pass == 0 && o.features == FeatureSource::Auto) || (pass > 0 && redetect));
    const bool need_filtered = o.update_normals || detect;
    const Eigen::MatrixXd Nf = need_filtered
                                   ? filtered_face_normals(res.mesh, ops.topology, o.feature_options.normal_iterations,
                                                           o.feature_options.normal_sigma)
                                   : Eigen::MatrixXd();
    if (detect) {
      res.features = o.feature_options.method == FeatureMethod::Voting
                         ? voting_features(res.mesh, ops.topology, Nf, o.feature_options)
                         : detect_features(res.mesh, ops.topology, o.feature_options);
      std::fill(is_feature.begin(), is_feature.end(), 0);
      mark_features(res.features, is_feature);
    }
    SignalOptions so;
    so.boundary_rows = o.reconstruction.boundary_rows;
    const Eigen::VectorXd s = mean_curvature_signal(ops, res.mesh.V, so);
    DecompositionContext context;
    res.decomposition = fpmd(ops, s, res.features, o.fpmd, {}, &context);
    const SurfaceReconstructor rec(res.mesh, ops, o.reconstruction, &context);
    const Eigen::VectorXd& r = res.decomposition.residue;
    // n': the feature-aware update of the filtered normals (or the mesh's normals).
    const Eigen::MatrixXd N = o.update_normals ? updated_normals(res.mesh, ops.topology, Nf, is_feature) : ops.normals;
    // paper: d' = r n'.  delta: d' = Delta(v) - s n + r n' (the tangential part of the noisy
    // Laplacian kept, its normal part replaced; with n' = n this is Delta(v) + (r - s) n).
    Eigen::MatrixXd targets = N.array().colwise() * r.array();
    if (o.target == ReconstructionTarget::Delta)
      targets += laplacian_vectors(ops, res.mesh.V, o.reconstruction.boundary_rows) -
                 (ops.normals.array().colwise() * s.array()).matrix();
    res.mesh.V = rec.solve_targets(targets);
    const VertexUpdateOptions& vu = o.vertex_update;
    if (vu.iterations > 0) {
      const double sigma = vertex_update_width(res.mesh, ops.topology, vu);
      res.vertex_update_sigma = sigma;
      const Eigen::MatrixXd Nv =
          vu.normals == VertexUpdateNormals::Guided
              ? guided_face_normals(res.mesh, ops.topology, face_normals(noisy),
                                    filtered_face_normals(res.mesh, ops.topology, vu.guide_iterations, sigma),
                                    vu.normal_iterations, sigma)
              : filtered_face_normals(res.mesh, ops.topology, vu.normal_iterations, sigma);
      fit_vertices_to_normals(res.mesh, ops.topology, Nv, vu.iterations);
    }
  }
  res.passes = passes;
  const double h = mean_edge_length(noisy, topology);  // the noisy mesh's: the faces never change
  apply_noise_bound(noisy, measured, h, o, res);
  if (o.tangential.iterations > 0 && res.kept > 0) {
    // After the bound, which measures the move across the surface: the relaxation slides the
    // vertices along it, by the share of the move the bound kept (none on a clean mesh), each by
    // at most a few noise sigmas.
    const double sigma = res.noise_bound_applied ? res.noise_sigma : measured().sigma;
    const double cap = o.tangential.max_move * sigma * h;
    if (cap > 0) {
      const Eigen::MatrixXd before = res.mesh.V;
      relax_tangentially(res.mesh, topology, o.tangential.iterations, o.tangential.step, is_feature, cap);
      if (res.kept < 1) res.mesh.V = before + res.kept * (res.mesh.V - before);
    }
  }
  if (o.detail_gate.enabled) {
    // Last: the whole move is judged, and each vertex takes back the share that removed detail.
    const Eigen::VectorXd w = detail_share(noisy, res.mesh, topology, o.detail_gate);
    res.mesh.V += w.asDiagonal() * (noisy.V - res.mesh.V);
    res.detail_taken_back = w.size() ? w.mean() : 0.0;
    res.detail_vertices = static_cast<int>((w.array() > 0.5).count());
  }
  return res;
}

Mesh denoise_bilateral(const Mesh& noisy, const BilateralOptions& o) {
  validate_mesh(noisy);
  if (!(o.sigma_c > 0) || !(o.sigma_s > 0) || !std::isfinite(o.sigma_c) || !std::isfinite(o.sigma_s) ||
      o.iterations < 0 || o.iterations > 1000)
    throw InvalidInput("bilateral: sigma_c and sigma_s must be finite numbers > 0, iterations from 0 to 1000");
  const MeshTopology t = build_topology(noisy);
  const double rho = mean_edge_length(noisy);
  const double sc = o.sigma_c * rho, ss = o.sigma_s * rho, radius = 2 * sc;
  Mesh m = noisy;
  std::vector<int> stamp(static_cast<size_t>(m.num_vertices()), -1), queue;
  for (int it = 0; it < o.iterations; ++it) {
    const Eigen::MatrixXd N = vertex_normals(m);
    Eigen::MatrixXd V = m.V;
    for (int i = 0; i < m.num_vertices(); ++i) {
      // Neighbours within the radius, reached through vertices within the radius.
      double sum = 0, norm = 0;
      queue.assign(1, i);
      stamp[static_cast<size_t>(i)] = i + it * m.num_vertices();
      for (size_t q = 0; q < queue.size(); ++q)
        for (int j : t.neighbors(queue[q])) {
          int& st = stamp[static_cast<size_t>(j)];
          if (st == i + it * m.num_vertices()) continue;
          st = i + it * m.num_vertices();
          const Eigen::RowVector3d d = m.V.row(j) - m.V.row(i);
          const double tdist = d.norm();
          const bool one_ring = q == 0;  // the whole 1-ring always counts
          if (tdist > radius && !one_ring) continue;
          if (tdist <= radius) queue.push_back(j);
          const double h = N.row(i).dot(d);
          const double w = std::exp(-tdist * tdist / (2 * sc * sc)) * std::exp(-h * h / (2 * ss * ss));
          sum += w * h;
          norm += w;
        }
      if (norm > 0) V.row(i) += (sum / norm) * N.row(i);
    }
    m.V = V;
  }
  return m;
}

std::string BilateralNormalOptions::validate() const {
  for (const std::string& w :
       {vertex_update.validate(), tangential.validate(), feature_options.validate(), noise_level.validate()})
    if (!w.empty()) return w;
  return {};
}

BilateralNormalResult denoise_bilateral_normal(const Mesh& noisy, const BilateralNormalOptions& o,
                                               const std::vector<int>& given) {
  if (const std::string why = o.validate(); !why.empty()) throw InvalidInput(why);
  validate_mesh(noisy);
  const MeshTopology t = build_topology(noisy);
  BilateralNormalResult res;
  res.sigma = vertex_update_width(noisy, t, o.vertex_update);
  res.mesh = noisy;
  fit_vertices_to_normals(res.mesh, t, filtered_face_normals(noisy, t, o.vertex_update.normal_iterations, res.sigma),
                          o.vertex_update.iterations);
  if (o.tangential.iterations > 0) {
    // The features denoise_fpmd would hold: detected on the noisy mesh, as in its first pass.
    if (o.features == FeatureSource::Given) res.features = given;
    if (o.features == FeatureSource::Auto) res.features = detect_features(noisy, t, o.feature_options);
    std::vector<char> fixed(static_cast<size_t>(noisy.num_vertices()), 0);
    mark_features(res.features, fixed);
    const NoiseLevel level = estimate_noise_level(noisy, t, o.noise_level);
    const double cap = o.tangential.max_move * level.sigma * level.mean_edge;
    if (cap > 0) relax_tangentially(res.mesh, t, o.tangential.iterations, o.tangential.step, fixed, cap);
  }
  return res;
}

BilateralNormalOptions vertex_update_alone(const DenoiseOptions& o) {
  BilateralNormalOptions bn;
  bn.vertex_update = o.vertex_update;
  bn.tangential = o.tangential;
  bn.noise_level = o.noise_bound.level;
  bn.features = o.features;
  bn.feature_options = o.feature_options;
  return bn;
}

Mesh denoise_laplacian_features(const Mesh& noisy, const std::vector<int>& features, const LaplacianFeatureOptions& o) {
  validate_mesh(noisy);
  if (!(o.feature_weight > 0) || !(o.position_weight > 0)) throw InvalidInput("laplacian: weights must be positive");
  const MeshTopology t = build_topology(noisy);
  const int n = noisy.num_vertices();
  std::vector<Eigen::Triplet<double>> trip;
  for (int i = 0; i < n; ++i) {
    const auto nb = t.neighbors(i);
    trip.emplace_back(i, i, 1.0);
    for (int j : nb) trip.emplace_back(i, j, -1.0 / static_cast<double>(nb.size()));
  }
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(trip.begin(), trip.end());
  Eigen::VectorXd w2 = Eigen::VectorXd::Constant(n, o.position_weight * o.position_weight);
  for (int v : features) {
    if (v < 0 || v >= n) throw InvalidInput("feature vertex " + std::to_string(v) + " is out of range");
    w2[v] = o.feature_weight * o.feature_weight;
  }
  Eigen::SparseMatrix<double> D(n, n);
  D.setIdentity();
  D.diagonal() = w2;
  const Eigen::SparseMatrix<double> A = Eigen::SparseMatrix<double>(L.transpose()) * L + D;
  SparseCholesky solver;
  solver.compute(A);
  Mesh m = noisy;
  m.V = solver.solve(w2.asDiagonal() * noisy.V);
  return m;
}

}  // namespace meshemd
