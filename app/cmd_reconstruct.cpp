// meshemd reconstruct IN FIELDS.ply --field NAME -o OUT: rebuilds IN's surface from a
// per-vertex signal (paper §5), e.g. one edited in another program.
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "front_door.h"
#include "meshemd/errors.h"
#include "meshemd/linalg/cholesky_solver.h"
#include "meshemd/operations/reconstruct.h"

namespace meshemd::cli {

// Translates: the flags of reconstruction_parameters() to the library's reconstruct().
Runner register_reconstruct(CLI::App& app) {
  struct Opts {
    std::string input, fields, field = "signal", output;
    CommonOptions common;
    std::shared_ptr<ParameterFlags> flags;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("reconstruct", "Rebuild a surface from a per-vertex signal (Eq. 16-18)");
  cmd->add_option("input", o->input, "The mesh whose surface is rebuilt")->required();
  cmd->add_option("fields", o->fields, "PLY with the per-vertex signal (same vertex count)")->required();
  cmd->add_option("--field", o->field, "Name of the vertex property holding the signal")->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Output mesh (.off .obj .ply .stl)")->required();
  o->flags = add_parameters(cmd, reconstruction_parameters());
  add_common_options(cmd, o->common, true);
  return [o]() {
    check_output(o->output, {o->input, o->fields});
    const Arguments args = arguments_of(*o->flags);
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile file = read_input(o->input);
    const MeshFile fields = read_input(o->fields, false);
    if (fields.mesh.num_vertices() != file.mesh.num_vertices())
      throw InvalidInput(o->fields + ": has " + std::to_string(fields.mesh.num_vertices()) + " vertices but " +
                         o->input + " has " + std::to_string(file.mesh.num_vertices()));
    const Eigen::VectorXd s_new = fields.field(o->field).values;
    timer.start("reconstruct");
    const ReconstructOutcome out = reconstruct(file.mesh, s_new, args);
    timer.start("write");
    WriteOptions wo;
    wo.binary = !o->common.ascii;
    write_mesh(o->output, out.mesh, wo);
    timer.stop();
    const DisplacementStats& d = out.displacement;
    const double h = out.mean_edge_length > 0 ? out.mean_edge_length : 1.0;
    nlohmann::json r = start_report("reconstruct", o->input, file);
    r["fields_file"] = o->fields;
    r["field"] = o->field;
    r["output"] = o->output;
    nlohmann::json params = nlohmann::json::object();
    for (const auto& [name, value] : out.settings) params[name] = value;
    params["solver"] = CholeskySolver::backend();
    r["parameters"] = params;
    r["displacement_mean_edge_lengths"] = {{"mean", d.mean / h},
                                           {"max", d.max / h},
                                           {"boundary_mean", d.boundary_mean / h},
                                           {"boundary_max", d.boundary_max / h}};
    r["cg_iterations"] = out.stats.cg_iterations;
    r["relative_residual"] = out.stats.relative_residual;
    add_timings(r, timer);
    if (o->common.json) emit(r);
    return 0;
  };
}

}  // namespace meshemd::cli
