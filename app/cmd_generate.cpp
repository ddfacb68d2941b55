// meshemd generate / subdivide: meshes made in code (test and benchmark models).
#include <cmath>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "meshemd/errors.h"
#include "meshemd/generators/generators.h"

namespace meshemd::cli {

namespace {
// Each subdivision step makes four faces of one: refuses a result above kMaxFaces faces
// (about 25M vertices, several GB) before any work.
constexpr double kMaxFaces = 50e6;
void check_subdivided_size(int faces, int times, const char* option) {
  if (static_cast<double>(faces) * std::pow(4.0, times) > kMaxFaces)
    throw InvalidInput(std::string(option) + " " + std::to_string(times) + " would make more than 50,000,000 faces (" +
                       std::to_string(faces) + " faces now)");
}
}  // namespace

Runner register_generate(CLI::App& app) {
  struct Opts {
    std::string shape, output;
    int subdivisions = 0, rings = 32, segments = 64;
    double radius = 1.0;
    CommonOptions common;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "generate", "Write a generated mesh (octahedron, cube, icosphere, uv-sphere, torus, disk, hemisphere)");
  cmd->add_option("shape", o->shape, "Shape")
      ->required()
      ->check(CLI::IsMember({"octahedron", "cube", "icosphere", "uv-sphere", "torus", "disk", "hemisphere"}));
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  cmd->add_option("--subdivide", o->subdivisions, "1:4 midpoint subdivisions (icosphere: refinements)")
      ->capture_default_str();
  cmd->add_option("--rings", o->rings, "Rings (uv-sphere, torus, disk, hemisphere)")->capture_default_str();
  cmd->add_option("--segments", o->segments, "Segments (uv-sphere, torus, disk, hemisphere)")->capture_default_str();
  cmd->add_option("--radius", o->radius, "Radius")->capture_default_str();
  add_common_options(cmd, o->common, true);
  return [o]() {
    check_output(o->output, {});
    if (o->subdivisions < 0 || o->subdivisions > 10) throw InvalidInput("--subdivide must be from 0 to 10");
    if (o->rings < 3 || o->segments < 3 || o->rings > 4096 || o->segments > 4096)
      throw InvalidInput("--rings and --segments must be from 3 to 4096");
    // Up to 1e40: the mesh's coordinates must stay far within the 1e50 every command accepts.
    if (!(o->radius > 0 && o->radius <= 1e40)) throw InvalidInput("--radius must be a number > 0 and at most 1e40");
    const std::string& shape = o->shape;
    const int base_faces = shape == "octahedron"  ? 8
                           : shape == "cube"      ? 12
                           : shape == "icosphere" ? 20
                                                  : 2 * o->rings * o->segments;
    check_subdivided_size(base_faces, o->subdivisions, "--subdivide");
    Mesh m;
    const std::string& s = o->shape;
    if (s == "octahedron")
      m = midpoint_subdivide(octahedron(o->radius), o->subdivisions);
    else if (s == "cube")
      m = midpoint_subdivide(cube(), o->subdivisions);
    else if (s == "icosphere")
      m = icosphere(o->subdivisions, o->radius);
    else if (s == "uv-sphere")
      m = midpoint_subdivide(uv_sphere(o->rings, o->segments, o->radius), o->subdivisions);
    else if (s == "torus")
      m = midpoint_subdivide(torus(o->rings, o->segments, o->radius, 0.3 * o->radius), o->subdivisions);
    else if (s == "disk")
      m = midpoint_subdivide(disk(o->rings, o->segments, o->radius), o->subdivisions);
    else
      m = midpoint_subdivide(hemisphere(o->rings, o->segments, o->radius), o->subdivisions);
    WriteOptions wo;
    wo.binary = !o->common.ascii;
    write_mesh(o->output, m, wo);
    if (o->common.json)
      emit({{"command", "generate"},
            {"shape", s},
            {"output", o->output},
            {"vertices", m.num_vertices()},
            {"faces", m.num_faces()}});
    return 0;
  };
}

Runner register_subdivide(CLI::App& app) {
  struct Opts {
    std::string input, output, scheme = "loop";
    int times = 1;
    CommonOptions common;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("subdivide", "Loop or 1:4 midpoint subdivision");
  cmd->add_option("input", o->input, "Input mesh")->required();
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  cmd->add_option("--scheme", o->scheme, "loop or midpoint")
      ->check(CLI::IsMember({"loop", "midpoint"}))
      ->capture_default_str();
  cmd->add_option("--times", o->times, "Number of subdivision steps")->capture_default_str();
  add_common_options(cmd, o->common, true);
  return [o]() {
    check_output(o->output, {o->input});
    StageTimer timer = make_timer(o->common);
    timer.start("read");
    const MeshFile file = read_input(o->input);
    if (o->times < 0) throw InvalidInput("--times must be >= 0");
    check_subdivided_size(file.mesh.num_faces(), o->times, "--times");
    timer.start("subdivide");
    const Mesh m = o->scheme == "loop" ? loop_subdivide(file.mesh, o->times) : midpoint_subdivide(file.mesh, o->times);
    timer.start("write");
    WriteOptions wo;
    wo.binary = !o->common.ascii;
    write_mesh(o->output, m, wo);
    timer.stop();
    nlohmann::json r = start_report("subdivide", o->input, file);
    r["output"] = o->output;
    r["output_vertices"] = m.num_vertices();
    r["output_faces"] = m.num_faces();
    add_timings(r, timer);
    if (o->common.json) emit(r);
    return 0;
  };
}

}  // namespace meshemd::cli
