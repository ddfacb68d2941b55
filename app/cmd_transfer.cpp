// meshemd transfer SOURCE TARGET -o OUT: detail transfer (Eq. 20-21). The first k IMFs of the
// source's signal are added to the target's signal, and the target is rebuilt. Meshes of the
// same connectivity correspond by vertex index; aligned meshes of any other connectivity through
// the closest points on the source (transfer/transfer.h, docs/transfer.md).
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "front_door.h"
#include "meshemd/errors.h"
#include "meshemd/operations/transfer.h"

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

// Translates: the flags of transfer_parameters() to the library's transfer(), its outcome to the
// output file and the report.
Runner register_transfer(CLI::App& app) {
  struct Opts {
    std::string source, target, output;
    CommonOptions common;
    std::shared_ptr<ParameterFlags> flags;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("transfer", "Transfer the detail IMFs of SOURCE onto TARGET (Eq. 20-21)");
  cmd->add_option("source", o->source, "Mesh whose detail is taken")->required();
  cmd->add_option("target", o->target, "Mesh that receives it: the same connectivity, or any other aligned with SOURCE")
      ->required();
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  o->flags = add_parameters(cmd, transfer_parameters());
  add_common_options(cmd, o->common, true);
  return [o]() {
    check_output(o->output, {o->source, o->target});
    const Arguments args = arguments_of(*o->flags);
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile src = read_input(o->source);
    const MeshFile dst = read_input(o->target);
    TransferProgress progress;
    progress.stage = [&timer](const std::string& stage) { timer.start(stage); };
    progress.emd = emd_progress(timer);
    TransferOutcome out;
    try {
      out = transfer(src.mesh, dst.mesh, args, progress);
    } catch (const TargetNotAligned& e) {
      throw InvalidInput(o->target + " (with " + o->source + "): " + cli_message(e));
    }
    const TransferResult& r = out.result;
    const MisfitOptions& mo = out.options.misfit;
    if (!r.same_connectivity && !o->common.quiet)
      std::fprintf(stderr,
                   "meshemd: transfer: closest points on the base of %s; misfit %.3g diagonals (99th percentile, "
                   "threshold %.3g), mean %.3g, max %.3g; opposed normals %.3g%%; vertex area ratio %.3g\n",
                   o->source.c_str(), r.misfit.quantile_distance, mo.max_distance, r.misfit.mean_distance,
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
    nlohmann::json params = nlohmann::json::object();
    for (const auto& [name, value] : out.settings) params[name] = value;
    report["parameters"] = params;
    report["correspondence"] = r.same_connectivity ? "vertex-index" : "closest-point";
    if (!r.same_connectivity) report["misfit"] = misfit_json(r.misfit, r, mo);
    report["decomposition"] = decomposition_json(r.decomposition);
    add_timings(report, timer);
    if (o->common.json) emit(report);
    return 0;
  };
}

}  // namespace meshemd::cli
