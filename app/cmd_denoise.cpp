// meshemd features / noise / compare / denoise: sharp features, synthetic noise, quality
// metrics and feature-preserving denoising (paper §4.2.1.1, §6.3; docs/method.md §6-§10).
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "front_door.h"
#include "meshemd/denoise/auto_preset.h"
#include "meshemd/denoise/denoise.h"
#include "meshemd/denoise/l0.h"
#include "meshemd/errors.h"
#include "meshemd/io/vertex_list.h"
#include "meshemd/metrics/compare.h"
#include "meshemd/metrics/noise.h"
#include "meshemd/operations/compare.h"
#include "meshemd/operations/denoise.h"
#include "meshemd/operations/features.h"

namespace meshemd::cli {

// Translates: the flags of feature_parameters() to the library's features().
Runner register_features(CLI::App& app) {
  struct Opts {
    std::string input, output;
    CommonOptions common;
    std::shared_ptr<ParameterFlags> flags;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd =
      app.add_subcommand("features", "Detect sharp-feature vertices (normal voting + neighbour supporting)");
  cmd->add_option("input", o->input, "Input mesh")->required();
  cmd->add_option("-o,--output", o->output, "FEATURES.txt (vertex indices) or X.ply (0/1 field 'feature')")->required();
  o->flags = add_parameters(cmd, feature_parameters());
  add_common_options(cmd, o->common, true);
  return [o]() {
    const bool ply = o->output.size() > 4 && o->output.substr(o->output.size() - 4) == ".ply";
    if (ply)
      check_output(o->output, {o->input});
    else
      check_output_paths({o->output}, {o->input});
    const Arguments args = arguments_of(*o->flags);
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile file = read_input(o->input);
    timer.start("features");
    const FeaturesOutcome out = features(file.mesh, args);
    timer.start("write");
    if (ply) {
      Eigen::VectorXd mark = Eigen::VectorXd::Zero(file.mesh.num_vertices());
      for (int v : out.vertices) mark[v] = 1;
      WriteOptions wo;
      wo.binary = !o->common.ascii;
      wo.fields = {{"feature", mark}};
      show_field(wo, o->common, "feature");
      write_mesh(o->output, file.mesh, wo);
    } else {
      write_vertex_list(o->output, out.vertices);
    }
    timer.stop();
    nlohmann::json r = start_report("features", o->input, file);
    r["output"] = o->output;
    nlohmann::json params = nlohmann::json::object();
    for (const auto& [name, value] : out.settings) params[name] = value;
    r["parameters"] = params;
    r["feature_vertices"] = out.vertices.size();
    add_timings(r, timer);
    if (o->common.json) emit(r);
    return 0;
  };
}

Runner register_noise(CLI::App& app) {
  struct Opts {
    std::string input, output;
    NoiseOptions n;
    CommonOptions common;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("noise", "Add Gaussian noise of sigma = K x mean edge length");
  cmd->add_option("input", o->input, "Input mesh")->required();
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  cmd->add_option("--sigma", o->n.sigma, "K: noise standard deviation in mean edge lengths")->required();
  cmd->add_option("--seed", o->n.seed, "Random seed")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_flag("--along-normal", o->n.along_normal, "Displace along vertex normals instead of isotropically");
  add_common_options(cmd, o->common, true);
  return [o]() {
    check_output(o->output, {o->input});
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile file = read_input(o->input);
    timer.start("noise");
    const Mesh noisy = add_gaussian_noise(file.mesh, o->n);
    timer.start("write");
    WriteOptions wo;
    wo.binary = !o->common.ascii;
    write_mesh(o->output, noisy, wo);
    timer.stop();
    nlohmann::json r = start_report("noise", o->input, file);
    r["output"] = o->output;
    r["parameters"] = {{"sigma", o->n.sigma},
                       {"seed", o->n.seed},
                       {"along_normal", o->n.along_normal},
                       {"mean_edge_length", mean_edge_length(file.mesh)}};
    add_timings(r, timer);
    if (o->common.json) emit(r);
    return 0;
  };
}

// Translates: the flags of compare_parameters() to the library's compare(), its outcome to the
// report or a summary on stdout.
Runner register_compare(CLI::App& app) {
  struct Opts {
    std::string result, reference;
    CommonOptions common;
    std::shared_ptr<ParameterFlags> flags;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("compare", "Ea, Ev and max distance of RESULT against REFERENCE");
  cmd->add_option("result", o->result, "Result mesh")->required();
  cmd->add_option("reference", o->reference, "Ground truth with the same connectivity")->required();
  o->flags = add_parameters(cmd, compare_parameters());
  add_common_options(cmd, o->common, false);
  return [o]() {
    const Arguments args = arguments_of(*o->flags);
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile a = read_input(o->result);
    const MeshFile b = read_input(o->reference);
    timer.start("compare");
    CompareOutcome out;
    try {
      out = compare(a.mesh, b.mesh, args);
    } catch (const InvalidArgument&) {
      throw;
    } catch (const InvalidInput& e) {
      throw InvalidInput(o->result + " against " + o->reference + ": " + e.what());
    }
    const QualityMetrics& q = out.quality;
    const SharpFeatureFidelity& sf = out.sharp;
    nlohmann::json r = start_report("compare", o->result, a);
    r["reference"] = o->reference;
    r["ea_degrees"] = q.ea_degrees;
    r["ev"] = q.ev;
    r["max_distance"] = q.max_distance;
    r["flipped_faces"] = q.flipped_faces;
    r["reference_diagonal"] = q.diagonal;
    r["sharp_features"] = {{"angle_degrees", out.sharp_angle},
                           {"edges", sf.edges},
                           {"reference_turn_degrees", sf.reference_turn},
                           {"result_turn_degrees", sf.result_turn},
                           {"turn_error_degrees", sf.turn_error},
                           {"corners", sf.corners},
                           {"corner_distance", sf.corner_distance},
                           {"reference_corner_defect_degrees", sf.reference_defect},
                           {"result_corner_defect_degrees", sf.result_defect}};
    if (out.features) {
      const FeatureScores& fs = *out.features;
      r["features"] = {{"precision", fs.precision},
                       {"recall", fs.recall},
                       {"detected", fs.detected},
                       {"reference", fs.reference},
                       {"true_positives", fs.true_positives}};
    }
    timer.stop();
    add_timings(r, timer);
    if (o->common.json) {
      emit(r);
    } else {
      std::printf("Ea %.4f deg  Ev %.4e  max %.4e  flipped %.4f\n", q.ea_degrees, q.ev, q.max_distance,
                  q.flipped_faces);
      if (sf.edges)
        std::printf("sharp edges %d: turn %.2f deg (reference %.2f, mean error %.2f)\n", sf.edges, sf.result_turn,
                    sf.reference_turn, sf.turn_error);
      if (sf.corners)
        std::printf("corners %d: distance %.3f mean edges, angle defect %.2f deg (reference %.2f)\n", sf.corners,
                    sf.corner_distance, sf.result_defect, sf.reference_defect);
      if (r.contains("features"))
        std::printf("features: precision %.3f recall %.3f\n", r["features"]["precision"].get<double>(),
                    r["features"]["recall"].get<double>());
    }
    return 0;
  };
}

namespace {
// The --json report's part of a denoising: what ran and what the steps measured.
nlohmann::json denoise_report(const DenoiseOutcome& out) {
  nlohmann::json r;
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [name, value] : out.settings) params[name] = value;
  r["parameters"] = params;
  if (!out.preset_requested.empty()) {
    r["preset"] = {{"requested", out.preset_requested}, {"chosen", out.preset_chosen}};
    if (out.measures)
      r["preset"].update(
          {{"feature_fraction", out.measures->feature_fraction}, {"planar_fraction", out.measures->planar_fraction}});
  }
  r["feature_vertices"] = out.feature_vertices;
  const bool pipeline = out.method == "paper" || out.method == "hybrid" || out.method == "guided";
  if (pipeline || out.method == "bilateral-normal") r["vertex_update_sigma_used"] = out.vertex_update_sigma;
  if (pipeline) {
    const DenoiseResult& res = out.pipeline;
    const NoiseBoundOptions& nb = out.options.noise_bound;
    const char* source = nb.source == NoiseBound::None    ? "none"
                         : res.noise_unmeasurable         ? "unmeasurable (the input is returned as it is)"
                         : !res.noise_bound_applied       ? "none (no vertex has the neighbours a measurement needs)"
                         : nb.source == NoiseBound::Given ? "given"
                                                          : "estimated";
    r["noise_bound"] = {{"source", source},
                        {"sigma", res.noise_sigma},
                        {"factor", nb.factor},
                        {"vertex_factor", nb.vertex_factor},
                        {"moved", res.moved},
                        {"kept", res.kept},
                        {"held_vertices", res.held_vertices},
                        {"measured_vertices", res.noise_measured}};
    r["detail_gate"] = {{"enabled", out.options.detail_gate.enabled},
                        {"rings", out.options.detail_gate.rings},
                        {"taken_back", res.detail_taken_back},
                        {"vertices", res.detail_vertices}};
    r["passes_run"] = res.passes;
    r["decomposition"] = decomposition_json(res.decomposition);
  }
  if (out.l0_result) {
    const L0Result& res = *out.l0_result;
    r["l0"] = {{"iterations", res.iterations},
               {"mean_dihedral_angle", res.gamma},
               {"lambda_used", res.lambda},
               {"alpha0_used", res.alpha0},
               {"interior_edges", res.interior_edges},
               {"nonzero_edges", res.nonzero_edges},
               {"seconds",
                {{"assembly", res.seconds.assembly},
                 {"analysis", res.seconds.analysis},
                 {"factorization", res.seconds.factorization},
                 {"solve", res.seconds.solve}}}};
  }
  return r;
}
}  // namespace

// Translates: the flags of denoise_parameters() to the library's denoise(), its outcome to the
// output file and the report.
Runner register_denoise(CLI::App& app) {
  struct Opts {
    std::string input, output;
    CommonOptions common;
    std::shared_ptr<ParameterFlags> flags;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("denoise", "Feature-preserving denoising: FPMD residue (§6.3) or a baseline");
  cmd->add_option("input", o->input, "Noisy mesh")->required();
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  o->flags = add_parameters(cmd, denoise_parameters());
  add_common_options(cmd, o->common, true);
  return [o]() {
    std::vector<std::string> inputs = files_of(*o->flags);  // a vertex-list file is an input too
    inputs.push_back(o->input);
    check_output(o->output, inputs);
    const Arguments args = arguments_of(*o->flags);
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile file = read_input(o->input);
    nlohmann::json r = start_report("denoise", o->input, file);
    timer.start("denoise");
    const DenoiseOutcome out = denoise(file.mesh, args);
    for (const std::string& note : out.notes)
      run_context().diagnostics.warn(o->input + ": " + note + " (--noise K or --noise none to change)");
    timer.start("write");
    WriteOptions wo;
    wo.binary = !o->common.ascii;
    write_mesh(o->output, out.mesh, wo);
    timer.stop();
    r["output"] = o->output;
    r.update(denoise_report(out));
    add_timings(r, timer);
    if (o->common.json) emit(r);
    return 0;
  };
}

}  // namespace meshemd::cli
