// A small software renderer for documentation pictures: one panel per mesh, side by side,
// Gouraud-shaded, coloured by a per-vertex field (coolwarm, symmetric around 0) if given.
// Usage: meshemd_render OUT.png [--field NAME] [--azimuth DEG] [--elevation DEG]
//        [--size PIXELS] MESH...
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "meshemd/meshemd.h"

namespace {

using namespace meshemd;

struct View {
  double azimuth = 30, elevation = 20;
  int size = 480;
};

// Renders one mesh into an RGB panel of size x size (supersampled 2x).
std::vector<unsigned char> render(const MeshFile& file, const std::string& field, const View& view) {
  const int S = 2 * view.size;
  const double az = view.azimuth * std::numbers::pi / 180, el = view.elevation * std::numbers::pi / 180;
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(el, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(-az, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  const Mesh& m = file.mesh;
  const Eigen::RowVector3d centre = 0.5 * (m.V.colwise().maxCoeff() + m.V.colwise().minCoeff());
  Eigen::MatrixXd P = (m.V.rowwise() - centre) * R.transpose();
  const double extent = std::max(P.col(0).cwiseAbs().maxCoeff(), P.col(1).cwiseAbs().maxCoeff());
  const double scale = 0.46 * S / extent;
  const Eigen::MatrixXd N = vertex_normals(m) * R.transpose();
  std::vector<std::array<unsigned char, 3>> colour(static_cast<size_t>(m.num_vertices()), {200, 200, 200});
  for (const auto& f : file.fields)
    if (f.name == field) colour = coolwarm_colors(f.values);
  std::vector<double> depth(static_cast<size_t>(S) * S, -1e300);
  std::vector<float> img(static_cast<size_t>(S) * S * 3, 1.0f);
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, 0.4, 1.0).normalized();
  for (int f = 0; f < m.num_faces(); ++f) {
    double x[3], y[3], z[3], shade[3];
    for (int k = 0; k < 3; ++k) {
      const int v = m.F(f, k);
      x[k] = 0.5 * S + scale * P(v, 0);
      y[k] = 0.5 * S - scale * P(v, 1);
      z[k] = P(v, 2);
      shade[k] = 0.25 + 0.75 * std::abs(N.row(v).dot(light.transpose()));
    }
    const double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({x[0], x[1], x[2]})))),
              x1 = std::min(S - 1, static_cast<int>(std::ceil(std::max({x[0], x[1], x[2]})))),
              y0 = std::max(0, static_cast<int>(std::floor(std::min({y[0], y[1], y[2]})))),
              y1 = std::min(S - 1, static_cast<int>(std::ceil(std::max({y[0], y[1], y[2]}))));
    for (int py = y0; py <= y1; ++py)
      for (int px = x0; px <= x1; ++px) {
        const double cx = px + 0.5, cy = py + 0.5;
        const double b0 = ((x[1] - cx) * (y[2] - cy) - (x[2] - cx) * (y[1] - cy)) / area,
                     b1 = ((x[2] - cx) * (y[0] - cy) - (x[0] - cx) * (y[2] - cy)) / area, b2 = 1 - b0 - b1;
        if (b0 < 0 || b1 < 0 || b2 < 0) continue;
        const double zz = b0 * z[0] + b1 * z[1] + b2 * z[2];
        const size_t idx = static_cast<size_t>(py) * S + px;
        if (zz <= depth[idx]) continue;
        depth[idx] = zz;
        const double b[3] = {b0, b1, b2};
        for (int c = 0; c < 3; ++c) {
          double val = 0;
          for (int k = 0; k < 3; ++k) val += b[k] * shade[k] * colour[static_cast<size_t>(m.F(f, k))][c] / 255.0;
          img[3 * idx + c] = static_cast<float>(val);
        }
      }
  }
  std::vector<unsigned char> out(static_cast<size_t>(view.size) * view.size * 3);
  for (int py = 0; py < view.size; ++py)
    for (int px = 0; px < view.size; ++px)
      for (int c = 0; c < 3; ++c) {
        float s = 0;
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx) s += img[3 * ((static_cast<size_t>(2 * py + dy)) * S + 2 * px + dx) + c];
        out[3 * (static_cast<size_t>(py) * view.size + px) + c] =
            static_cast<unsigned char>(std::clamp(255.0f * s / 4, 0.0f, 255.0f));
      }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s OUT.png [--field NAME] [--azimuth DEG] [--elevation DEG] [--size PX] MESH...\n",
                 argv[0]);
    return 2;
  }
  const std::string out = argv[1];
  std::string field;
  View view;
  std::vector<std::string> inputs;
  for (int a = 2; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--field" && a + 1 < argc)
      field = argv[++a];
    else if (s == "--azimuth" && a + 1 < argc)
      view.azimuth = std::atof(argv[++a]);
    else if (s == "--elevation" && a + 1 < argc)
      view.elevation = std::atof(argv[++a]);
    else if (s == "--size" && a + 1 < argc)
      view.size = std::atoi(argv[++a]);
    else
      inputs.push_back(s);
  }
  try {
    const int W = view.size * static_cast<int>(inputs.size()), H = view.size;
    std::vector<unsigned char> canvas(static_cast<size_t>(W) * H * 3, 255);
    for (size_t p = 0; p < inputs.size(); ++p) {
      const std::vector<unsigned char> panel = render(read_mesh(inputs[p]), field, view);
      for (int y = 0; y < H; ++y)
        std::memcpy(&canvas[3 * (static_cast<size_t>(y) * W + p * view.size)],
                    &panel[3 * static_cast<size_t>(y) * view.size], 3 * static_cast<size_t>(view.size));
    }
    if (!stbi_write_png(out.c_str(), W, H, 3, canvas.data(), W * 3)) throw IOError(out + ": cannot write PNG");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshemd_render: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
