// meshemd transfer SOURCE TARGET -o OUT: detail transfer (Eq. 20-21). The first k IMFs of the
// source's signal are added to the target's signal, and the target is rebuilt. Meshes of the
// same connectivity correspond by vertex index; aligned meshes of any other connectivity through
// the closest points on the source (transfer/transfer.h, docs/transfer.md).
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "meshemd/errors.h"
#include "meshemd/transfer/transfer.h"

namespace meshemd::cli {

namespace {

// The closest-point correspondence's figures (the report has none for the same connectivity).
nlohmann::json misfit_json(const MisfitReport& m, const TransferResult& r, const MisfitOptions& o) {
  return {{"mean_distance", m.mean_distance},
          {"max_distance", m.max_distance},
          {"quantile", m.quantile},
          {"quantile_distance", m.quantile_distance},
          {"max_misfit", o.max_distance},
          {"opposed_share", m.opposed_share},
          {"max_opposed", o.max_opposed_share},
          {"mean_normal_degrees", m.mean_normal_degrees},
          {"diagonal", m.diagonal},
          {"area_ratio", r.area_ratio},
          {"area_reference", r.area_reference_is_source ? "source" : "base"},
          {"target_mu", r.mu},
          {"target_nu", r.nu}};
}

}  // namespace

Runner register_transfer(CLI::App& app) {
  struct Opts {
    std::string source, target, output;
    std::string mapping = "auto", scaling = "resolution";
    EmdOptions emd;
    MisfitOptions misfit;
    ReconstructionFlags rec;
    CommonOptions common;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("transfer", "Transfer the detail IMFs of SOURCE onto TARGET (Eq. 20-21)");
  cmd->add_option("source", o->source, "Mesh whose detail is taken")->required();
  cmd->add_option("target", o->target, "Mesh that receives it: the same connectivity, or any other aligned with SOURCE")
      ->required();
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  cmd->add_option("--mapping", o->mapping,
                  "auto: by vertex index for the same connectivity, else closest points on SOURCE's base; "
                  "closest-point: always")
      ->check(CLI::IsMember({"auto", "closest-point"}))
      ->capture_default_str();
  cmd->add_option("--max-misfit", o->misfit.max_distance,
                  "Closest points: largest distance of 99% of TARGET's vertices to SOURCE or its base (SOURCE "
                  "rebuilt without the detail), whichever is nearer, in SOURCE's bounding-box diagonals")
      ->capture_default_str();
  cmd->add_option("--max-opposed", o->misfit.max_opposed_share,
                  "Closest points: largest share of TARGET's vertices whose normal is more than 90 degrees from "
                  "that surface's at the closest point")
      ->capture_default_str();
  cmd->add_option("--detail-scaling", o->scaling,
                  "Closest points: resolution scales the detail and --mu, --nu by the ratio of mean vertex areas "
                  "(target over base, or source if nearer), none keeps them")
      ->check(CLI::IsMember({"resolution", "none"}))
      ->capture_default_str();
  add_emd_options(cmd, o->emd);
  add_reconstruction_options(cmd, o->rec);
  add_common_options(cmd, o->common, true);
  return [o]() {
    check_output(o->output, {o->source, o->target});
    check_valid(o->emd.validate());
    check_valid(o->misfit.validate());
    TransferOptions to;
    to.emd = o->emd;
    to.misfit = o->misfit;
    to.reconstruction = o->rec.parsed_options();
    to.target = o->rec.parsed_target();
    to.scaling = parse_detail_scaling(o->scaling);
    to.mapping = o->mapping == "auto" ? TransferMapping::Auto : TransferMapping::ClosestPoint;
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile src = read_input(o->source);
    const MeshFile dst = read_input(o->target);
    TransferProgress progress;
    progress.stage = [&timer](const std::string& stage) { timer.start(stage); };
    progress.emd = emd_progress(timer);
    TransferResult r;
    try {
      r = transfer_detail(src.mesh, dst.mesh, to, progress);
    } catch (const MisfitError& e) {
      const bool far = e.report().quantile_distance > o->misfit.max_distance;
      throw InvalidInput(o->target + ": not aligned with " + o->source + ": " + e.report().problem + "; " +
                         (far ? "--max-misfit" : "--max-opposed") + " sets the threshold");
    }
    if (!r.same_connectivity && !o->common.quiet)
      std::fprintf(stderr,
                   "meshemd: transfer: closest points on the base of %s; misfit %.3g diagonals (99th percentile, "
                   "threshold %.3g), mean %.3g, max %.3g; opposed normals %.3g%%; vertex area ratio %.3g\n",
                   o->source.c_str(), r.misfit.quantile_distance, o->misfit.max_distance, r.misfit.mean_distance,
                   r.misfit.max_distance, 100 * r.misfit.opposed_share, r.area_ratio);
    timer.start("write");
    WriteOptions wo;
    wo.binary = !o->common.ascii;
    if (format_from_path(o->output) == MeshFormat::PLY) {
      wo.fields = {{"signal", r.signal}, {"detail", r.detail}};
      show_field(wo, o->common, "signal");
    }
    write_mesh(o->output, r.mesh, wo);
    timer.stop();
    nlohmann::json report = start_report("transfer", o->source, src);
    report["target"] = o->target;
    report["target_vertices"] = dst.mesh.num_vertices();
    report["target_faces"] = dst.mesh.num_faces();
    report["output"] = o->output;
    report["parameters"] = {{"levels", o->emd.levels},      {"sd", o->emd.sd_threshold},
                            {"max_sift", o->emd.max_sift},  {"mapping", o->mapping},
                            {"detail_scaling", o->scaling}, {"reconstruction", o->rec.json()}};
    report["correspondence"] = r.same_connectivity ? "vertex-index" : "closest-point";
    if (!r.same_connectivity) report["misfit"] = misfit_json(r.misfit, r, o->misfit);
    report["decomposition"] = decomposition_json(r.decomposition);
    add_timings(report, timer);
    if (o->common.json) emit(report);
    return 0;
  };
}

}  // namespace meshemd::cli
