// meshemd signal IN -o OUT.ply: the measure of mean curvature s (paper Eq. 4) as a vertex
// property 'signal', with coolwarm vertex colours.
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "meshemd/operators/signal.h"

namespace meshemd::cli {

Runner register_signal(CLI::App& app) {
  struct Opts {
    std::string input, output;
    std::string boundary_rows = "normal-plane";
    CommonOptions common;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("signal", "Compute the mean-curvature signal s = Δv·n (Eq. 4)");
  cmd->add_option("input", o->input, "Input mesh")->required();
  cmd->add_option("-o,--output", o->output, "Output .ply with vertex property 'signal'")->required();
  cmd->add_option("--boundary-rows", o->boundary_rows,
                  "Boundary Laplacian rows: normal-plane (1-ring projected on the boundary's "
                  "normal plane, §3), normal-line, plain")
      ->check(CLI::IsMember({"plain", "normal-plane", "normal-line"}))
      ->capture_default_str();
  add_common_options(cmd, o->common, true);
  return [o]() {
    check_output(o->output, {o->input}, true);
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile file = read_input(o->input);
    timer.start("operators");
    const SurfaceOperators ops = build_surface_operators(file.mesh);
    timer.start("signal");
    SignalOptions so;
    so.boundary_rows = parse_boundary_rows(o->boundary_rows);
    const Eigen::VectorXd s = mean_curvature_signal(ops, file.mesh.V, so);
    timer.start("write");
    WriteOptions wo;
    wo.binary = !o->common.ascii;
    wo.fields = {{"signal", s}};
    show_field(wo, o->common, "signal");
    write_mesh(o->output, file.mesh, wo);
    timer.stop();
    nlohmann::json r = start_report("signal", o->input, file);
    r["output"] = o->output;
    r["parameters"] = {{"boundary_rows", boundary_rows_name(so.boundary_rows)}, {"normals", "area-weighted"}};
    r["signal"] = {{"min", s.minCoeff()}, {"max", s.maxCoeff()}, {"mean", s.mean()}};
    add_timings(r, timer);
    if (o->common.json) emit(r);
    return 0;
  };
}

}  // namespace meshemd::cli
