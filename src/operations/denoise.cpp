#include "meshemd/operations/denoise.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <sstream>

#include "centred.h"
#include "meshemd/operations/filter.h"
#include "meshemd/operators/topology.h"

namespace meshemd {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Config {
  DenoiseOptions d;
  BilateralOptions bilateral;
  LaplacianFeatureOptions laplacian;
  L0Options l0;
};

// One parameter: its declaration, what it sets, and (parameters a preset sets) how to read the
// preset's value for the help.
struct Entry {
  Parameter p;
  std::function<void(Config&, const Value&)> apply;         // null: read by denoise() itself
  std::function<std::string(const DenoiseOptions&)> read;   // the pipeline's parameters
  std::function<std::string(const Config&)> read_baseline;  // a baseline's
  std::string method;  ///< the baseline method it belongs to ("" for the pipeline's)
};

std::string text(double x) { return number_text(x); }

// A declaration whose default the presets give (filled in by make_entries()).
Parameter spec(std::string name, ValueKind kind, std::string help, double min = -kInf, double max = kInf,
               bool min_open = false, bool max_open = false) {
  return number_parameter(std::move(name), kind, std::move(help), "", min, max, min_open, max_open);
}

// A number of the pipeline's options (DenoiseOptions), set over the preset's.
template <class T, class Ref>
Entry pipeline(Parameter p, Ref ref) {
  Entry e{std::move(p), nullptr, nullptr, nullptr, ""};
  const Parameter q = e.p;
  e.apply = [q, ref](Config& c, const Value& v) {
    if constexpr (std::is_same_v<T, int>)
      ref(c.d) = static_cast<int>(integer_value(q, v));
    else if constexpr (std::is_same_v<T, bool>)
      ref(c.d) = flag_value(q, v);
    else
      ref(c.d) = real_value(q, v);
  };
  e.read = [ref](const DenoiseOptions& d) {
    DenoiseOptions copy = d;
    if constexpr (std::is_same_v<T, bool>)
      return std::string(ref(copy) ? "on" : "off");
    else
      return text(static_cast<double>(ref(copy)));
  };
  return e;
}

// One of `names` for an enum of the pipeline's options.
template <class T, class Ref>
Entry pipeline_choice(Parameter p, std::vector<std::pair<std::string, T>> names, Ref ref) {
  for (const auto& n : names) p.choices.push_back(n.first);
  Entry e{std::move(p), nullptr, nullptr, nullptr, ""};
  const Parameter q = e.p;
  e.apply = [q, names, ref](Config& c, const Value& v) {
    const std::string s = choice_value(q, v);
    for (const auto& [name, value] : names)
      if (name == s) ref(c.d) = value;
  };
  e.read = [names, ref](const DenoiseOptions& d) {
    DenoiseOptions copy = d;
    for (const auto& [name, value] : names)
      if (value == ref(copy)) return name;
    return std::string();
  };
  return e;
}

// A baseline's number (not set by a preset).
template <class T, class Ref>
Entry baseline(std::string method, Parameter p, Ref ref) {
  Entry e{std::move(p), nullptr, nullptr, nullptr, std::move(method)};
  e.read_baseline = [ref](const Config& c) {
    Config copy = c;
    return text(static_cast<double>(ref(copy)));
  };
  const Parameter q = e.p;
  e.apply = [q, ref](Config& c, const Value& v) {
    if constexpr (std::is_same_v<T, int>)
      ref(c) = static_cast<int>(integer_value(q, v));
    else
      ref(c) = real_value(q, v);
  };
  Config defaults;
  e.p.default_text = text(static_cast<double>(ref(defaults)));
  return e;
}

const std::vector<std::pair<std::string, FpmdSignal>> kSignals{{"original", FpmdSignal::Original},
                                                               {"level", FpmdSignal::Level}};

std::vector<Entry> make_entries() {
  std::vector<Entry> e;
  auto own = [&](Parameter p, std::vector<std::string> choices, std::string def) {
    p.choices = std::move(choices);
    p.default_text = std::move(def);
    e.push_back({std::move(p), nullptr, nullptr, nullptr, ""});
  };
  own(spec("method", ValueKind::Choice,
           "paper (FPMD + reconstruction, §6.3 alone), hybrid (paper + the vertex update on bilaterally filtered "
           "normals of the reconstruction), guided (paper + the vertex update on the noisy normals filtered with "
           "the reconstruction as guide), or a baseline: bilateral-normal (Zheng et al. 2011: the vertex update "
           "on the noisy mesh), bilateral (Fleishman et al. 2003), laplacian-features, l0 (He and Schaefer 2013)"),
      {"paper", "hybrid", "guided", "bilateral-normal", "bilateral", "laplacian-features", "l0"}, "hybrid");
  own(spec("preset", ValueKind::Choice,
           "auto (chosen from the mesh: scan without sharp features, flat when mostly planar, else cad), cad "
           "(sharp features and curved patches), flat (piecewise-planar CAD) or scan (organic)"),
      {"auto", "cad", "flat", "scan"}, "auto");
  {
    Parameter p = spec("features", ValueKind::Choice, "auto (detected), none, or the feature vertices");
    p.also_indices = true;
    own(p, {"auto", "none"}, "from the preset (cad auto, flat auto, scan none)");
  }
  // FPMD (Algorithm 2).
  e.push_back(pipeline<int>(spec("levels", ValueKind::Integer, "FPMD levels N", 1, FpmdOptions::kMaxLevels),
                            [](DenoiseOptions& d) -> int& { return d.fpmd.levels; }));
  e.push_back(pipeline<double>(spec("t", ValueKind::Real, "t: extremum fraction of the k-ring", 0, 1, true),
                               [](DenoiseOptions& d) -> double& { return d.fpmd.t; }));
  e.push_back(pipeline<double>(spec("tau", ValueKind::Real, "τ: feature enforcement of the weights", 0, kInf, true),
                               [](DenoiseOptions& d) -> double& { return d.fpmd.tau; }));
  e.push_back(pipeline<double>(spec("lambda", ValueKind::Real, "λ: weight of the feature soft constraints", 0, 1e12),
                               [](DenoiseOptions& d) -> double& { return d.fpmd.lambda; }));
  e.push_back(pipeline_choice(
      spec("feature_target", ValueKind::Choice,
           "FPMD: what the feature soft constraints pull towards: original (g, Eq. 15) or level (r_{k-1})"),
      kSignals, [](DenoiseOptions& d) -> FpmdSignal& { return d.fpmd.feature_target; }));
  e.push_back(
      pipeline_choice(spec("sigma_signal", ValueKind::Choice,
                           "FPMD: where σ_s of the weights (Eq. 13-14) comes from: original (g) or level (r_{k-1})"),
                      kSignals, [](DenoiseOptions& d) -> FpmdSignal& { return d.fpmd.sigma_signal; }));
  e.push_back(pipeline_choice(
      spec("difference_signal", ValueKind::Choice,
           "FPMD: where the weights' differences (Eq. 13-14) come from: original (g) or level (r_{k-1})"),
      kSignals, [](DenoiseOptions& d) -> FpmdSignal& { return d.fpmd.difference_signal; }));
  e.push_back(pipeline_choice(
      spec("coupling", ValueKind::Choice,
           "FPMD: separate (0 between feature and non-feature vertices in both rows) or one-sided (Eq. 13)"),
      std::vector<std::pair<std::string, FeatureCoupling>>{{"separate", FeatureCoupling::Separate},
                                                           {"one-sided", FeatureCoupling::OneSided}},
      [](DenoiseOptions& d) -> FeatureCoupling& { return d.fpmd.coupling; }));
  e.push_back(
      pipeline_choice(spec("ring_features", ValueKind::Choice,
                           "FPMD: whether feature vertices count in the k-rings of the extremum test: out or in"),
                      std::vector<std::pair<std::string, bool>>{{"out", false}, {"in", true}},
                      [](DenoiseOptions& d) -> bool& { return d.fpmd.features_in_rings; }));
  e.push_back(
      pipeline_choice(spec("sigma_ring", ValueKind::Choice,
                           "FPMD: σ_s over the whole 1-ring (all) or over the neighbours the row weighs (coupled)"),
                      std::vector<std::pair<std::string, bool>>{{"all", false}, {"coupled", true}},
                      [](DenoiseOptions& d) -> bool& { return d.fpmd.sigma_over_coupled; }));
  e.push_back(pipeline<double>(
      spec("weight_floor", ValueKind::Real, "FPMD: lower bound of the edge-aware weights (0: none)", 0, 1),
      [](DenoiseOptions& d) -> double& { return d.fpmd.weight_floor; }));
  // The reconstruction (Eq. 16-18).
  e.push_back(pipeline<double>(
      spec("mu", ValueKind::Real, "μ: weight of vertex positions in the reconstruction", 0, kMaxPositionWeight, true),
      [](DenoiseOptions& d) -> double& { return d.reconstruction.mu; }));
  e.push_back(
      pipeline<double>(spec("nu", ValueKind::Real, "ν: weight of boundary positions", 0, kMaxPositionWeight, true),
                       [](DenoiseOptions& d) -> double& { return d.reconstruction.nu; }));
  e.push_back(
      pipeline_choice(spec("laplacian_target", ValueKind::Choice,
                           "The reconstruction's Laplacian target: paper (r n', Eq. 16) or delta (Δv - s n + r n')"),
                      std::vector<std::pair<std::string, ReconstructionTarget>>{{"paper", ReconstructionTarget::Paper},
                                                                                {"delta", ReconstructionTarget::Delta}},
                      [](DenoiseOptions& d) -> ReconstructionTarget& { return d.target; }));
  e.push_back(pipeline<bool>(
      spec("normal_update", ValueKind::Flag, "The feature-aware normal update before the reconstruction (Eq. 22)"),
      [](DenoiseOptions& d) -> bool& { return d.update_normals; }));
  e.push_back(pipeline<int>(spec("passes", ValueKind::Integer, "FPMD + reconstruction passes", 1, 10),
                            [](DenoiseOptions& d) -> int& { return d.passes; }));
  e.push_back(pipeline<int>(
      spec("high_noise_passes", ValueKind::Integer,
           "More passes, each with the features detected again, when the input's noise is at least high_noise_sigma", 0,
           10),
      [](DenoiseOptions& d) -> int& { return d.high_noise_passes; }));
  e.push_back(
      pipeline<double>(spec("high_noise_sigma", ValueKind::Real,
                            "Noise (mean edge lengths, measured or given) from which high_noise_passes run", 0, 1e3),
                       [](DenoiseOptions& d) -> double& { return d.high_noise_sigma; }));
  e.push_back(pipeline<bool>(spec("redetect_features", ValueKind::Flag,
                                  "With passes > 1 and features: detect the features again on each later pass's input"),
                             [](DenoiseOptions& d) -> bool& { return d.redetect_features; }));
  // The vertex update (step 6).
  e.push_back(pipeline<int>(
      spec("vertex_update", ValueKind::Integer,
           "Steps fitting the faces to filtered normals (after the reconstruction; bilateral-normal: on the noisy "
           "mesh)",
           0, 1000),
      [](DenoiseOptions& d) -> int& { return d.vertex_update.iterations; }));
  e.push_back(pipeline<int>(
      spec("vertex_update_normals", ValueKind::Integer, "Normal filter passes for the vertex update", 0, 1000),
      [](DenoiseOptions& d) -> int& { return d.vertex_update.normal_iterations; }));
  e.push_back(pipeline<double>(
      spec("vertex_update_sigma", ValueKind::Real,
           "Range width of the vertex update's normal filter (its upper bound with vertex_update_sigma_scale > 0)", 0,
           kInf, true),
      [](DenoiseOptions& d) -> double& { return d.vertex_update.normal_sigma; }));
  e.push_back(pipeline<double>(
      spec("vertex_update_sigma_scale", ValueKind::Real,
           "Vertex-update range width = this x the median normal difference of the mesh it filters (0: fixed "
           "vertex_update_sigma)",
           0, kInf),
      [](DenoiseOptions& d) -> double& { return d.vertex_update.sigma_scale; }));
  e.push_back(pipeline<double>(spec("vertex_update_sigma_floor", ValueKind::Real,
                                    "Smallest range width with vertex_update_sigma_scale", 0, kInf, true),
                               [](DenoiseOptions& d) -> double& { return d.vertex_update.sigma_floor; }));
  e.push_back(pipeline<int>(spec("guide_iterations", ValueKind::Integer,
                                 "guided: bilateral normal passes on the reconstruction that make the guide", 0, 1000),
                            [](DenoiseOptions& d) -> int& { return d.vertex_update.guide_iterations; }));
  // The tangential relaxation (step 8).
  e.push_back(pipeline<int>(
      spec("tangential", ValueKind::Integer,
           "Tangential relaxation steps after the vertex update (hybrid, guided, bilateral-normal), feature vertices "
           "held: each vertex moves within the surface towards its 1-ring's centroid (0: none)",
           0, 1000),
      [](DenoiseOptions& d) -> int& { return d.tangential.iterations; }));
  e.push_back(pipeline<double>(spec("tangential_step", ValueKind::Real,
                                    "Fraction of the in-surface move to the 1-ring's centroid per step", 0, 1, true),
                               [](DenoiseOptions& d) -> double& { return d.tangential.step; }));
  e.push_back(pipeline<double>(
      spec("tangential_max_move", ValueKind::Real,
           "Longest tangential move of a vertex, in units of the noise sigma x the mean edge", 0, 1e3, true),
      [](DenoiseOptions& d) -> double& { return d.tangential.max_move; }));
  // The features and the normal update's filter.
  e.push_back(
      pipeline<double>(spec("normal_sigma", ValueKind::Real,
                            "Range width of the bilateral normal filter (features, normal update)", 0, kInf, true),
                       [](DenoiseOptions& d) -> double& { return d.feature_options.normal_sigma; }));
  e.push_back(pipeline<int>(
      spec("normal_iterations", ValueKind::Integer, "Bilateral normal passes (features, normal update)", 0, 1000),
      [](DenoiseOptions& d) -> int& { return d.feature_options.normal_iterations; }));
  // The noise bound (step 7) and the detail gate (step 9).
  {
    Parameter p = spec("noise", ValueKind::Choice,
                       "Noise bound (paper, hybrid, guided): the result moves the vertices by at most noise_factor x "
                       "sigma (root mean square), sigma the input's noise: auto (measured on the input; paper: none), "
                       "none (no bound), or sigma in mean edge lengths",
                       0, 1e3);
    p.also_real = true;
    own(p, {"auto", "none"}, "auto");
  }
  e.push_back(
      pipeline<double>(spec("noise_factor", ValueKind::Real,
                            "Largest move allowed (root mean square), in units of the noise sigma", 0, 1e3, true),
                       [](DenoiseOptions& d) -> double& { return d.noise_bound.factor; }));
  e.push_back(pipeline<double>(spec("noise_vertex_factor", ValueKind::Real,
                                    "Largest move of any one vertex, in units of the noise sigma", 0, 1e3, true),
                               [](DenoiseOptions& d) -> double& { return d.noise_bound.vertex_factor; }));
  e.push_back(
      pipeline<bool>(spec("detail_gate", ValueKind::Flag,
                          "Give back the moves that removed detail, not noise (the residual's local whiteness)"),
                     [](DenoiseOptions& d) -> bool& { return d.detail_gate.enabled; }));
  e.push_back(pipeline<int>(spec("detail_gate_rings", ValueKind::Integer,
                                 "Rings over which the detail gate averages the residual's "
                                 "correlation",
                                 1, 100),
                            [](DenoiseOptions& d) -> int& { return d.detail_gate.rings; }));
  e.push_back(pipeline<double>(spec("detail_gate_low", ValueKind::Real,
                                    "Residual correlation at and below which the detail gate keeps the "
                                    "result",
                                    -1, 1),
                               [](DenoiseOptions& d) -> double& { return d.detail_gate.low; }));
  e.push_back(pipeline<double>(spec("detail_gate_high", ValueKind::Real,
                                    "Residual correlation at and above which the detail gate keeps the input", -1, 1),
                               [](DenoiseOptions& d) -> double& { return d.detail_gate.high; }));
  // The baselines.
  e.push_back(baseline<double>(
      "bilateral", spec("sigma_c", ValueKind::Real, "bilateral: spatial sigma / mean edge length", 0, 1e3, true),
      [](Config& c) -> double& { return c.bilateral.sigma_c; }));
  e.push_back(baseline<double>(
      "bilateral", spec("sigma_s", ValueKind::Real, "bilateral: range sigma / mean edge length", 0, 1e3, true),
      [](Config& c) -> double& { return c.bilateral.sigma_s; }));
  e.push_back(baseline<int>("bilateral", spec("iterations", ValueKind::Integer, "bilateral: iterations", 0, 1000),
                            [](Config& c) -> int& { return c.bilateral.iterations; }));
  e.push_back(baseline<double>("laplacian-features",
                               spec("feature_weight", ValueKind::Real,
                                    "laplacian-features: weight of the feature positions", 0, kMaxPositionWeight, true),
                               [](Config& c) -> double& { return c.laplacian.feature_weight; }));
  e.push_back(baseline<double>(
      "l0",
      spec("l0_lambda", ValueKind::Real,
           "l0: lambda / (mean edge length^2 x mean dihedral angle); larger flattens more", 0, 1e6, true),
      [](Config& c) -> double& { return c.l0.lambda_scale; }));
  e.push_back(baseline<double>(
      "l0", spec("l0_alpha", ValueKind::Real, "l0: first regularisation weight / mean dihedral angle", 0, 1e6),
      [](Config& c) -> double& { return c.l0.alpha_scale; }));
  e.push_back(baseline<int>(
      "l0",
      spec("l0_iterations", ValueKind::Integer, "l0: bound on the iterations (the beta schedule makes 40)", 1, 10000),
      [](Config& c) -> int& { return c.l0.max_iterations; }));
  // The preset's values in the help of the parameters a preset sets.
  const DenoiseOptions cad = denoise_preset(DenoisePreset::Cad), flat = denoise_preset(DenoisePreset::Flat),
                       scan = denoise_preset(DenoisePreset::Scan);
  // A value all presets share is shown as it is, unless the decomposition declares the same name
  // with another default (mu, laplacian_target): then it too says where it comes from.
  auto differs_elsewhere = [](const std::string& name, const std::string& value) {
    for (const Parameter& p : decomposition_parameters())
      if (p.name == name) return !p.default_text.empty() && p.default_text != value;
    return false;
  };
  for (Entry& x : e)
    if (x.read) {
      const std::string a = x.read(cad), b = x.read(flat), c = x.read(scan);
      x.p.default_text = a == b && b == c ? (differs_elsewhere(x.p.name, a) ? "from the preset (" + a + " in each)" : a)
                                          : "from the preset (cad " + a + ", flat " + b + ", scan " + c + ")";
    }
  return e;
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> e = make_entries();
  return e;
}

const Parameter& param(const std::string& name) { return find_parameter(denoise_parameters(), name); }

bool fpmd_method(const std::string& m) { return m == "paper" || m == "hybrid" || m == "guided"; }

// The noise bound's note: the result is not the pipeline's own.
std::string bound_note(const DenoiseOutcome& out) {
  const DenoiseResult& r = out.pipeline;
  char held[160] = "";
  if (r.held_vertices > 0)
    std::snprintf(held, sizeof held, "; %d vertices held at %.3g sigma", r.held_vertices,
                  out.options.noise_bound.vertex_factor);
  const char* source = out.options.noise_bound.source == NoiseBound::Given ? "given" : "estimated";
  char line[400];
  std::snprintf(line, sizeof line,
                "noise %.3g mean edges (%s): the result, which moved %.3g, is held to %.3g (%.0f %% of its move%s)",
                r.noise_sigma, source, r.moved, r.kept * r.moved, 100 * r.kept, held);
  return line;
}

}  // namespace

const std::vector<Parameter>& denoise_parameters() {
  static const std::vector<Parameter> p = [] {
    std::vector<Parameter> out;
    for (const Entry& e : entries()) out.push_back(e.p);
    return out;
  }();
  return p;
}

DenoiseOutcome denoise(const Mesh& input, const Arguments& args) {
  check_arguments(denoise_parameters(), args);
  validate_mesh(input);
  detail::require_bounded_valence(input);
  const detail::Centred centred = detail::centred(input);  // every step on the centred mesh
  const Mesh& noisy = centred.mesh;
  auto given = [&](const char* name) { return find_argument(args, name); };
  DenoiseOutcome out;
  out.method = given("method") ? choice_value(param("method"), *given("method")) : "hybrid";
  const std::string preset = given("preset") ? choice_value(param("preset"), *given("preset")) : "auto";
  // features: auto, none, or the given vertices.
  std::vector<int> given_features;
  std::string features;  // "" when not given: the preset's
  if (const Value* v = given("features")) {
    if (std::holds_alternative<std::vector<int>>(*v)) {
      given_features = indices_value(param("features"), *v);
      for (int i : given_features)
        if (i < 0 || i >= noisy.num_vertices())
          throw InvalidArgument("features", "vertex " + std::to_string(i) + " is out of range for " +
                                                std::to_string(noisy.num_vertices()) + " vertices");
      features = "given";
    } else {
      features = choice_value(param("features"), *v);
    }
  }
  // The arguments over a configuration: every entry that sets something.
  auto apply = [&](Config& c) {
    for (const Argument& a : args)
      for (const Entry& e : entries())
        if (e.p.name == a.name && e.apply) e.apply(c, a.value);
  };
  Config c;
  std::vector<int> detected;  // what `auto` detected while choosing
  const bool presets = fpmd_method(out.method) || out.method == "bilateral-normal";
  if (presets) {
    out.preset_requested = preset;
    if (preset == "auto") {
      // The chooser detects with the feature options the pipeline will use.
      Config probe;
      apply(probe);
      PresetChoice choice = choose_preset(noisy, probe.d.feature_options);
      out.preset_chosen = preset_name(choice.preset);
      out.measures = choice.measures;
      c.d = denoise_preset(choice.preset);
      detected = std::move(choice.features);
    } else {
      out.preset_chosen = preset;
      c.d = denoise_preset(parse_denoise_preset(preset));
    }
  }
  apply(c);
  if (c.d.detail_gate.high <= c.d.detail_gate.low)
    throw InvalidArgument(given("detail_gate_high") ? "detail_gate_high" : "detail_gate_low",
                          "the detail gate's high threshold (" + text(c.d.detail_gate.high) +
                              ") must be above its low one (" + text(c.d.detail_gate.low) + ")");
  // The features: the preset's unless given; `auto` reuses what the chooser detected.
  if (features.empty()) features = !presets || c.d.features != FeatureSource::None ? "auto" : "none";
  out.features = features;
  c.d.features = features == "none"    ? FeatureSource::None
                 : features == "given" ? FeatureSource::Given
                                       : FeatureSource::Auto;
  if (features == "auto" && preset == "auto" && presets) {
    c.d.features = FeatureSource::Given;
    given_features = std::move(detected);
  }
  // The noise bound: `paper` has none unless a noise level is given.
  if (const Value* v = given("noise")) {
    const Parameter& p = param("noise");
    if (const auto* s = std::get_if<std::string>(v); s && (*s == "auto" || *s == "none")) {
      c.d.noise_bound.source = *s == "none" ? NoiseBound::None : NoiseBound::Estimated;
    } else if (std::holds_alternative<std::string>(*v) || std::holds_alternative<double>(*v) ||
               std::holds_alternative<std::int64_t>(*v)) {
      c.d.noise_bound.source = NoiseBound::Given;
      c.d.noise_bound.sigma = real_value(p, *v);
    } else {
      choice_value(p, *v);  // throws: not a keyword or a number
    }
  } else if (out.method == "paper") {
    c.d.noise_bound.source = NoiseBound::None;
  }
  if (const std::string why = c.d.validate(); !why.empty()) throw InvalidInput(why);  // (the entries check each value)
  out.options = c.d;
  out.bilateral = c.bilateral;
  out.laplacian = c.laplacian;
  out.l0 = c.l0;
  if (fpmd_method(out.method)) {
    DenoiseOptions d = c.d;
    if (out.method == "paper") d = paper_pipeline(d);
    if (out.method == "guided") d.vertex_update.normals = VertexUpdateNormals::Guided;
    out.options = d;
    out.pipeline = denoise_fpmd(noisy, d, given_features);
    out.mesh = out.pipeline.mesh;
    out.feature_vertices = static_cast<int>(out.pipeline.features.size());
    out.vertex_update_sigma = out.pipeline.vertex_update_sigma;
    if (out.pipeline.noise_unmeasurable)
      out.notes.push_back("the noise was measured at only " + std::to_string(out.pipeline.noise_measured) +
                          " vertices, fewer than the " + std::to_string(d.noise_bound.min_measured) +
                          " an estimate needs: the mesh is returned as it is");
    else if (out.pipeline.kept < 1)
      out.notes.push_back(bound_note(out));
  } else if (out.method == "bilateral-normal") {
    const BilateralNormalResult r = denoise_bilateral_normal(noisy, vertex_update_alone(c.d), given_features);
    out.mesh = r.mesh;
    out.vertex_update_sigma = r.sigma;
    out.feature_vertices = static_cast<int>(r.features.size());
  } else if (out.method == "bilateral") {
    out.mesh = denoise_bilateral(noisy, c.bilateral);
  } else if (out.method == "l0") {
    out.l0_result = denoise_l0(noisy, c.l0);
    out.mesh = out.l0_result->mesh;
  } else {  // laplacian-features
    if (features == "auto") given_features = detect_features(noisy, build_topology(noisy), c.d.feature_options);
    if (features == "none") given_features.clear();
    out.mesh = denoise_laplacian_features(noisy, given_features, c.laplacian);
    out.feature_vertices = static_cast<int>(given_features.size());
  }
  // What ran, by the parameters' names: the pipeline's (FPMD methods, bilateral-normal) or the
  // baseline's own.
  out.settings = {{"method", out.method}};
  if (presets) out.settings.push_back({"preset", out.preset_chosen});
  out.settings.push_back({"features", out.features});
  if (fpmd_method(out.method))
    out.settings.push_back({"noise", out.options.noise_bound.source == NoiseBound::None ? "none"
                                     : out.options.noise_bound.source == NoiseBound::Given
                                         ? text(out.options.noise_bound.sigma)
                                         : "auto"});
  for (const Entry& e : entries()) {
    if (presets && e.read) out.settings.push_back({e.p.name, e.read(out.options)});
    if (!presets && e.read_baseline && e.method == out.method) out.settings.push_back({e.p.name, e.read_baseline(c)});
  }
  auto back = [&](Eigen::MatrixXd& V) { V = detail::moved_back(std::move(V), input.V, centred.offset); };
  back(out.mesh.V);
  if (fpmd_method(out.method)) back(out.pipeline.mesh.V);
  if (out.l0_result) back(out.l0_result->mesh.V);
  return out;
}

}  // namespace meshemd
