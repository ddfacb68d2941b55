// The renderer (meshemd::render, docs/render.md): facts about the pictures, not snapshots.
#include <gtest/gtest.h>
#include <png.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <set>

#include "meshemd/errors.h"
#include "meshemd/generators/generators.h"
#include "meshemd/io/mesh_io.h"
#include "meshemd/render/render.h"

namespace meshemd {
namespace {

// Mesa's shader cache stays out of the home folder while the tests run (the pixels do not
// depend on it).
[[maybe_unused]] const bool kNoShaderCache = ::setenv("MESA_SHADER_CACHE_DISABLE", "true", 0) == 0;

std::string tmp_path(const std::string& name) { return std::string(MESHEMD_TMP_DIR) + "/render_" + name; }

RenderOptions head_on(int width = 400, int height = 400) {
  RenderOptions o;
  o.width = width;
  o.height = height;
  o.azimuth = 0;
  o.elevation = 0;
  o.colorbar = false;
  return o;
}

bool is(const std::array<std::uint8_t, 3>& p, const std::array<std::uint8_t, 3>& c) { return p == c; }

// Pixels of a viewport that differ from the background by more than a few levels.
int covered_pixels(const Image& img, const RenderInfo::Viewport& v, const std::array<std::uint8_t, 3>& bg,
                   Eigen::Vector2d* centroid = nullptr) {
  int count = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int y = v.y; y < v.y + v.height; ++y)
    for (int x = v.x; x < v.x + v.width; ++x) {
      const auto p = img.pixel(x, y);
      bool differs = false;
      for (int k = 0; k < 3; ++k) differs = differs || std::abs(p[k] - bg[k]) > 4;
      if (differs) {
        ++count;
        sum += Eigen::Vector2d(x + 0.5, y + 0.5);
      }
    }
  if (centroid) *centroid = sum / std::max(count, 1);
  return count;
}

std::vector<unsigned char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Render, UnitSphereHeadOnCoversItsProjectedDisk) {
  const Mesh sphere = icosphere(5);
  RenderInfo info;
  const RenderOptions o = head_on();
  const Image img = render_mesh(sphere, nullptr, o, &info);
  ASSERT_EQ(img.width, 400);
  ASSERT_EQ(img.height, 400);
  ASSERT_EQ(info.viewports.size(), 1u);
  // The fitted view: the sphere's extent (radius 1) with a 5 % margin fills the height.
  EXPECT_NEAR(info.pixels_per_unit, 200.0 / 1.05, 0.01 * 200.0);
  Eigen::Vector2d centroid;
  const double area = covered_pixels(img, info.viewports[0], o.background, &centroid);
  const double expected = std::numbers::pi * info.pixels_per_unit * info.pixels_per_unit;
  EXPECT_NEAR(area / expected, 1.0, 0.02) << area << " pixels, disk of " << expected;
  EXPECT_NEAR(centroid.x(), 200.0, 1.0);
  EXPECT_NEAR(centroid.y(), 200.0, 1.0);
  const Eigen::Vector2d c = info.project(0, Eigen::Vector3d::Zero());
  EXPECT_NEAR(c.x(), 200.0, 1e-9);
  EXPECT_NEAR(c.y(), 200.0, 1e-9);
}

TEST(Render, CornersAreTheBackground) {
  RenderOptions o = head_on(300, 200);
  o.background = {10, 20, 30};
  o.colorbar = true;
  const Mesh sphere = icosphere(3);
  const Eigen::VectorXd z = sphere.V.col(2);
  const Image img = render_mesh(sphere, &z, o);
  for (const auto& [x, y] : {std::pair{0, 0}, {299, 0}, {0, 199}, {299, 199}})
    EXPECT_TRUE(is(img.pixel(x, y), o.background)) << x << "," << y;
}

TEST(Render, CoordinateFieldIsBlueOnTheLeftAndRedOnTheRight) {
  const Mesh sphere = icosphere(4);
  const Eigen::VectorXd x = sphere.V.col(0);
  RenderInfo info;
  const Image img = render_mesh(sphere, &x, head_on(), &info);
  EXPECT_NEAR(info.range_min, -info.range_max, 1e-12);  // signed: symmetric about 0
  for (double side : {-1.0, 1.0}) {
    const Eigen::Vector2d p = info.project(0, Eigen::Vector3d(0.7 * side, 0.0, std::sqrt(1 - 0.49)));
    const auto c = img.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
    if (side < 0)
      EXPECT_GT(c[2], c[0] + 60) << "left: " << int(c[0]) << "," << int(c[1]) << "," << int(c[2]);
    else
      EXPECT_GT(c[0], c[2] + 60) << "right: " << int(c[0]) << "," << int(c[1]) << "," << int(c[2]);
  }
  // The middle (x = 0) is the map's neutral grey: red and blue within a few levels.
  const Eigen::Vector2d m = info.project(0, Eigen::Vector3d(0, 0, 1));
  const auto c = img.pixel(static_cast<int>(m.x()), static_cast<int>(m.y()));
  EXPECT_NEAR(c[0], c[2], 12);
}

TEST(Render, TwoPanelsOfTheSameMeshAreIdenticalSideBySide) {
  const Mesh m = icosphere(3);
  const Eigen::VectorXd f = m.V.col(1);
  RenderOptions o;
  o.width = 800;
  o.height = 400;
  Panel p;
  p.mesh = &m;
  p.field = &f;
  p.field_name = "y";
  p.title = "same";
  RenderInfo info;
  const Image img = render_panels({p, p}, 2, o, &info);
  ASSERT_EQ(info.viewports.size(), 2u);
  const auto& a = info.viewports[0];
  const auto& b = info.viewports[1];
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(b.x - a.x, 400);
  // Panels and their titles: the left half's rows above the colour bar equal the right half's.
  for (int y = 0; y < a.y + a.height; ++y)
    for (int x = 0; x < 400; ++x) ASSERT_TRUE(is(img.pixel(x, y), img.pixel(x + 400, y))) << x << "," << y;
}

TEST(Render, PanelsShareOneCameraSoThatSizesCompare) {
  const Mesh big = icosphere(4, 1.0), small = icosphere(4, 0.5);
  Panel a, b;
  a.mesh = &big;
  b.mesh = &small;
  RenderInfo info;
  const RenderOptions o = head_on(800, 400);
  const Image img = render_panels({a, b}, 2, o, &info);
  const double big_area = covered_pixels(img, info.viewports[0], o.background);
  const double small_area = covered_pixels(img, info.viewports[1], o.background);
  EXPECT_NEAR(small_area / big_area, 0.25, 0.01);
}

TEST(Render, RenderingTwiceGivesTheSameBytes) {
  const Mesh m = loop_subdivide(octahedron(), 3);
  const Eigen::VectorXd f = m.V.col(0).array() * m.V.col(1).array();
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  o.wireframe = true;
  Panel p;
  p.mesh = &m;
  p.field = &f;
  p.field_name = "xy";
  p.title = "twice";
  p.caption = "Ea 1.5°";
  const Image first = render_panels({p}, 1, o), second = render_panels({p}, 1, o);
  EXPECT_EQ(first.rgb, second.rgb);
  write_png(tmp_path("twice_1.png"), first);
  write_png(tmp_path("twice_2.png"), second);
  EXPECT_EQ(file_bytes(tmp_path("twice_1.png")), file_bytes(tmp_path("twice_2.png")));
}

TEST(Render, PngReadsBackWithLibpngToTheSamePixels) {
  const Mesh m = torus(24, 48);
  const Eigen::VectorXd f = m.V.col(2);
  RenderOptions o = head_on(333, 211);  // odd sizes: rows without padding
  o.colorbar = true;
  o.colormap = "viridis";
  const Image img = render_mesh(m, &f, o);
  const std::string path = tmp_path("readback.png");
  write_png(path, img);
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&png, path.c_str())) << png.message;
  EXPECT_EQ(png.width, 333u);
  EXPECT_EQ(png.height, 211u);
  png.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(png));
  ASSERT_TRUE(png_image_finish_read(&png, nullptr, pixels.data(), 0, nullptr)) << png.message;
  EXPECT_EQ(pixels, img.rgb);
  // No temporary left next to it.
  for (const auto& e : std::filesystem::directory_iterator(MESHEMD_TMP_DIR))
    EXPECT_EQ(e.path().filename().string().rfind(".meshemd-", 0), std::string::npos) << e.path();
}

TEST(Render, FlatShadingMakesAPlanarFaceOneColour) {
  const Mesh cube_mesh = cube();  // its +z face, seen head-on, covers the middle of the view
  RenderInfo info;
  RenderOptions o = head_on(200, 200);
  o.shading = Shading::Flat;
  const Image flat = render_mesh(cube_mesh, nullptr, o, &info);
  o.shading = Shading::Smooth;
  const Image smooth = render_mesh(cube_mesh, nullptr, o);
  const Eigen::Vector2d lo = info.project(0, Eigen::Vector3d(-0.8, 0.8, 1)),
                        hi = info.project(0, Eigen::Vector3d(0.8, -0.8, 1));
  std::set<std::array<std::uint8_t, 3>> flat_colours, smooth_colours;
  for (int y = static_cast<int>(lo.y()); y < static_cast<int>(hi.y()); ++y)
    for (int x = static_cast<int>(lo.x()); x < static_cast<int>(hi.x()); ++x) {
      flat_colours.insert(flat.pixel(x, y));
      smooth_colours.insert(smooth.pixel(x, y));
    }
  EXPECT_EQ(flat_colours.size(), 1u);
  EXPECT_GT(smooth_colours.size(), 10u);  // corner normals average three faces
  // Smooth shading with feature edges does not average across the creases: one colour again
  // inside the edges.
  o.feature_angle = 40;
  const Image creased = render_mesh(cube_mesh, nullptr, o);
  std::set<std::array<std::uint8_t, 3>> creased_colours;
  for (int y = static_cast<int>(lo.y()); y < static_cast<int>(hi.y()); ++y)
    for (int x = static_cast<int>(lo.x()); x < static_cast<int>(hi.x()); ++x)
      creased_colours.insert(creased.pixel(x, y));
  EXPECT_EQ(creased_colours.size(), 1u);
}

TEST(Render, FeatureEdgesDrawCreasesOnlyWhereTheAngleExceedsTheThreshold) {
  RenderOptions o;
  o.width = o.height = 200;
  o.colorbar = false;
  auto dark = [](const Image& img) {
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const auto p = img.pixel(x, y);
        n += p[0] < 40 && p[1] < 40 && p[2] < 40;
      }
    return n;
  };
  // A sphere has no crease of 40 degrees: the same picture with and without feature edges
  // (up to the round-off of normals summed in another order).
  const Mesh sphere = icosphere(4);
  const Image plain = render_mesh(sphere, nullptr, o);
  o.feature_angle = 40;
  const Image featured = render_mesh(sphere, nullptr, o);
  int largest = 0;
  for (std::size_t i = 0; i < plain.rgb.size(); ++i)
    largest = std::max(largest, std::abs(plain.rgb[i] - featured.rgb[i]));
  EXPECT_LE(largest, 2);
  // A cube's 90-degree edges are drawn: many dark pixels where there were none.
  o.feature_angle = 0;
  const int without = dark(render_mesh(cube(), nullptr, o));
  o.feature_angle = 40;
  const int with = dark(render_mesh(cube(), nullptr, o));
  EXPECT_EQ(without, 0);
  EXPECT_GT(with, 200);
  // The wireframe adds lines on the sphere.
  o.feature_angle = 0;
  o.wireframe = true;
  EXPECT_NE(render_mesh(sphere, nullptr, o).rgb, plain.rgb);
}

TEST(Render, ColourMapsHaveTheirKnownEnds) {
  auto near = [](std::array<std::uint8_t, 3> c, std::array<int, 3> want) {
    for (int k = 0; k < 3; ++k)
      if (std::abs(c[static_cast<std::size_t>(k)] - want[static_cast<std::size_t>(k)]) > 4) return false;
    return true;
  };
  EXPECT_TRUE(near(colormap_color("viridis", 0.0), {68, 1, 84}));     // #440154
  EXPECT_TRUE(near(colormap_color("viridis", 0.5), {33, 145, 140}));  // #21918c
  EXPECT_TRUE(near(colormap_color("viridis", 1.0), {253, 231, 37}));  // #fde725
  EXPECT_TRUE(near(colormap_color("coolwarm", 0.0), {59, 76, 192}));
  EXPECT_TRUE(near(colormap_color("coolwarm", 1.0), {180, 4, 38}));
  EXPECT_THROW(colormap_color("jet", 0.5), InvalidInput);
}

TEST(Render, ExplicitRangeAndMissingValues) {
  const Mesh sphere = icosphere(3);
  Eigen::VectorXd f = sphere.V.col(0);
  f[0] = std::nan("");
  RenderOptions o = head_on(200, 200);
  o.range = std::array<double, 2>{0.0, 2.0};
  RenderInfo info;
  render_mesh(sphere, &f, o, &info);
  EXPECT_EQ(info.range_min, 0.0);
  EXPECT_EQ(info.range_max, 2.0);
  o.range.reset();
  o.symmetric = false;
  render_mesh(sphere, &f, o, &info);  // min..max of the finite values
  EXPECT_NEAR(info.range_min, -1.0, 1e-3);
  EXPECT_NEAR(info.range_max, 1.0, 1e-3);
}

TEST(Render, BadOptionsAndPanelsThrowInvalidInput) {
  const Mesh m = icosphere(1);
  const Eigen::VectorXd wrong = Eigen::VectorXd::Zero(3);
  Panel p;
  p.mesh = &m;
  auto bad = [&](auto change) {
    RenderOptions o;
    change(o);
    EXPECT_FALSE(o.validate().empty());
    EXPECT_THROW(render_panels({p}, 1, o), InvalidInput);
  };
  bad([](RenderOptions& o) { o.width = 15; });
  bad([](RenderOptions& o) { o.height = 8193; });
  bad([](RenderOptions& o) { o.zoom = 0; });
  bad([](RenderOptions& o) { o.zoom = std::nan(""); });
  bad([](RenderOptions& o) { o.zoom = std::numeric_limits<double>::infinity(); });
  bad([](RenderOptions& o) { o.azimuth = std::numeric_limits<double>::infinity(); });
  bad([](RenderOptions& o) { o.elevation = 91; });
  bad([](RenderOptions& o) { o.feature_angle = -1; });
  bad([](RenderOptions& o) { o.colormap = "jet"; });
  bad([](RenderOptions& o) { o.range = std::array<double, 2>{1.0, 1.0}; });
  bad([](RenderOptions& o) { o.range = std::array<double, 2>{0.0, std::nan("")}; });
  bad([](RenderOptions& o) { o.antialias = 0; });
  bad([](RenderOptions& o) { o.font_size = 3; });
  EXPECT_THROW(render_panels({}, 1), InvalidInput);
  EXPECT_THROW(render_panels({p}, 0), InvalidInput);
  EXPECT_THROW(render_panels({Panel{}}, 1), InvalidInput);
  Panel sized = p;
  sized.field = &wrong;
  EXPECT_THROW(render_panels({sized}, 1), InvalidInput);
  Mesh points;
  points.V = m.V;
  points.F.resize(0, 3);
  Panel cloud;
  cloud.mesh = &points;
  EXPECT_THROW(render_panels({cloud}, 1), InvalidInput);
  Mesh broken = m;
  broken.V(0, 0) = std::nan("");
  Panel nan_panel;
  nan_panel.mesh = &broken;
  EXPECT_THROW(render_panels({nan_panel}, 1), InvalidInput);
  // Too many panels for the size.
  RenderOptions tiny;
  tiny.width = tiny.height = 32;
  EXPECT_THROW(render_panels(std::vector<Panel>(8, p), 8, tiny), InvalidInput);
  // A font that is not one, when text is drawn.
  RenderOptions font;
  font.font = tmp_path("not_a_font.ttf");
  std::ofstream(font.font) << "not a font";
  Panel titled = p;
  titled.title = "title";
  EXPECT_THROW(render_panels({titled}, 1, font), IOError);
  EXPECT_NO_THROW(render_panels({p}, 1, font));  // no text: no font needed
  // write_png: an image whose bytes disagree with its size; a folder that does not exist.
  Image img;
  img.width = img.height = 4;
  EXPECT_THROW(write_png(tmp_path("bad.png"), img), InvalidInput);
  img.rgb.assign(48, 0);
  EXPECT_THROW(write_png(tmp_path("no_such_folder/x.png"), img), IOError);
}

// The command line: a picture from a PLY field; one-line errors naming the option or file.
struct CliResult {
  int status;
  std::string output;
};
CliResult run_cli(const std::string& args) {
  const std::string command = std::string(MESHEMD_CLI) + " render " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  char buf[512];
  while (pipe && std::fgets(buf, sizeof(buf), pipe)) out += buf;
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(RenderCli, DrawsAFieldAndRefusesBadArguments) {
  const Mesh m = icosphere(3);
  WriteOptions wo;
  wo.fields = {{"signal", m.V.col(0)}};
  const std::string ply = tmp_path("cli.ply"), off = tmp_path("cli.off"), png = tmp_path("cli.png");
  write_mesh(ply, m, wo);
  write_mesh(off, m);
  std::filesystem::remove(png);
  CliResult r = run_cli(ply + " " + off + " --field signal -o " + png + " -q");
  EXPECT_EQ(r.status, 1);  // the OFF file has no field
  EXPECT_NE(r.output.find(off), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no vertex field named 'signal'"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(png));
  r = run_cli(ply + " " + ply + " --field signal --size 400x200 --titles a,b --json -o " + png);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\"command\": \"render\""), std::string::npos) << r.output;
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&image, png.c_str()));
  EXPECT_EQ(image.width, 400u);
  EXPECT_EQ(image.height, 200u);
  png_image_free(&image);
  const std::pair<std::string, std::string> errors[] = {
      {ply + " -o " + tmp_path("cli.jpg"), ".png"},
      {png + " -o " + png, "refusing to overwrite the input"},
      {ply + " -o " + png + " --size 10x10", "--size"},
      {ply + " -o " + png + " --size 800", "--size"},
      {ply + " -o " + png + " --zoom 0", "--zoom"},
      {ply + " -o " + png + " --zoom nan", "--zoom"},
      {ply + " -o " + png + " --view 30", "--view"},
      {ply + " -o " + png + " --view 0,95", "--view"},
      {ply + " -o " + png + " --range 1,0", "--range"},
      {ply + " -o " + png + " --range a,b", "--range"},
      {ply + " -o " + png + " --columns 2", "--columns"},
      {ply + " -o " + png + " --columns 0", "--columns"},
      {ply + " -o " + png + " --antialias 5", "--antialias"},
      {ply + " -o " + png + " --size 16x16", "16 x 16"},
      {ply + " -o " + png + " --titles a,b", "--titles"},
      {ply + " -o " + png + " --feature-edges 200", "--feature-edges"},
      {ply + " -o " + png + " --colormap jet", "--colormap"},
      {tmp_path("missing.ply") + " -o " + png, "missing.ply"},
  };
  for (const auto& [args, expect] : errors) {
    r = run_cli(args + " -q");
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_NE(r.output.find(expect), std::string::npos) << args << " -> " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << args << " -> " << r.output;
  }
}

// Four panels in a row get 480 pixels each, not a quarter of 800; one panel keeps 800 x 600.
TEST(Render, TheDefaultSizeGivesEachPanelItsRoom) {
  EXPECT_EQ(default_image_size(1, 1), (std::array<int, 2>{800, 600}));
  EXPECT_EQ(default_image_size(4, 4), (std::array<int, 2>{1920, 600}));
  EXPECT_EQ(default_image_size(4, 2), (std::array<int, 2>{960, 1050}));
  EXPECT_EQ(default_image_size(200, 200)[0], RenderOptions::kMaxSize);
  const Mesh sphere = icosphere(2);
  Panel one;
  one.mesh = &sphere;
  const std::vector<Panel> panels(4, one);
  const std::array<int, 2> size = default_image_size(4, 2);
  RenderOptions o;
  o.width = size[0];
  o.height = size[1];
  o.antialias = 1;
  const Image img = render_panels(panels, 2, o);
  EXPECT_EQ(img.width, 960);
  EXPECT_EQ(img.height, 1050);
}

}  // namespace
}  // namespace meshemd
