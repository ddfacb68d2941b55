// meshemd render IN... -o OUT.png: pictures of meshes and of a per-vertex field, side by side,
// drawn without a display or a GPU (meshemd::render: OSMesa, FreeType, libpng; docs/render.md).
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "meshemd/errors.h"
#include "meshemd/render/render.h"

namespace meshemd::cli {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t at = s.find(sep); at != std::string::npos; at = s.find(sep, start)) {
    out.push_back(s.substr(start, at - start));
    start = at + 1;
  }
  out.push_back(s.substr(start));
  return out;
}

// "a,b" as two finite numbers; throws `expected` after the option and its value otherwise.
std::array<double, 2> number_pair(const std::string& option, const std::string& text, const std::string& expected) {
  const std::vector<std::string> parts = split(text, ',');
  const double a = parts.size() == 2 ? parse_number(parts[0]) : std::nan(""),
               b = parts.size() == 2 ? parse_number(parts[1]) : a;
  if (!std::isfinite(a) || !std::isfinite(b)) throw InvalidInput(option + " " + text + ": expected " + expected);
  return {a, b};
}

std::array<int, 2> image_size(const std::string& text) {
  const std::string expected = "--size " + text + ": expected WIDTHxHEIGHT in pixels, each from " +
                               std::to_string(RenderOptions::kMinSize) + " to " +
                               std::to_string(RenderOptions::kMaxSize) + " (e.g. 800x600)";
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  const std::vector<std::string> parts = split(lower, 'x');
  if (parts.size() != 2) throw InvalidInput(expected);
  std::array<int, 2> size{};
  for (int k = 0; k < 2; ++k) {
    const std::string& p = parts[static_cast<std::size_t>(k)];
    if (p.empty() || p.size() > 5 || !std::all_of(p.begin(), p.end(), [](unsigned char c) { return std::isdigit(c); }))
      throw InvalidInput(expected);
    size[static_cast<std::size_t>(k)] = std::stoi(p);
    if (size[static_cast<std::size_t>(k)] < RenderOptions::kMinSize ||
        size[static_cast<std::size_t>(k)] > RenderOptions::kMaxSize)
      throw InvalidInput(expected);
  }
  return size;
}

// --titles / --captions: one entry per input, separated by commas.
std::vector<std::string> per_input(const std::string& option, const std::string& text, std::size_t inputs) {
  std::vector<std::string> parts = split(text, ',');
  if (parts.size() != inputs)
    throw InvalidInput(option + " has " + std::to_string(parts.size()) + " entries for " + std::to_string(inputs) +
                       " input" + (inputs == 1 ? "" : "s") + " (one per input, separated by commas)");
  return parts;
}

}  // namespace

Runner register_render(CLI::App& app) {
  struct Opts {
    std::vector<std::string> inputs;
    std::string output, field, colormap = "coolwarm", range, view = "30,20", size, titles, captions, up = "y";
    std::string font = RenderOptions().font;
    double zoom = 1, feature_edges = 0;
    int columns = 0, antialias = RenderOptions().antialias;
    bool wireframe = false, flat = false, no_colorbar = false;
    CommonOptions common;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("render", kRenderHelp);
  cmd->add_option("inputs", o->inputs, "Input meshes, one panel each, in a row (or --columns per row)")->required();
  cmd->add_option("-o,--output", o->output, "Output .png")->required();
  cmd->add_option("--field", o->field, "Colour by this PLY vertex field (e.g. signal, imf1, residue), shared range");
  cmd->add_option("--colormap", o->colormap, "coolwarm (diverging) or viridis")
      ->check(CLI::IsMember({"coolwarm", "viridis"}))
      ->capture_default_str();
  cmd->add_option("--range", o->range,
                  "MIN,MAX of the colour map, for all panels (default: signed fields +-98th percentile of |value|, "
                  "others min..max)")
      ->type_name("MIN,MAX");
  cmd->add_option("--view", o->view, "AZIMUTH,ELEVATION in degrees (0,0: looking along -z with y up)")
      ->type_name("AZ,EL")
      ->capture_default_str();
  cmd->add_option("--up", o->up, "The world axis pointing up: y or z")
      ->check(CLI::IsMember({"y", "z"}))
      ->capture_default_str();
  cmd->add_option("--zoom", o->zoom, "Magnification over the fitted view (> 0)")->type_name("Z")->capture_default_str();
  cmd->add_option("--size", o->size,
                  "WIDTHxHEIGHT of the whole image in pixels (16 to 8192 each; default 800x600 for one panel, "
                  "480 pixels a panel for more)")
      ->type_name("WxH");
  CLI::Option* columns =
      cmd->add_option("--columns", o->columns, "Panels per row (default: all in one row)")->type_name("N");
  CLI::Option* titles =
      cmd->add_option("--titles", o->titles, "Comma-separated titles, one per input (default: the file names)");
  cmd->add_option("--captions", o->captions, "Comma-separated captions under the panels, one per input");
  cmd->add_flag("--wireframe", o->wireframe, "Draw every edge");
  cmd->add_option("--feature-edges", o->feature_edges,
                  "Draw edges whose dihedral angle exceeds DEG degrees, and boundary edges")
      ->type_name("DEG");
  cmd->add_flag("--flat", o->flat, "Flat shading (one normal per face) instead of smooth");
  cmd->add_flag("--no-colorbar", o->no_colorbar, "No colour bar under the panels");
  cmd->add_option("--antialias", o->antialias, "Supersampling factor, 1 to 4")->capture_default_str();
  cmd->add_option("--font", o->font, "TrueType font of the text")->capture_default_str();
  add_common_options(cmd, o->common, false);
  return [o, titles, columns]() {
    // The output first: a .png, not one of the inputs, in a folder that exists.
    std::string ext = std::filesystem::path(o->output).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext != ".png") throw IOError(o->output + ": the output of render must be a .png file");
    check_output_paths({o->output}, o->inputs);

    RenderOptions ro;
    const std::size_t n = o->inputs.size();
    if (columns->count() > 0 && (o->columns < 1 || static_cast<std::size_t>(o->columns) > n))
      throw InvalidInput("--columns must be from 1 to the number of inputs (" + std::to_string(n) + ")");
    const int grid_columns = columns->count() > 0 ? o->columns : static_cast<int>(n);
    const std::array<int, 2> size =
        o->size.empty() ? default_image_size(static_cast<int>(n), grid_columns) : image_size(o->size);
    ro.width = size[0];
    ro.height = size[1];
    const std::array<double, 2> view =
        number_pair("--view", o->view, "AZIMUTH,ELEVATION in degrees, elevation from -90 to 90 (e.g. 30,20)");
    if (view[1] < -90 || view[1] > 90)
      throw InvalidInput("--view " + o->view + ": the elevation must be from -90 to 90 degrees");
    ro.azimuth = view[0];
    ro.elevation = view[1];
    if (!(o->zoom > 0 && o->zoom <= 1000) || !std::isfinite(o->zoom))
      throw InvalidInput("--zoom must be a finite number > 0 and at most 1000");
    ro.zoom = o->zoom;
    ro.up = o->up == "z" ? UpAxis::Z : UpAxis::Y;
    ro.shading = o->flat ? Shading::Flat : Shading::Smooth;
    ro.wireframe = o->wireframe;
    if (!(o->feature_edges >= 0 && o->feature_edges <= 180))
      throw InvalidInput("--feature-edges must be an angle from 0 (none) to 180 degrees");
    ro.feature_angle = o->feature_edges;
    ro.colormap = o->colormap;
    if (!o->range.empty()) {
      const std::array<double, 2> r = number_pair("--range", o->range, "MIN,MAX, two finite numbers with MIN < MAX");
      if (!(r[0] < r[1])) throw InvalidInput("--range " + o->range + ": MIN must be below MAX");
      ro.range = r;
    }
    ro.colorbar = !o->no_colorbar;
    if (o->antialias < 1 || o->antialias > 4) throw InvalidInput("--antialias must be from 1 to 4");
    ro.antialias = o->antialias;
    ro.font = o->font;
    std::vector<std::string> title_of(n), caption_of(n);
    if (titles->count() > 0)
      title_of = per_input("--titles", o->titles, n);
    else
      for (std::size_t k = 0; k < n; ++k) title_of[k] = stem_of(o->inputs[k]);
    if (!o->captions.empty()) caption_of = per_input("--captions", o->captions, n);
    if (const std::string why = ro.validate(); !why.empty()) {
      // The options' names as the flags that set them.
      static const std::pair<const char*, const char*> kFlags[] = {{"width", "--size"},
                                                                   {"azimuth", "--view"},
                                                                   {"elevation", "--view"},
                                                                   {"zoom", "--zoom"},
                                                                   {"range", "--range"},
                                                                   {"colormap", "--colormap"},
                                                                   {"feature_angle", "--feature-edges"}};
      const std::string field = why.substr(0, why.find(' '));
      for (const auto& [name, flag] : kFlags)
        if (field == name) throw InvalidInput(flag + (": " + why));
      throw InvalidInput(why);
    }

    StageTimer timer = make_timer(o->common);
    timer.start("read");
    std::vector<MeshFile> files;
    std::vector<Eigen::VectorXd> fields(n);
    for (std::size_t k = 0; k < n; ++k) {
      files.push_back(read_input(o->inputs[k]));
      if (!o->field.empty()) {
        try {
          fields[k] = files.back().field(o->field).values;
        } catch (const InvalidInput& e) {
          throw InvalidInput(o->inputs[k] + ": " + e.what());
        }
      }
    }
    std::vector<Panel> panels(n);
    for (std::size_t k = 0; k < n; ++k) {
      panels[k].mesh = &files[k].mesh;
      panels[k].field = o->field.empty() ? nullptr : &fields[k];
      panels[k].field_name = o->field;
      panels[k].title = title_of[k];
      panels[k].caption = caption_of[k];
    }
    timer.start("render");
    // Mesa would keep the compiled shaders in ~/.cache/mesa_shader_cache; a command that writes
    // only its output asks it not to (unless the user's environment says otherwise). The same
    // pixels either way.
    ::setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
    RenderInfo info;
    const Image image = render_panels(panels, grid_columns, ro, &info);
    timer.start("write");
    write_png(o->output, image);
    timer.stop();

    nlohmann::json inputs = nlohmann::json::array(), panel_json = nlohmann::json::array();
    for (std::size_t k = 0; k < n; ++k) {
      inputs.push_back({{"input", o->inputs[k]},
                        {"vertices", files[k].mesh.num_vertices()},
                        {"faces", files[k].mesh.num_faces()},
                        {"read", read_report_json(files[k].report)}});
      const RenderInfo::Viewport& v = info.viewports[k];
      panel_json.push_back({{"input", o->inputs[k]},
                            {"title", title_of[k]},
                            {"caption", caption_of[k]},
                            {"viewport", {v.x, v.y, v.width, v.height}}});
    }
    nlohmann::json parameters = {{"field", o->field.empty() ? nlohmann::json() : nlohmann::json(o->field)},
                                 {"colormap", ro.colormap},
                                 {"view", {ro.azimuth, ro.elevation}},
                                 {"up", o->up},
                                 {"zoom", ro.zoom},
                                 {"shading", o->flat ? "flat" : "smooth"},
                                 {"wireframe", ro.wireframe},
                                 {"feature_edges", ro.feature_angle},
                                 {"colorbar", ro.colorbar},
                                 {"columns", grid_columns},
                                 {"antialias", info.antialias}};
    if (info.has_field) {
      parameters["range"] = {info.range_min, info.range_max};
      parameters["range_source"] = ro.range ? "given" : "values";
    }
    nlohmann::json r = {{"command", "render"},
                        {"inputs", inputs},
                        {"output", o->output},
                        {"image", {{"width", image.width}, {"height", image.height}}},
                        {"panels", panel_json},
                        {"parameters", parameters},
                        {"pixels_per_unit", info.pixels_per_unit},
                        {"renderer", info.renderer}};
    add_timings(r, timer);
    if (o->common.json) emit(r);
    return 0;
  };
}

}  // namespace meshemd::cli
