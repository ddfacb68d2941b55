#include "meshemd/operations/filter.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "centred.h"
#include "meshemd/decompose/emd.h"
#include "meshemd/decompose/fpmd.h"
#include "meshemd/denoise/features.h"
#include "meshemd/errors.h"
#include "meshemd/filter/feature_filter.h"
#include "meshemd/filter/filter.h"
#include "meshemd/operators/signal.h"
#include "meshemd/operators/surface_operators.h"
#include "shared_parameters.h"

namespace meshemd {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string text(double x) { return number_text(x); }
Parameter spec(std::string name, ValueKind kind, std::string help, std::string default_text, double min = -kInf,
               double max = kInf, bool min_open = false, bool max_open = false) {
  return number_parameter(std::move(name), kind, std::move(help), std::move(default_text), min, max, min_open,
                          max_open);
}
Parameter choice(std::string name, std::string help, std::vector<std::string> choices, std::string default_text) {
  return choice_parameter(std::move(name), std::move(help), std::move(choices), std::move(default_text));
}

// Every decomposition parameter's value: given, or the default.
struct Settings {
  std::string method = "emd";
  EmdOptions emd;
  FeatureFilterOptions fpmd_filter;  // FPMD's options, the features held and the reconstruction's
  std::string features = "auto";
  std::vector<int> given_features;
  ReconstructionTarget target = ReconstructionTarget::Delta;
};

const std::vector<std::pair<std::string, FpmdSignal>> kSignals{{"original", FpmdSignal::Original},
                                                               {"level", FpmdSignal::Level}};

template <class T>
const char* name_of(const std::vector<std::pair<std::string, T>>& names, const T& value) {
  for (const auto& [n, v] : names)
    if (v == value) return n.c_str();
  return "";
}

}  // namespace

const std::vector<Parameter>& decomposition_parameters() {
  static const std::vector<Parameter> p = [] {
    const FeatureFilterOptions f;
    const FpmdOptions& fp = f.fpmd;
    std::vector<Parameter> v{
        choice("method",
               "emd: EMD of the signal s (Algorithm 1); fpmd: its feature-preserving decomposition "
               "(Algorithm 2), the sharp features held in filters (docs/filters.md); coords: EMD of x, y, z "
               "(ref. [34])",
               {"emd", "fpmd", "coords"}, "emd"),
        spec("t", ValueKind::Real, "fpmd: t, extremum fraction of the k-ring", text(fp.t), 0, 1, true),
        spec("tau", ValueKind::Real, "fpmd: τ, feature enforcement of the edge-aware weights (the paper's 0.3 for CAD)",
             text(fp.tau), 0, kInf, true),
        spec("lambda", ValueKind::Real, "fpmd: λ, weight of the feature soft constraints", text(fp.lambda), 0, 1e12),
        choice("feature_target",
               "fpmd: what the feature soft constraints pull towards: original (g, Eq. 15) or level (r_{k-1})",
               {"original", "level"}, name_of(kSignals, fp.feature_target)),
        choice("sigma_signal", "fpmd: where σ_s of the weights (Eq. 13-14) comes from: original (g) or level (r_{k-1})",
               {"original", "level"}, name_of(kSignals, fp.sigma_signal)),
        choice("difference_signal",
               "fpmd: where the weights' differences (Eq. 13-14) come from: level (r_{k-1}) or original (g)",
               {"original", "level"}, name_of(kSignals, fp.difference_signal)),
        choice("coupling",
               "fpmd: separate (0 between feature and non-feature vertices in both rows) or one-sided (Eq. 13)",
               {"separate", "one-sided"}, feature_coupling_name(fp.coupling)),
        choice("ring_features", "fpmd: whether feature vertices count in the k-rings of the extremum test: out or in",
               {"out", "in"}, fp.features_in_rings ? "in" : "out"),
        choice("sigma_ring", "fpmd: σ_s over the whole 1-ring (all) or over the neighbours the row weighs (coupled)",
               {"all", "coupled"}, fp.sigma_over_coupled ? "coupled" : "all"),
        spec("weight_floor", ValueKind::Real, "fpmd: lower bound of the edge-aware weights (0: none)",
             text(fp.weight_floor), 0, 1),
        [] {
          Parameter p =
              choice("features", "fpmd: auto (detected), none, or the feature vertices", {"auto", "none"}, "auto");
          p.also_indices = true;
          return p;
        }(),
        spec("hold_rings", ValueKind::Integer, "fpmd: the features and this many rings around them are held in filters",
             text(f.hold_rings), 0, 10),
        spec("held_weight", ValueKind::Real, "fpmd: weight of the held positions (in place of μ)", text(f.held_weight),
             0, kMaxPositionWeight, true),
        spec("taper", ValueKind::Real,
             "fpmd: the gains fade to 1 over this many mean edge lengths towards the held "
             "vertices",
             text(f.taper), 0, 1e6),
    };
    std::vector<Parameter> sifting =
        detail::emd_parameters("Number of IMFs (emd, coords; up to 20) or detail levels (fpmd; up to 10)");
    sifting[1].help += " (emd, coords)";
    sifting[2].help += " (emd, coords)";
    v.insert(v.begin() + 1, sifting.begin(), sifting.end());
    const std::vector<Parameter> rec = detail::reconstruction_parameters();
    v.insert(v.end(), rec.begin(), rec.end());
    return v;
  }();
  return p;
}

const std::vector<Parameter>& filter_parameters() {
  static const std::vector<Parameter> p = [] {
    std::string presets;
    for (const std::string& n : preset_names()) presets += (presets.empty() ? "" : ", ") + n;
    Parameter gains = spec("gains", ValueKind::Reals, "Gains of IMF 1..K, e.g. 1,2.5,1 (each given: one result)", "");
    gains.repeatable = true;
    Parameter preset = choice("preset", "A named gain tuple (Fig. 9; each given: one result)", preset_names(), "");
    preset.repeatable = true;
    return std::vector<Parameter>{
        gains,
        preset,
        spec("region_vertices", ValueKind::Indices, "Region: these vertices get the filter, the rest outside_gains",
             ""),
        spec("region_sphere", ValueKind::Reals, "Region: the ball cx,cy,cz,r", ""),
        spec("region_weights", ValueKind::Reals, "Region: one weight in [0, 1] per vertex", ""),
        spec("outside_gains", ValueKind::Reals, "Gains outside the region", "all 1"),
        choice("outside_preset", "A named gain tuple outside the region", preset_names(), ""),
        spec("blend_width", ValueKind::Real, "Width of the smooth blend at the region's edge, in mean edge lengths",
             "5", 0, 1e6),
        choice("laplacian_target",
               "The reconstruction's Laplacian target for these filters (default: the decomposition's)",
               {"delta", "paper"}, ""),
    };
  }();
  return p;
}

struct DecomposedSurface::Impl {
  Mesh input;  // as given
  Mesh mesh;   // centred (centred.h): what every step works on
  Eigen::RowVector3d offset{};
  Eigen::MatrixXd back(Eigen::MatrixXd V) const { return detail::moved_back(std::move(V), input.V, offset); }
  Settings s;
  std::unique_ptr<SurfaceOperators> ops;
  Eigen::VectorXd signal;
  Decomposition decomposition;
  CoordinateDecomposition coordinates;
  DecompositionContext context;
  std::vector<int> features;
  std::unique_ptr<FeatureFilter> held;                  // fpmd
  mutable std::unique_ptr<SurfaceReconstructor> plain;  // emd: made on first use
  std::vector<std::pair<std::string, std::string>> settings;

  const SurfaceReconstructor& reconstructor() const {
    if (held) return held->reconstructor();
    if (s.method == "coords") throw InvalidInput("method coords rebuilds nothing: it decomposes x, y and z");
    if (!plain) plain = std::make_unique<SurfaceReconstructor>(mesh, *ops, s.fpmd_filter.reconstruction, &context);
    return *plain;
  }
};

DecomposedSurface::DecomposedSurface(Mesh mesh, const Arguments& args, const DecompositionProgress& progress)
    : impl_(std::make_unique<Impl>()) {
  const std::vector<Parameter>& params = decomposition_parameters();
  check_arguments(params, args);
  validate_mesh(mesh);
  Impl& m = *impl_;
  detail::require_bounded_valence(mesh);
  {
    detail::Centred c = detail::centred(mesh);
    m.mesh = std::move(c.mesh);
    m.offset = c.offset;
    m.input = std::move(mesh);
  }
  Settings& s = m.s;
  FpmdOptions& fp = s.fpmd_filter.fpmd;
  ReconstructionOptions& ro = s.fpmd_filter.reconstruction;
  for (const Argument& a : args) {
    const Parameter& p = find_parameter(params, a.name);
    const Value& v = a.value;
    const std::string& n = p.name;
    if (n == "method") s.method = choice_value(p, v);
    if (detail::apply_emd_argument(p, v, s.emd) || detail::apply_reconstruction_argument(p, v, ro, s.target)) continue;
    if (n == "t") fp.t = real_value(p, v);
    if (n == "tau") fp.tau = real_value(p, v);
    if (n == "lambda") fp.lambda = real_value(p, v);
    if (n == "feature_target") fp.feature_target = parse_fpmd_signal(choice_value(p, v));
    if (n == "sigma_signal") fp.sigma_signal = parse_fpmd_signal(choice_value(p, v));
    if (n == "difference_signal") fp.difference_signal = parse_fpmd_signal(choice_value(p, v));
    if (n == "coupling") fp.coupling = parse_feature_coupling(choice_value(p, v));
    if (n == "ring_features") fp.features_in_rings = choice_value(p, v) == "in";
    if (n == "sigma_ring") fp.sigma_over_coupled = choice_value(p, v) == "coupled";
    if (n == "weight_floor") fp.weight_floor = real_value(p, v);
    if (n == "features") {
      if (std::holds_alternative<std::vector<int>>(v)) {
        s.given_features = indices_value(p, v);
        for (int i : s.given_features)
          if (i < 0 || i >= m.mesh.num_vertices())
            throw InvalidArgument(n, "vertex " + std::to_string(i) + " is out of range for " +
                                         std::to_string(m.mesh.num_vertices()) + " vertices");
        s.features = "given";
      } else {
        s.features = choice_value(p, v);
      }
    }
    if (n == "hold_rings") s.fpmd_filter.hold_rings = static_cast<int>(integer_value(p, v));
    if (n == "held_weight") s.fpmd_filter.held_weight = real_value(p, v);
    if (n == "taper") s.fpmd_filter.taper = real_value(p, v);
  }
  if (s.method == "fpmd" && s.emd.levels > FpmdOptions::kMaxLevels)
    throw InvalidArgument("levels", "must be a whole number from 1 to " + std::to_string(FpmdOptions::kMaxLevels) +
                                        " for method fpmd (its level k works on the k-ring), not " +
                                        std::to_string(s.emd.levels));
  fp.levels = s.emd.levels;
  if (const std::string why = s.fpmd_filter.validate(); !why.empty()) throw InvalidInput(why);  // (checked above)
  auto note = [&](const std::string& stage) {
    if (progress) progress(stage, 0, 0, 0);
  };
  note("operators");
  m.ops = std::make_unique<SurfaceOperators>(build_surface_operators(m.mesh));
  const EmdProgress emd_progress =
      progress ? EmdProgress([&](int k, int j, double sd) { progress("emd", k, j, sd); }) : EmdProgress();
  if (s.method == "coords") {
    note("emd");
    m.coordinates = emd_coordinates(*m.ops, m.mesh.V, s.emd, emd_progress);
  } else {
    note("signal");
    SignalOptions so;
    so.boundary_rows = ro.boundary_rows;
    m.signal = mean_curvature_signal(*m.ops, m.mesh.V, so);
    if (s.method == "emd") {
      note("emd");
      m.decomposition = emd(*m.ops, m.signal, s.emd, emd_progress, &m.context);
    } else {
      note("features");
      m.features = s.features == "auto"   ? detect_features(m.mesh, m.ops->topology)
                   : s.features == "none" ? std::vector<int>{}
                                          : s.given_features;
      note("fpmd");
      const FpmdProgress fpmd_progress =
          progress ? FpmdProgress([&](int k, int mx, int) { progress("fpmd", k, 1, mx); }) : FpmdProgress();
      m.held = std::make_unique<FeatureFilter>(m.mesh, *m.ops, m.features, s.fpmd_filter, fpmd_progress);
      m.decomposition = m.held->decomposition();
    }
  }
  // What ran, by name.
  auto& out = m.settings;
  out = {{"method", s.method}, {"levels", std::to_string(s.emd.levels)}};
  if (s.method != "fpmd")
    out.insert(out.end(), {{"sd", text(s.emd.sd_threshold)}, {"max_sift", std::to_string(s.emd.max_sift)}});
  if (s.method == "fpmd")
    out.insert(out.end(), {{"t", text(fp.t)},
                           {"tau", text(fp.tau)},
                           {"lambda", text(fp.lambda)},
                           {"feature_target", fpmd_signal_name(fp.feature_target)},
                           {"sigma_signal", fpmd_signal_name(fp.sigma_signal)},
                           {"difference_signal", fpmd_signal_name(fp.difference_signal)},
                           {"coupling", feature_coupling_name(fp.coupling)},
                           {"ring_features", fp.features_in_rings ? "in" : "out"},
                           {"sigma_ring", fp.sigma_over_coupled ? "coupled" : "all"},
                           {"weight_floor", text(fp.weight_floor)},
                           {"features", s.features},
                           {"hold_rings", std::to_string(s.fpmd_filter.hold_rings)},
                           {"held_weight", text(s.fpmd_filter.held_weight)},
                           {"taper", text(s.fpmd_filter.taper)}});
  if (s.method != "coords") {
    const auto rec = detail::reconstruction_settings(ro, s.target);
    out.insert(out.end(), rec.begin(), rec.end());
  }
}

DecomposedSurface::~DecomposedSurface() = default;
DecomposedSurface::DecomposedSurface(DecomposedSurface&&) noexcept = default;
DecomposedSurface& DecomposedSurface::operator=(DecomposedSurface&&) noexcept = default;

const Mesh& DecomposedSurface::mesh() const { return impl_->input; }
const std::string& DecomposedSurface::method() const { return impl_->s.method; }
int DecomposedSurface::levels() const { return impl_->s.emd.levels; }
const Eigen::VectorXd& DecomposedSurface::signal() const {
  if (impl_->s.method == "coords") throw InvalidInput("method coords has no signal: it decomposes x, y and z");
  return impl_->signal;
}
const Decomposition& DecomposedSurface::decomposition() const {
  if (impl_->s.method == "coords")
    throw InvalidInput("method coords has no decomposition of the signal: it decomposes x, y and z");
  return impl_->decomposition;
}
const CoordinateDecomposition& DecomposedSurface::coordinates() const {
  if (impl_->s.method != "coords") throw InvalidInput("only method coords decomposes x, y and z");
  return impl_->coordinates;
}
const std::vector<int>& DecomposedSurface::features() const { return impl_->features; }
const std::vector<int>& DecomposedSurface::held_vertices() const {
  static const std::vector<int> none;
  return impl_->held ? impl_->held->held_vertices() : none;
}
double DecomposedSurface::mean_edge_length() const { return impl_->ops->mean_edge_length; }
const std::vector<std::pair<std::string, std::string>>& DecomposedSurface::settings() const { return impl_->settings; }
const SurfaceReconstructor& DecomposedSurface::reconstructor() const { return impl_->reconstructor(); }
const Eigen::RowVector3d& DecomposedSurface::offset() const { return impl_->offset; }
std::int64_t DecomposedSurface::factorizations() const {
  if (impl_->held) return impl_->held->reconstructor().factorizations();
  return impl_->plain ? impl_->plain->factorizations() : 0;
}

Eigen::MatrixXd DecomposedSurface::reconstruct(const Eigen::VectorXd& signal,
                                               std::optional<ReconstructionTarget> target) const {
  const Impl& m = *impl_;
  if (signal.size() != m.mesh.num_vertices())
    throw InvalidInput("the signal needs one value per vertex (" + std::to_string(m.mesh.num_vertices()) + ")");
  if (!signal.allFinite()) throw InvalidInput("the signal contains NaN or Inf");
  return m.back(m.reconstructor().reconstruct(signal, target.value_or(m.s.target)));
}

std::vector<std::pair<std::string, std::pair<Eigen::MatrixXd, Eigen::VectorXd>>> DecomposedSurface::level_meshes()
    const {
  const Impl& m = *impl_;
  std::vector<std::pair<std::string, std::pair<Eigen::MatrixXd, Eigen::VectorXd>>> out;
  if (m.s.method == "coords") {
    const int K = m.coordinates.levels();
    const Eigen::MatrixXd R = coordinate_residue(m.coordinates, K);
    for (int k = 1; k <= K; ++k) {
      Eigen::MatrixXd V = R;
      for (int c = 0; c < 3; ++c)
        V.col(c) += m.coordinates.axis[static_cast<size_t>(c)].imfs[static_cast<size_t>(k - 1)];
      out.push_back({"imf" + std::to_string(k), {m.back(V), Eigen::VectorXd()}});
    }
    out.push_back({"residue", {m.back(R), Eigen::VectorXd()}});
    return out;
  }
  const Decomposition& d = m.decomposition;
  for (size_t k = 0; k < d.imfs.size(); ++k) {
    const Eigen::VectorXd s = d.imfs[k] + d.residue;
    out.push_back({"imf" + std::to_string(k + 1), {reconstruct(s), s}});
  }
  out.push_back({"residue", {reconstruct(d.residue), d.residue}});
  return out;
}

std::vector<FilterResult> DecomposedSurface::filter(const Arguments& args) const {
  const Impl& m = *impl_;
  const std::vector<Parameter>& params = filter_parameters();
  check_arguments(params, args);
  const int K = m.s.emd.levels;
  auto gains_of = [&](const Argument& a) {
    const Parameter& p = find_parameter(params, a.name);
    if (p.kind == ValueKind::Choice) return preset_gains(choice_value(p, a.value), K);
    std::vector<double> g = reals_value(p, a.value);
    if (g.size() != static_cast<size_t>(K))
      throw InvalidArgument(
          p.name, std::to_string(g.size()) + " gains for levels " + std::to_string(K) + " (give one gain per IMF)");
    for (double x : g)
      if (std::abs(x) > 1e6) throw InvalidArgument(p.name, "gains must be within +-1e6, not " + text(x));
    return g;
  };
  std::vector<std::pair<std::string, std::vector<double>>> filters;
  std::vector<double> outside(static_cast<size_t>(K), 1.0);
  std::optional<ReconstructionTarget> target;
  double blend = 5;
  const Argument *vertices = nullptr, *sphere = nullptr, *weights_arg = nullptr;
  for (const Argument& a : args) {
    const Parameter& p = find_parameter(params, a.name);
    if (a.name == "gains" || a.name == "preset")
      filters.push_back({std::holds_alternative<std::string>(a.value) ? std::get<std::string>(a.value) : [&] {
                           std::string t;
                           for (double x : reals_value(p, a.value)) {
                             if (!t.empty()) t += ',';
                             t += text(x);
                           }
                           return t;
                         }(),
                         gains_of(a)});
    if (a.name == "outside_gains" || a.name == "outside_preset") outside = gains_of(a);
    if (a.name == "laplacian_target") target = parse_reconstruction_target(choice_value(p, a.value));
    if (a.name == "blend_width") blend = real_value(p, a.value);
    if (a.name == "region_vertices") vertices = &a;
    if (a.name == "region_sphere") sphere = &a;
    if (a.name == "region_weights") weights_arg = &a;
  }
  if (filters.empty()) throw InvalidArgument("gains", "is missing: give gains or a preset");
  if (find_argument(args, "outside_gains") && find_argument(args, "outside_preset"))
    throw InvalidArgument("outside_preset", "is given with outside_gains: give one of them");
  const int regions = (vertices != nullptr) + (sphere != nullptr) + (weights_arg != nullptr);
  if (regions > 1)
    throw InvalidArgument(vertices ? "region_vertices" : "region_sphere",
                          "is one of several regions: give one of region_vertices, region_sphere, region_weights");
  if (regions == 0 && (find_argument(args, "outside_gains") || find_argument(args, "outside_preset")))
    throw InvalidArgument(find_argument(args, "outside_gains") ? "outside_gains" : "outside_preset",
                          "needs a region (region_vertices, region_sphere or region_weights)");
  const int n = m.mesh.num_vertices();
  Eigen::VectorXd w;
  if (regions == 1) {
    const double width = blend * m.ops->mean_edge_length;
    if (vertices) {
      const std::vector<int> list = indices_value(find_parameter(params, "region_vertices"), vertices->value);
      if (list.empty()) throw InvalidArgument("region_vertices", "is empty");
      for (int i : list)
        if (i < 0 || i >= n)
          throw InvalidArgument("region_vertices", "vertex " + std::to_string(i) + " is out of range for " +
                                                       std::to_string(n) + " vertices");
      w = region_weights_vertices(m.mesh, m.ops->topology, list, width);
    } else if (sphere) {
      const std::vector<double> b = reals_value(find_parameter(params, "region_sphere"), sphere->value);
      if (b.size() != 4 || !(b[3] > 0))
        throw InvalidArgument("region_sphere", "takes cx,cy,cz,r: four finite numbers with a radius r > 0");
      const Eigen::RowVector3d c = Eigen::RowVector3d(b[0], b[1], b[2]) - m.offset;  // (centred)
      if (!((m.mesh.V.rowwise() - c).rowwise().norm().array() <= b[3]).any())
        throw InvalidArgument("region_sphere", "holds no vertex of the mesh");
      w = region_weights_sphere(m.mesh, c.transpose(), b[3], width);
    } else {
      const std::vector<double> x = reals_value(find_parameter(params, "region_weights"), weights_arg->value);
      if (x.size() != static_cast<size_t>(n))
        throw InvalidArgument("region_weights",
                              "has " + std::to_string(x.size()) + " values for " + std::to_string(n) + " vertices");
      for (double y : x)
        if (!(y >= 0 && y <= 1)) throw InvalidArgument("region_weights", "values must be in [0, 1], not " + text(y));
      w = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
      if (!(w.maxCoeff() > 0)) throw InvalidArgument("region_weights", "are all 0: the region holds no vertex");
    }
    if (vertices && !(w.maxCoeff() > 0)) throw InvalidArgument("region_vertices", "holds no vertex");
  }
  std::vector<FilterResult> results;
  for (const auto& [name, g] : filters) {
    FilterResult r;
    r.name = name;
    r.gains = g;
    if (m.s.method == "coords") {
      r.V = regions ? apply_local_gains(m.coordinates, blend_gains(w, g, outside)) : apply_gains(m.coordinates, g);
    } else if (m.held) {
      const Eigen::MatrixXd G = regions ? blend_gains(w, g, outside) : blend_gains(Eigen::VectorXd::Ones(n), g, g);
      r.V = m.held->apply_local(G, target.value_or(m.s.target));
      r.signal = apply_local_gains(m.decomposition, m.held->shared_gains(G));
      r.cg_iterations = m.held->reconstructor().last_stats().cg_iterations;
    } else {
      r.signal =
          regions ? apply_local_gains(m.decomposition, blend_gains(w, g, outside)) : apply_gains(m.decomposition, g);
      r.V = m.reconstructor().reconstruct(r.signal, target.value_or(m.s.target));
      r.cg_iterations = m.reconstructor().last_stats().cg_iterations;
    }
    r.mean_displacement = (r.V - m.mesh.V).rowwise().norm().mean() / m.ops->mean_edge_length;
    r.V = m.back(std::move(r.V));
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace meshemd
