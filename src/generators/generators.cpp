#include "meshemd/generators/generators.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "meshemd/errors.h"

namespace meshemd {
namespace {

Mesh from_lists(const std::vector<Eigen::Vector3d>& V, const std::vector<Eigen::Vector3i>& F) {
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = V[i].transpose();
  m.F.resize(static_cast<Eigen::Index>(F.size()), 3);
  for (size_t i = 0; i < F.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = F[i].transpose();
  return m;
}

}  // namespace

Mesh octahedron(double r) {
  std::vector<Eigen::Vector3d> V = {{r, 0, 0}, {-r, 0, 0}, {0, r, 0}, {0, -r, 0}, {0, 0, r}, {0, 0, -r}};
  std::vector<Eigen::Vector3i> F = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                    {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return from_lists(V, F);
}

Mesh cube() {
  std::vector<Eigen::Vector3d> V;
  for (int i = 0; i < 8; ++i) V.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  std::vector<Eigen::Vector3i> F = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                    {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return from_lists(V, F);
}

Mesh icosphere(int subdivisions, double radius) {
  if (subdivisions < 0) throw InvalidInput("icosphere: subdivisions must be >= 0");
  const double p = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> V = {{-1, p, 0},  {1, p, 0},  {-1, -p, 0}, {1, -p, 0}, {0, -1, p},  {0, 1, p},
                                    {0, -1, -p}, {0, 1, -p}, {p, 0, -1},  {p, 0, 1},  {-p, 0, -1}, {-p, 0, 1}};
  std::vector<Eigen::Vector3i> F = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  Mesh m = from_lists(V, F);
  for (int s = 0; s < subdivisions; ++s) m = midpoint_subdivide(m);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) m.V.row(i) *= radius / m.V.row(i).norm();
  return m;
}

Mesh uv_sphere(int rings, int segments, double radius) {
  if (rings < 2 || segments < 3) throw InvalidInput("uv_sphere: need rings >= 2, segments >= 3");
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector3i> F;
  const double pi = std::numbers::pi;
  V.emplace_back(0, 0, radius);
  for (int r = 1; r < rings; ++r) {
    const double th = pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double ph = 2 * pi * s / segments;
      V.emplace_back(radius * std::sin(th) * std::cos(ph), radius * std::sin(th) * std::sin(ph), radius * std::cos(th));
    }
  }
  V.emplace_back(0, 0, -radius);
  const int south = static_cast<int>(V.size()) - 1;
  auto idx = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) F.emplace_back(0, idx(1, s), idx(1, s + 1));
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      F.emplace_back(idx(r, s), idx(r + 1, s), idx(r + 1, s + 1));
      F.emplace_back(idx(r, s), idx(r + 1, s + 1), idx(r, s + 1));
    }
  for (int s = 0; s < segments; ++s) F.emplace_back(south, idx(rings - 1, s + 1), idx(rings - 1, s));
  return from_lists(V, F);
}

Mesh torus(int rings, int segments, double R, double r) {
  if (rings < 3 || segments < 3) throw InvalidInput("torus: need rings, segments >= 3");
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector3i> F;
  const double pi = std::numbers::pi;
  for (int i = 0; i < rings; ++i) {
    const double u = 2 * pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double v = 2 * pi * j / segments;
      V.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  }
  auto idx = [&](int i, int j) { return (i % rings) * segments + (j % segments); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      F.emplace_back(idx(i, j), idx(i + 1, j), idx(i + 1, j + 1));
      F.emplace_back(idx(i, j), idx(i + 1, j + 1), idx(i, j + 1));
    }
  return from_lists(V, F);
}

namespace {
// Rings of vertices around a pole; `place(ring, angle)` gives positions, ring 0 is the pole.
template <class Place>
Mesh polar_patch(int rings, int segments, Place place) {
  if (rings < 1 || segments < 3) throw InvalidInput("polar patch: need rings >= 1, segments >= 3");
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector3i> F;
  const double pi = std::numbers::pi;
  V.push_back(place(0, 0.0));
  for (int r = 1; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) V.push_back(place(r, 2 * pi * s / segments));
  auto idx = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) F.emplace_back(0, idx(1, s), idx(1, s + 1));
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      F.emplace_back(idx(r, s), idx(r + 1, s), idx(r + 1, s + 1));
      F.emplace_back(idx(r, s), idx(r + 1, s + 1), idx(r, s + 1));
    }
  return from_lists(V, F);
}
}  // namespace

Mesh disk(int rings, int segments, double radius) {
  return polar_patch(rings, segments, [&](int r, double ph) {
    const double rho = radius * r / rings;
    return Eigen::Vector3d(rho * std::cos(ph), rho * std::sin(ph), 0);
  });
}

Mesh hemisphere(int rings, int segments, double radius) {
  return polar_patch(rings, segments, [&](int r, double ph) {
    const double th = 0.5 * std::numbers::pi * r / rings;
    return Eigen::Vector3d(radius * std::sin(th) * std::cos(ph), radius * std::sin(th) * std::sin(ph),
                           radius * std::cos(th));
  });
}

Mesh grid(int nx, int ny, double sx, double sy) {
  if (nx < 1 || ny < 1) throw InvalidInput("grid: need nx, ny >= 1");
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector3i> F;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) V.emplace_back(sx * i / nx, sy * j / ny, 0);
  auto idx = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      F.emplace_back(idx(i, j), idx(i + 1, j), idx(i + 1, j + 1));
      F.emplace_back(idx(i, j), idx(i + 1, j + 1), idx(i, j + 1));
    }
  return from_lists(V, F);
}

}  // namespace meshemd
