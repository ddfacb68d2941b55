// meshemd info IN: counts, components, boundary loops, genus, mean edge length, bounding box,
// and the problems found in the file.
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "meshemd/operators/surface_operators.h"

namespace meshemd::cli {

Runner register_info(CLI::App& app) {
  struct Opts {
    std::string input;
    CommonOptions common;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("info", "Counts, topology, size and problems of a mesh");
  cmd->add_option("input", o->input, "Mesh file (.off .obj .ply .stl)")->required();
  add_common_options(cmd, o->common, false);
  return [o]() {
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile file = read_input(o->input, false);
    timer.start("topology");
    const SurfaceOperators ops = build_surface_operators(file.mesh);
    timer.stop();
    const MeshTopology& t = ops.topology;
    nlohmann::json r = start_report("info", o->input, file);
    const Eigen::RowVector3d lo = file.mesh.V.colwise().minCoeff(), hi = file.mesh.V.colwise().maxCoeff();
    std::vector<int> loop_sizes;
    for (const auto& l : t.boundary_loops) loop_sizes.push_back(static_cast<int>(l.size()));
    r["edges"] = t.num_edges;
    r["components"] = t.num_components - t.num_isolated_vertices;
    r["boundary_loops"] = t.boundary_loops.size();
    r["boundary_loop_sizes"] = loop_sizes;
    r["boundary_vertices"] = ops.boundary_vertices.size();
    r["genus"] = genus(t);
    r["mean_edge_length"] = ops.mean_edge_length;
    r["bounding_box"] = {
        {"min", {lo[0], lo[1], lo[2]}}, {"max", {hi[0], hi[1], hi[2]}}, {"diagonal", (hi - lo).norm()}};
    r["fields"] = nlohmann::json::array();
    for (const auto& f : file.fields) r["fields"].push_back(f.name);
    nlohmann::json problems = {{"unreferenced_vertices", file.report.unreferenced_vertices},
                               {"duplicate_faces_removed", file.report.duplicate_faces_removed},
                               {"degenerate_faces_removed", file.report.degenerate_faces_removed},
                               {"polygons_triangulated", file.report.polygons_triangulated},
                               {"zero_area_triangles", ops.degenerate_triangles},
                               {"nonmanifold_edges", t.num_nonmanifold_edges},
                               {"nonmanifold_vertices", t.num_nonmanifold_vertices},
                               {"inconsistently_oriented_edges", t.num_inconsistent_edges}};
    r["problems"] = problems;
    add_timings(r, timer);
    if (o->common.json) {
      emit(r);
      return 0;
    }
    std::printf("%s\n", o->input.c_str());
    std::printf("  format            %s%s\n", file.report.format.c_str(), file.report.binary ? " (binary)" : "");
    std::printf("  vertices          %d\n  faces             %d\n  edges             %d\n", file.mesh.num_vertices(),
                file.mesh.num_faces(), t.num_edges);
    std::printf("  components        %d\n", t.num_components - t.num_isolated_vertices);
    std::printf("  boundary loops    %zu (%zu boundary vertices)\n", t.boundary_loops.size(),
                ops.boundary_vertices.size());
    std::printf("  genus             %d\n", genus(t));
    std::printf("  mean edge length  %.6g\n", ops.mean_edge_length);
    std::printf("  bounding box      [%.6g %.6g %.6g] - [%.6g %.6g %.6g], diagonal %.6g\n", lo[0], lo[1], lo[2], hi[0],
                hi[1], hi[2], (hi - lo).norm());
    if (!file.fields.empty()) {
      std::printf("  fields           ");
      for (const auto& f : file.fields) std::printf(" %s", f.name.c_str());
      std::printf("\n");
    }
    bool any = false;
    for (auto it = problems.begin(); it != problems.end(); ++it)
      if (it.value().get<int>() > 0) {
        if (!any) std::printf("  problems:\n");
        any = true;
        std::printf("    %-30s %d\n", it.key().c_str(), it.value().get<int>());
      }
    if (!any) std::printf("  problems          none found\n");
    return 0;
  };
}

}  // namespace meshemd::cli
