#include "meshemd/denoise/auto_preset.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "meshemd/denoise/denoise.h"
#include "meshemd/errors.h"

namespace meshemd {

PresetMeasures preset_measures(const Mesh& mesh, const MeshTopology& t, const Eigen::MatrixXd& N,
                               const std::vector<int>& features, const AutoPresetOptions& o) {
  PresetMeasures pm;
  const int n = mesh.num_vertices(), nf = mesh.num_faces();
  if (n == 0 || nf == 0) return pm;
  std::vector<char> is_feature(static_cast<size_t>(n), 0);
  for (int v : features)
    if (v >= 0 && v < n) is_feature[static_cast<size_t>(v)] = 1;
  pm.feature_fraction = static_cast<double>(features.size()) / n;
  Eigen::VectorXd area(nf);
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    area[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  const double total = area.sum();
  if (!(total > 0)) return pm;
  auto off_features = [&](int f) {
    return !is_feature[static_cast<size_t>(mesh.F(f, 0))] && !is_feature[static_cast<size_t>(mesh.F(f, 1))] &&
           !is_feature[static_cast<size_t>(mesh.F(f, 2))];
  };
  const double cos_max = std::cos(o.planar_degrees * std::numbers::pi / 180.0);
  std::vector<char> seen(static_cast<size_t>(nf), 0);
  std::vector<int> queue;
  double planar = 0, off = 0;
  for (int f = 0; f < nf; ++f)
    if (off_features(f)) off += area[f];
  for (int s = 0; s < nf; ++s) {
    if (seen[static_cast<size_t>(s)] || !off_features(s)) continue;
    // Grow a region from face s across edges (faces sharing two vertices).
    queue.assign(1, s);
    seen[static_cast<size_t>(s)] = 1;
    double region = 0;
    for (size_t q = 0; q < queue.size(); ++q) {
      const int f = queue[q];
      region += area[f];
      for (int k = 0; k < 3; ++k) {
        const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
        for (int g : t.faces_of(a)) {
          if (g == f || seen[static_cast<size_t>(g)]) continue;
          const bool has_b = mesh.F(g, 0) == b || mesh.F(g, 1) == b || mesh.F(g, 2) == b;
          if (!has_b || !off_features(g) || N.row(g).dot(N.row(s)) < cos_max) continue;
          seen[static_cast<size_t>(g)] = 1;
          queue.push_back(g);
        }
      }
    }
    if (region >= o.min_region_share * total) planar += region;
  }
  pm.planar_fraction = off > 0 ? planar / off : 0.0;
  return pm;
}

DenoisePreset choose_preset(const PresetMeasures& m, const AutoPresetOptions& o) {
  if (m.planar_fraction < o.scan_below) return DenoisePreset::Scan;
  return m.planar_fraction > o.flat_above ? DenoisePreset::Flat : DenoisePreset::Cad;
}

PresetChoice choose_preset(const Mesh& noisy, const FeatureOptions& fo, const AutoPresetOptions& o) {
  validate_mesh(noisy);
  if (const std::string why = fo.validate(); !why.empty()) throw InvalidInput(why);
  const MeshTopology t = build_topology(noisy);
  const Eigen::MatrixXd N = filtered_face_normals(noisy, t, fo.normal_iterations, fo.normal_sigma);
  PresetChoice c{DenoisePreset::Cad, {}, {}};
  c.features = fo.method == FeatureMethod::Voting ? voting_features(noisy, t, N, fo) : detect_features(noisy, t, fo);
  c.measures =
      preset_measures(noisy, t, filtered_face_normals(noisy, t, o.normal_iterations, o.normal_sigma), c.features, o);
  c.preset = choose_preset(c.measures, o);
  return c;
}

DenoiseOptions denoise_preset(const PresetChoice& choice) {
  DenoiseOptions o = denoise_preset(choice.preset);
  if (o.features == FeatureSource::Auto) o.features = FeatureSource::Given;
  return o;
}

}  // namespace meshemd
