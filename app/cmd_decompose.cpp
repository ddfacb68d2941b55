// meshemd decompose IN -o OUT.ply [--meshes DIR] and meshemd filter IN -o OUT --gains G | --preset
// NAME: the front door's DecomposedSurface (meshemd/operations/filter.h) translated: the flags of
// decomposition_parameters() and filter_parameters(), the outcome to files and the report.
#include <filesystem>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "front_door.h"
#include "meshemd/errors.h"
#include "meshemd/operations/filter.h"

namespace meshemd::cli {

namespace {

// Progress of the decomposition on the timer (a terminal's stderr).
DecompositionProgress progress_of(StageTimer& timer) {
  return [&timer](const std::string& stage, int level, int iteration, double value) {
    if (level == 0) {
      timer.start(stage);
    } else if (timer.showing()) {
      timer.note(stage == "emd"
                     ? "IMF " + std::to_string(level) + ", sifting " + std::to_string(iteration) + ", SD " +
                           std::to_string(value)
                     : "level " + std::to_string(level) + ": " + std::to_string(static_cast<int>(value)) + " maxima");
    }
  };
}

nlohmann::json settings_json(const std::vector<std::pair<std::string, std::string>>& settings) {
  nlohmann::json p = nlohmann::json::object();
  for (const auto& [name, value] : settings) p[name] = value;
  return p;
}

void decomposition_report(nlohmann::json& r, const DecomposedSurface& s) {
  r["parameters"] = settings_json(s.settings());
  if (s.method() == "coords") {
    const CoordinateDecomposition& d = s.coordinates();
    r["decomposition"] = {{"x", decomposition_json(d.axis[0])},
                          {"y", decomposition_json(d.axis[1])},
                          {"z", decomposition_json(d.axis[2])}};
  } else {
    r["decomposition"] = decomposition_json(s.decomposition());
  }
  if (s.method() == "fpmd") {
    r["feature_vertices"] = s.features().size();
    r["held_vertices"] = s.held_vertices().size();
  }
}

}  // namespace

Runner register_decompose(CLI::App& app) {
  struct Opts {
    std::string input, output, meshes;
    CommonOptions common;
    std::shared_ptr<ParameterFlags> flags;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("decompose", "Decompose the signal into IMFs + residue (Algorithm 1 or 2)");
  cmd->add_option("input", o->input, "Input mesh")->required();
  cmd->add_option("-o,--output", o->output, "Output .ply with fields signal, imf1..K, residue (fpmd: + feature)")
      ->required();
  o->flags = add_parameters(cmd, decomposition_parameters());
  cmd->add_option("--meshes", o->meshes,
                  "Folder for the meshes of each IMF plus the residue, and of the residue (Fig. 3)");
  add_common_options(cmd, o->common, true);
  return [o]() {
    const Arguments args = arguments_of(*o->flags);
    // Every output before any work: the fields mesh and, with --meshes, one mesh per level and
    // the residue's, all written at the end or none.
    const std::string stem = stem_of(o->input);
    auto level_mesh = [&](const std::string& name) {
      return (std::filesystem::path(o->meshes) / (stem + "_" + name + ".ply")).string();
    };
    // The level files' names need the method and the levels before the library runs: as given,
    // or the library's declared defaults.
    auto given_or_default = [&](const char* name) -> Value {
      const Value* v = find_argument(args, name);
      return v ? *v : Value(find_parameter(decomposition_parameters(), name).default_text);
    };
    const std::string method = std::get<std::string>(given_or_default("method"));
    const int levels = static_cast<int>(
        integer_value(find_parameter(decomposition_parameters(), "levels"), given_or_default("levels")));
    const std::string prefix = method == "coords" ? "coords_" : "";
    std::vector<std::string> outputs{o->output};
    // The --meshes folder is made as mkdir -p would, and taken away again (the folders this
    // made, if still empty) when the command does not succeed: a refused command leaves nothing.
    struct MadeFolders {
      std::vector<std::filesystem::path> made;  // outermost first
      std::vector<int> slots;                   // the signal handler's too
      bool keep = false;
      ~MadeFolders() {
        std::error_code ec;
        if (!keep)
          for (auto it = made.rbegin(); it != made.rend(); ++it) std::filesystem::remove(*it, ec);  // only if empty
        for (int k : slots) unregister_cleanup_path(k);
      }
    };
    MadeFolders made;
    if (!o->meshes.empty()) {
      std::error_code ec;
      if (std::filesystem::exists(o->meshes, ec) && !std::filesystem::is_directory(o->meshes, ec))
        throw IOError(o->meshes + ": is a file, not a folder (--meshes)");
      std::vector<std::filesystem::path> missing;
      for (std::filesystem::path p = std::filesystem::absolute(o->meshes, ec).lexically_normal();
           !p.empty() && !std::filesystem::exists(p, ec); p = p.parent_path()) {
        missing.insert(missing.begin(), p);
        if (p == p.parent_path()) break;
      }
      std::filesystem::create_directories(o->meshes, ec);  // as mkdir -p
      if (ec) throw IOError(o->meshes + ": cannot create the folder (" + ec.message() + ")");
      made.made = missing;
      for (const auto& p : missing) made.slots.push_back(register_cleanup_path(p.string()));
      for (int k = 1; k <= levels; ++k) outputs.push_back(level_mesh(prefix + "imf" + std::to_string(k)));
      outputs.push_back(level_mesh(prefix + "residue"));
    }
    require_ply_output(o->output);  // (the level meshes are PLY by name)
    std::vector<std::string> inputs = files_of(*o->flags);
    inputs.push_back(o->input);
    check_outputs(outputs, inputs);
    StagedOutputs staged;
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile file = read_input(o->input);
    const Mesh& mesh = file.mesh;
    nlohmann::json r = start_report("decompose", o->input, file);
    r["output"] = o->output;
    const DecomposedSurface s(mesh, args, progress_of(timer));
    decomposition_report(r, s);
    timer.start("write");
    WriteOptions wo;
    wo.binary = !o->common.ascii;
    if (s.method() == "coords") {
      const CoordinateDecomposition& d = s.coordinates();
      const char* axis = "xyz";
      for (int c = 0; c < 3; ++c) {
        const Decomposition& a = d.axis[static_cast<size_t>(c)];
        for (size_t k = 0; k < a.imfs.size(); ++k)
          wo.fields.push_back({std::string(1, axis[c]) + "_imf" + std::to_string(k + 1), a.imfs[k]});
        wo.fields.push_back({std::string(1, axis[c]) + "_residue", a.residue});
      }
    } else {
      const Decomposition& d = s.decomposition();
      wo.fields = {{"signal", s.signal()}};
      for (size_t k = 0; k < d.imfs.size(); ++k) wo.fields.push_back({"imf" + std::to_string(k + 1), d.imfs[k]});
      wo.fields.push_back({"residue", d.residue});
      if (s.method() == "fpmd") {
        Eigen::VectorXd mark = Eigen::VectorXd::Zero(mesh.num_vertices());
        for (int v : s.features()) mark[v] = 1;
        wo.fields.push_back({"feature", mark});
      }
      show_field(wo, o->common, "signal");
    }
    staged.write_mesh(o->output, mesh, wo);
    if (!o->meshes.empty()) {
      timer.start("reconstruct");
      for (const auto& [name, mesh_and_signal] : s.level_meshes()) {
        WriteOptions mw;
        mw.binary = wo.binary;
        if (mesh_and_signal.second.size()) {
          mw.fields = {{"signal", mesh_and_signal.second}};
          show_field(mw, o->common, "signal");
        }
        staged.write_mesh(level_mesh(prefix + name), Mesh{mesh_and_signal.first, mesh.F}, mw);
      }
    }
    staged.commit();  // every output written: now into place
    made.keep = true;
    timer.stop();
    add_timings(r, timer);
    if (o->common.json) emit(r);
    return 0;
  };
}

Runner register_filter(CLI::App& app) {
  struct Opts {
    std::string input, output, region_field;
    CommonOptions common;
    std::shared_ptr<ParameterFlags> decomposition, filter;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("filter", "Scale IMFs by gains and rebuild the surface (Eq. 19)");
  cmd->add_option("input", o->input, "Input mesh")->required();
  cmd->add_option("-o,--output", o->output,
                  "Output mesh; with several filters, OUT's stem gets _1, _2, ... in the order given")
      ->required();
  o->decomposition = add_parameters(cmd, decomposition_parameters(), {"laplacian_target"});
  o->filter = add_parameters(cmd, filter_parameters(), {"region_weights"});
  cmd->add_option("--region-field", o->region_field, "Region weights in [0,1] from a PLY field: FILE.ply:NAME");
  add_common_options(cmd, o->common, true);
  return [o]() {
    const Arguments dargs = arguments_of(*o->decomposition);
    Arguments fargs = arguments_of(*o->filter);
    // (the filter's --laplacian-target is the decomposition's too: its reconstruction's)
    int filters = 0;
    for (const Argument& a : fargs) filters += a.name == "gains" || a.name == "preset";
    std::vector<std::string> outputs;
    if (filters <= 1) {
      outputs.push_back(o->output);
    } else {
      const std::filesystem::path p(o->output);
      for (int i = 0; i < filters; ++i)
        outputs.push_back(
            (p.parent_path() / (p.stem().string() + "_" + std::to_string(i + 1) + p.extension().string())).string());
    }
    const std::string region_file =
        o->region_field.empty() ? std::string() : o->region_field.substr(0, o->region_field.rfind(':'));
    std::vector<std::string> inputs = files_of(*o->decomposition);
    for (const std::string& f : files_of(*o->filter)) inputs.push_back(f);
    inputs.push_back(o->input);
    inputs.push_back(region_file);
    check_outputs(outputs, inputs);
    StagedOutputs staged;
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile file = read_input(o->input);
    const Mesh& mesh = file.mesh;
    if (!o->region_field.empty()) {  // the field's values are the region's weights
      const size_t colon = o->region_field.rfind(':');
      if (colon == std::string::npos) throw InvalidInput("--region-field expects FILE.ply:NAME");
      const MeshFile wf = read_input(region_file, false);
      if (wf.mesh.num_vertices() != mesh.num_vertices())
        throw InvalidInput(region_file + ": vertex count differs from " + o->input);
      const Eigen::VectorXd w = wf.field(o->region_field.substr(colon + 1)).values;
      fargs.push_back({"region_weights", std::vector<double>(w.data(), w.data() + w.size())});
    }
    nlohmann::json r = start_report("filter", o->input, file);
    const DecomposedSurface s(mesh, dargs, progress_of(timer));
    decomposition_report(r, s);
    timer.start("filter");
    const std::vector<FilterResult> results = s.filter(fargs);
    WriteOptions wo;
    wo.binary = !o->common.ascii;
    nlohmann::json list = nlohmann::json::array();
    for (size_t i = 0; i < results.size(); ++i) {
      const FilterResult& f = results[i];
      WriteOptions fw = wo;
      if (format_from_path(outputs[i]) == MeshFormat::PLY && f.signal.size()) {
        fw.fields = {{"signal", f.signal}};
        show_field(fw, o->common, "signal");
      }
      staged.write_mesh(outputs[i], Mesh{f.V, mesh.F}, fw);
      list.push_back({{"filter", f.name},
                      {"gains", f.gains},
                      {"output", outputs[i]},
                      {"mean_displacement_edges", f.mean_displacement},
                      {"cg_iterations", f.cg_iterations}});
    }
    staged.commit();  // every output written: now into place
    timer.stop();
    r["filters"] = list;
    add_timings(r, timer);
    if (o->common.json) emit(r);
    return 0;
  };
}

}  // namespace meshemd::cli
