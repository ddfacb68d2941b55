// meshemd transfer SOURCE TARGET -o OUT: detail transfer (Eq. 20-21). The first k IMFs of the
// source's signal are added to the target's signal, and the target is rebuilt.
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "meshemd/errors.h"
#include "meshemd/filter/filter.h"
#include "meshemd/operators/signal.h"

namespace meshemd::cli {

Runner register_transfer(CLI::App& app) {
  struct Opts {
    std::string source, target, output;
    EmdOptions emd;
    ReconstructionFlags rec;
    CommonOptions common;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("transfer", "Transfer the detail IMFs of SOURCE onto TARGET (Eq. 20-21)");
  cmd->add_option("source", o->source, "Mesh whose detail is taken")->required();
  cmd->add_option("target", o->target, "Mesh with the same connectivity that receives it")->required();
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  add_emd_options(cmd, o->emd);
  add_reconstruction_options(cmd, o->rec);
  add_common_options(cmd, o->common, true);
  return [o]() {
    check_output(o->output, {o->source, o->target});
    check_valid(o->emd.validate());
    const ReconstructionOptions ro = o->rec.parsed_options();
    const ReconstructionTarget target = o->rec.parsed_target();
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile src = read_input(o->source);
    const MeshFile dst = read_input(o->target);
    if (src.mesh.num_vertices() != dst.mesh.num_vertices())
      throw InvalidInput(o->target + ": has " + std::to_string(dst.mesh.num_vertices()) + " vertices, " + o->source +
                         " has " + std::to_string(src.mesh.num_vertices()) +
                         " (detail transfer needs the same connectivity)");
    if (src.mesh.num_faces() != dst.mesh.num_faces() || src.mesh.F != dst.mesh.F)
      throw InvalidInput(o->target + ": its face list differs from " + o->source +
                         " (detail transfer needs the same connectivity)");
    SignalOptions so;
    so.boundary_rows = ro.boundary_rows;
    timer.start("operators");
    const SurfaceOperators ops1 = build_surface_operators(src.mesh);
    const SurfaceOperators ops2 = build_surface_operators(dst.mesh);
    timer.start("signal");
    const Eigen::VectorXd s1 = mean_curvature_signal(ops1, src.mesh.V, so);
    const Eigen::VectorXd s2 = mean_curvature_signal(ops2, dst.mesh.V, so);
    timer.start("emd");
    const Decomposition d = emd(ops1, s1, o->emd, emd_progress(timer));
    timer.start("reconstruct");
    const Eigen::VectorXd s2new = s2 + detail_signal(d, o->emd.levels);
    const SurfaceReconstructor rec(dst.mesh, ops2, ro);
    const Mesh out{rec.reconstruct(s2new, target), dst.mesh.F};
    timer.start("write");
    WriteOptions wo;
    wo.binary = !o->common.ascii;
    if (format_from_path(o->output) == MeshFormat::PLY) {
      wo.fields = {{"signal", s2new}};
      show_field(wo, o->common, "signal");
    }
    write_mesh(o->output, out, wo);
    timer.stop();
    nlohmann::json r = start_report("transfer", o->source, src);
    r["target"] = o->target;
    r["output"] = o->output;
    r["parameters"] = {{"levels", o->emd.levels},
                       {"sd", o->emd.sd_threshold},
                       {"max_sift", o->emd.max_sift},
                       {"reconstruction", o->rec.json()}};
    r["decomposition"] = decomposition_json(d);
    add_timings(r, timer);
    if (o->common.json) emit(r);
    return 0;
  };
}

}  // namespace meshemd::cli
