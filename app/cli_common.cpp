#include "cli_common.h"

#include <filesystem>
#include <iostream>

#include "meshemd/core/errors.h"

namespace meshemd::cli {

void add_common_options(CLI::App* cmd, CommonOptions& common, bool writes_mesh) {
  cmd->add_flag("--json", common.json, "Print a machine-readable JSON report on stdout");
  cmd->add_flag("-q,--quiet", common.quiet, "No progress messages on stderr");
  if (writes_mesh)
    cmd->add_flag("--ascii", common.ascii, "Write ASCII instead of binary PLY/STL");
}

nlohmann::json read_report_json(const ReadReport& r) {
  return {{"format", r.format},
          {"binary", r.binary},
          {"polygons_triangulated", r.polygons_triangulated},
          {"degenerate_faces_removed", r.degenerate_faces_removed},
          {"duplicate_faces_removed", r.duplicate_faces_removed},
          {"unreferenced_vertices", r.unreferenced_vertices},
          {"welded_vertices", r.welded_vertices}};
}

nlohmann::json start_report(const std::string& command, const std::string& input,
                            const MeshFile& file) {
  return {{"command", command},
          {"input", input},
          {"vertices", file.mesh.num_vertices()},
          {"faces", file.mesh.num_faces()},
          {"read", read_report_json(file.report)}};
}

void add_timings(nlohmann::json& report, const StageTimer& timer) {
  nlohmann::json t = nlohmann::json::object();
  for (const auto& [name, s] : timer.stages()) t[name] = s;
  t["total"] = timer.total();
  report["timings_s"] = t;
}

void emit(const nlohmann::json& report) { std::cout << report.dump(2) << std::endl; }

void check_output(const std::string& output, const std::vector<std::string>& inputs,
                  bool require_ply) {
  const MeshFormat f = format_from_path(output);
  if (require_ply && f != MeshFormat::PLY)
    throw IOError(output + ": this command writes per-vertex fields, so the output must be .ply");
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const auto& in : inputs)
    if (fs::exists(output, ec) && fs::equivalent(fs::path(in), fs::path(output), ec))
      throw IOError(output + ": refusing to overwrite the input file");
  const fs::path parent = fs::path(output).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw IOError(output + ": folder '" + parent.string() + "' does not exist");
}

StageTimer make_timer(const CommonOptions& common) {
  return StageTimer(!common.quiet && stderr_is_terminal());
}

}  // namespace meshemd::cli
