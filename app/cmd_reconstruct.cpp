// meshemd reconstruct IN FIELDS.ply --field NAME -o OUT: rebuilds IN's surface from a
// per-vertex signal (paper §5), e.g. one edited in another program.
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "meshemd/errors.h"
#include "meshemd/linalg/cholesky_solver.h"
#include "meshemd/reconstruct/reconstruct.h"

namespace meshemd::cli {

Runner register_reconstruct(CLI::App& app) {
  struct Opts {
    std::string input, fields, field = "signal", output, target = "delta";
    ReconstructionOptions rec;
    std::string boundary_rows = "normal-plane";
    CommonOptions common;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("reconstruct", "Rebuild a surface from a per-vertex signal (Eq. 16-18)");
  cmd->add_option("input", o->input, "The mesh whose surface is rebuilt")->required();
  cmd->add_option("fields", o->fields, "PLY with the per-vertex signal (same vertex count)")->required();
  cmd->add_option("--field", o->field, "Name of the vertex property holding the signal")->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Output mesh (.off .obj .ply .stl)")->required();
  cmd->add_option("--target", o->target,
                  "Laplacian target: delta = Δv + (s'-s)n (exact for s'=s), paper = s'n (Eq. 16)")
      ->check(CLI::IsMember({"paper", "delta"}))
      ->capture_default_str();
  cmd->add_option("--mu", o->rec.mu, "μ: weight of interior vertex positions")->capture_default_str();
  cmd->add_option("--nu", o->rec.nu, "ν: weight of boundary vertex positions")->capture_default_str();
  cmd->add_option("--boundary-rows", o->boundary_rows, "Boundary Laplacian rows: normal-plane (§3), normal-line, plain")
      ->check(CLI::IsMember({"plain", "normal-plane", "normal-line"}))
      ->capture_default_str();
  add_common_options(cmd, o->common, true);
  return [o]() {
    check_output(o->output, {o->input, o->fields});
    o->rec.boundary_rows = parse_boundary_rows(o->boundary_rows);
    check_valid(o->rec.validate());
    const ReconstructionTarget target = parse_reconstruction_target(o->target);
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile file = read_input(o->input);
    const MeshFile fields = read_input(o->fields, false);
    if (fields.mesh.num_vertices() != file.mesh.num_vertices())
      throw InvalidInput(o->fields + ": has " + std::to_string(fields.mesh.num_vertices()) + " vertices but " +
                         o->input + " has " + std::to_string(file.mesh.num_vertices()));
    const Eigen::VectorXd s_new = fields.field(o->field).values;
    timer.start("operators");
    const SurfaceOperators ops = build_surface_operators(file.mesh);
    timer.start("factorize");
    const SurfaceReconstructor rec(file.mesh, ops, o->rec);
    timer.start("solve");
    Mesh out{rec.reconstruct(s_new, target), file.mesh.F};
    timer.start("write");
    WriteOptions wo;
    wo.binary = !o->common.ascii;
    write_mesh(o->output, out, wo);
    timer.stop();
    const DisplacementStats d = displacement_stats(file.mesh.V, out.V, ops.boundary_vertices);
    const double h = ops.mean_edge_length > 0 ? ops.mean_edge_length : 1.0;
    nlohmann::json r = start_report("reconstruct", o->input, file);
    r["fields_file"] = o->fields;
    r["field"] = o->field;
    r["output"] = o->output;
    r["parameters"] = {{"target", target_name(target)},
                       {"mu", o->rec.mu},
                       {"nu", o->rec.nu},
                       {"boundary_rows", boundary_rows_name(o->rec.boundary_rows)},
                       {"solver", CholeskySolver::backend()}};
    r["displacement_mean_edge_lengths"] = {{"mean", d.mean / h},
                                           {"max", d.max / h},
                                           {"boundary_mean", d.boundary_mean / h},
                                           {"boundary_max", d.boundary_max / h}};
    r["cg_iterations"] = rec.last_stats().cg_iterations;
    r["relative_residual"] = rec.last_stats().relative_residual;
    add_timings(r, timer);
    if (o->common.json) emit(r);
    return 0;
  };
}

}  // namespace meshemd::cli
