// Feature-preserving filters: gains on FPMD levels, reconstructed with the feature vertices held
// (filter --method fpmd; docs/filters.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "test_helpers.h"

using namespace meshemd;

namespace {

struct EdgeAngles {
  std::vector<int> f0, f1;  // the two faces of each sharp edge of the input
};

// Edges between two faces whose normals differ by more than `degrees` on `m`.
EdgeAngles sharp_edges(const Mesh& m, const MeshTopology& t, double degrees) {
  const Eigen::MatrixXd N = face_normals(m);
  const double c = std::cos(degrees * std::numbers::pi / 180);
  EdgeAngles e;
  for (int i = 0; i < m.num_vertices(); ++i)
    for (int j : t.neighbors(i)) {
      if (j < i) continue;
      int a = -1, b = -1, count = 0;
      for (int f : t.faces_of(i))
        if (m.F(f, 0) == j || m.F(f, 1) == j || m.F(f, 2) == j) (count++ == 0 ? a : b) = f;
      if (count == 2 && N.row(a).dot(N.row(b)) < c) {
        e.f0.push_back(a);
        e.f1.push_back(b);
      }
    }
  return e;
}

std::vector<double> angles(const Mesh& m, const EdgeAngles& e) {
  const Eigen::MatrixXd N = face_normals(m);
  std::vector<double> out;
  for (size_t k = 0; k < e.f0.size(); ++k)
    out.push_back(std::acos(std::clamp(N.row(e.f0[k]).dot(N.row(e.f1[k])), -1.0, 1.0)) * 180 / std::numbers::pi);
  return out;
}

struct FilterRun {
  Mesh mesh;
  double max_angle_change = 0, mean_angle_change = 0;
  double smooth_displacement = 0;  // mean over vertices away from features, in mean edge lengths
};

}  // namespace

TEST(FeatureFilter, HoldsTheSharpEdgesWhilePlainEmdBendsThem) {
  const Mesh m = test::load("fandisk.off");
  const SurfaceOperators ops = build_surface_operators(m);
  const std::vector<int> features = detect_features(m, ops.topology);
  // The detected feature edges: sharp (> 30 degrees) with both ends detected.
  EdgeAngles edges;
  {
    std::vector<char> is_feature(static_cast<size_t>(m.num_vertices()), 0);
    for (int v : features) is_feature[static_cast<size_t>(v)] = 1;
    const EdgeAngles sharp = sharp_edges(m, ops.topology, 30);
    for (size_t k = 0; k < sharp.f0.size(); ++k) {
      int shared = 0;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          shared += m.F(sharp.f0[k], a) == m.F(sharp.f1[k], b) && is_feature[static_cast<size_t>(m.F(sharp.f0[k], a))];
      if (shared == 2) {
        edges.f0.push_back(sharp.f0[k]);
        edges.f1.push_back(sharp.f1[k]);
      }
    }
    ASSERT_GT(edges.f0.size(), 500u);
  }
  const std::vector<double> before = angles(m, edges);
  const FeatureFilter held(m, ops, features);
  std::vector<char> near(static_cast<size_t>(m.num_vertices()), 0);
  for (int v : held.held_vertices()) near[static_cast<size_t>(v)] = 1;
  const Eigen::VectorXd s = mean_curvature_signal(ops, m.V);
  DecompositionContext ectx;
  const SurfaceFilter plain(m, ops, emd(ops, s, {}, {}, &ectx), {}, &ectx);
  auto measure = [&](const Eigen::MatrixXd& V) {
    FilterRun r;
    r.mesh = Mesh{V, m.F};
    const std::vector<double> after = angles(r.mesh, edges);
    for (size_t k = 0; k < after.size(); ++k) {
      const double d = std::abs(after[k] - before[k]);
      r.max_angle_change = std::max(r.max_angle_change, d);
      r.mean_angle_change += d / static_cast<double>(after.size());
    }
    int count = 0;
    for (int i = 0; i < m.num_vertices(); ++i) {
      if (near[static_cast<size_t>(i)]) continue;
      r.smooth_displacement += (V.row(i) - m.V.row(i)).norm();
      ++count;
    }
    r.smooth_displacement /= count * ops.mean_edge_length;
    return r;
  };
  for (const char* preset : {"band-enhancement", "low-pass"}) {
    const std::vector<double> g = preset_gains(preset, 3);
    const FilterRun a = measure(held.apply(g, ReconstructionTarget::Delta));
    const FilterRun b = measure(plain.apply(g, ReconstructionTarget::Delta));
    std::printf(
        "  %s on fandisk, %zu feature edges: fpmd, features held: dihedral change max %.2f mean %.3f deg, "
        "away from the features moved %.3f mean edge lengths; plain emd: max %.2f mean %.3f deg, moved %.3f\n",
        preset, edges.f0.size(), a.max_angle_change, a.mean_angle_change, a.smooth_displacement, b.max_angle_change,
        b.mean_angle_change, b.smooth_displacement);
    // Every feature edge keeps its dihedral angle within a few degrees; plain EMD bends them.
    EXPECT_LT(a.max_angle_change, 5.0) << preset;
    EXPECT_LT(a.mean_angle_change, 1.0) << preset;
    EXPECT_GT(b.max_angle_change, 30.0) << preset;
    EXPECT_GT(b.mean_angle_change, 10.0) << preset;
    // The smooth regions do change.
    EXPECT_GT(a.smooth_displacement, 0.02) << preset;
  }
  // Unit gains give the mesh back (delta target).
  EXPECT_LT((held.apply({1, 1, 1}, ReconstructionTarget::Delta) - m.V).rowwise().norm().maxCoeff(),
            1e-8 * ops.mean_edge_length);
}

TEST(FeatureFilter, GrowRingsAndGainShare) {
  const Mesh m = torus(16, 24);
  const MeshTopology t = build_topology(m);
  const std::vector<int> one = grow_rings(t, {27}, 1);
  EXPECT_EQ(static_cast<int>(one.size()), 1 + static_cast<int>(t.neighbors(27).size()));
  EXPECT_EQ(grow_rings(t, {27}, 0), std::vector<int>{27});
  EXPECT_THROW(grow_rings(t, {-1}, 1), InvalidInput);
  const SurfaceOperators ops = build_surface_operators(m);
  FeatureFilterOptions o;
  o.hold_rings = 0;
  const FeatureFilter f(m, ops, {27}, o);
  EXPECT_EQ(f.gain_share()[27], 0.0);
  EXPECT_DOUBLE_EQ(f.gain_share().maxCoeff(), 1.0);
  o.taper = -1;
  EXPECT_THROW(FeatureFilter(m, ops, {27}, o), InvalidInput);
}
