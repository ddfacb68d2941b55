// Filters (Eq. 19), local filtering, detail transfer and the coordinate baseline.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

#include "meshemd/operations/filter.h"
#include "test_helpers.h"

using namespace meshemd;

TEST(Filter, PresetsAreTheDocumentedTuples) {
  EXPECT_EQ(preset_gains("low-pass", 3), (std::vector<double>{0, 0.5, 1}));
  EXPECT_EQ(preset_gains("high-enhancement", 3), (std::vector<double>{2.5, 1.75, 1}));
  EXPECT_EQ(preset_gains("band-stop", 3), (std::vector<double>{1, 0, 1}));
  EXPECT_EQ(preset_gains("band-enhancement", 3), (std::vector<double>{1, 2.5, 1}));
  EXPECT_EQ(preset_gains("low-pass", 5), (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  EXPECT_THROW(preset_gains("boost", 3), InvalidInput);
  EXPECT_EQ(parse_gains("1, 2.5,1"), (std::vector<double>{1, 2.5, 1}));
  EXPECT_THROW(parse_gains("1,x,1"), InvalidInput);
  EXPECT_THROW(parse_gains(""), InvalidInput);
}

TEST(Filter, UnitGainsReproduceTheSignalAndGainsAreLinear) {
  const Mesh m = test::load("fandisk.off");
  const SurfaceOperators ops = build_surface_operators(m);
  const Eigen::VectorXd s = mean_curvature_signal(ops, m.V);
  const Decomposition d = emd(ops, s);
  EXPECT_LT((apply_gains(d, std::vector<double>{1, 1, 1}) - s).norm(), 1e-12 * s.norm());
  EXPECT_LT((apply_gains(d, std::vector<double>{0, 0, 0}) - d.residue).norm(), 1e-15 * s.norm());
  const Eigen::VectorXd a = apply_gains(d, std::vector<double>{1, 2.5, 1}),
                        b = apply_gains(d, std::vector<double>{1, 0, 1});
  EXPECT_LT((a - b - 2.5 * d.imfs[1]).norm(), 1e-12 * s.norm());
  // Per-vertex gains equal to a constant tuple give the same result.
  const Eigen::MatrixXd G = blend_gains(Eigen::VectorXd::Ones(m.num_vertices()), {1, 2.5, 1}, {0, 0, 0});
  EXPECT_LT((apply_local_gains(d, G) - a).norm(), 1e-14 * s.norm());
}

TEST(Filter, RegionWeightsAreOneInsideAndZeroFarAway) {
  const Mesh m = grid(40, 40, 4.0, 4.0);
  const MeshTopology t = build_topology(m);
  const Eigen::VectorXd w = region_weights_sphere(m, Eigen::Vector3d(2, 2, 0), 0.5, 0.5);
  for (int i = 0; i < m.num_vertices(); ++i) {
    const double r = (m.V.row(i) - Eigen::RowVector3d(2, 2, 0)).norm();
    if (r <= 0.5) {
      EXPECT_EQ(w[i], 1.0);
    }
    if (r >= 1.0) {
      EXPECT_EQ(w[i], 0.0);
    }
    EXPECT_GE(w[i], 0.0);
    EXPECT_LE(w[i], 1.0);
  }
  const Eigen::VectorXd wv = region_weights_vertices(m, t, {0}, 0.35);
  EXPECT_EQ(wv[0], 1.0);
  EXPECT_GT(wv[1], 0.0);
  EXPECT_LT(wv[1], 1.0);
  EXPECT_EQ(wv[m.num_vertices() - 1], 0.0);
  EXPECT_THROW(region_weights_vertices(m, t, {-3}, 1.0), InvalidInput);
}

TEST(Filter, OneFactorisationServesManyFilters) {
  const Mesh m = test::load("lion.off");
  const SurfaceOperators ops = build_surface_operators(m);
  SurfaceFilter filter(m, ops, emd(ops, mean_curvature_signal(ops, m.V)));
  for (const char* p : {"low-pass", "high-enhancement", "band-stop", "band-enhancement"})
    EXPECT_TRUE(filter.apply(preset_gains(p, 3), ReconstructionTarget::Delta).allFinite());
  EXPECT_EQ(filter.reconstructor().factorizations(), 1);
  // Unit gains give the mesh back (delta target).
  const Eigen::MatrixXd V = filter.apply(std::vector<double>{1, 1, 1}, ReconstructionTarget::Delta);
  EXPECT_LT((V - m.V).rowwise().norm().mean(), 1e-9 * ops.mean_edge_length);
}

TEST(Filter, PoseIndependentUnlikeTheCoordinateBaseline) {
  // fandisk: flat regions where s is 0 up to round-off (the tie tolerance of the extrema).
  for (const char* name : {"lion.off", "fandisk.off"}) {
    const Mesh m = test::load(name);
    Mesh moved = m;
    const Eigen::Matrix3d R = test::random_rotation(5);
    const Eigen::RowVector3d shift(0.3, -0.2, 0.1);
    moved.V = (m.V * R.transpose()).rowwise() + shift;
    const std::vector<double> gains{1, 2.5, 1};
    auto ours = [&](const Mesh& x) {
      const SurfaceOperators ops = build_surface_operators(x);
      return SurfaceFilter(x, ops, emd(ops, mean_curvature_signal(ops, x.V))).apply(gains, ReconstructionTarget::Delta);
    };
    auto coords = [&](const Mesh& x) {
      const SurfaceOperators ops = build_surface_operators(x);
      return apply_gains(emd_coordinates(ops, x.V), gains);
    };
    const double scale = (m.V.rowwise() - m.V.colwise().mean()).norm();
    const Eigen::MatrixXd a = (ours(m) * R.transpose()).rowwise() + shift, b = ours(moved);
    const double err_ours = (a - b).norm() / scale;
    const Eigen::MatrixXd c = (coords(m) * R.transpose()).rowwise() + shift, e = coords(moved);
    const double err_coords = (c - e).norm() / scale;
    std::printf("  %s pose dependence (relative): ours %.3g, coordinate EMD %.3g\n", name, err_ours, err_coords);
    EXPECT_LT(err_ours, 1e-8) << name;
    EXPECT_GT(err_coords, 1e-4) << name;
  }
}

TEST(Transfer, AddsTheSourceDetailToTheTarget) {
  // Target: a smoothed copy of lion (same connectivity). Transferring lion's own detail back
  // brings the signal closer to lion's than the smoothed target's was.
  const Mesh src = test::load("lion.off");
  const SurfaceOperators ops1 = build_surface_operators(src);
  const Eigen::VectorXd s1 = mean_curvature_signal(ops1, src.V);
  const Decomposition d = emd(ops1, s1);
  const SurfaceReconstructor rec1(src, ops1);
  const Mesh dst{rec1.reconstruct(d.residue, ReconstructionTarget::Delta), src.F};
  const SurfaceOperators ops2 = build_surface_operators(dst);
  const Eigen::VectorXd s2 = mean_curvature_signal(ops2, dst.V);
  const Eigen::VectorXd s2new = s2 + detail_signal(d, 3);
  const SurfaceReconstructor rec2(dst, ops2);
  const Mesh out{rec2.reconstruct(s2new, ReconstructionTarget::Delta), dst.F};
  const double before = (dst.V - src.V).rowwise().norm().mean(), after = (out.V - src.V).rowwise().norm().mean();
  std::printf("  transfer: distance to source %.4g -> %.4g mean edge lengths\n", before / ops1.mean_edge_length,
              after / ops1.mean_edge_length);
  EXPECT_LT(after, before);
  EXPECT_LT((detail_signal(d, 3) - (s1 - d.residue)).norm(), 1e-12 * s1.norm());
}

// Far from the origin a mesh keeps only the digits its offset leaves; the operations centre it
// first, so a filter of the mesh moved by 1e3..1e12 (unit size) is the filter of the mesh as
// read, moved, to a few units in the last place of the offset. The same for scales 1e-40..1e40.
TEST(Operations, FiltersAreTranslationAndScaleInvariantOverTheAcceptedRange) {
  Mesh m = test::load("fandisk.off");
  const Eigen::RowVector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  m.V = (m.V.rowwise() - 0.5 * (lo + hi)) / (hi - lo).norm();  // unit diagonal, centred
  const Arguments gains{{"gains", std::vector<double>{1, 2.5, 1}}};
  for (const double offset : {1e3, 1e6, 1e9, 1e12}) {
    Mesh moved = m;
    moved.V.array() += offset;
    Mesh read = m;  // the coordinates the moved file holds, moved back
    read.V = moved.V.array() - offset;
    const Eigen::MatrixXd far = DecomposedSurface(moved, {}).filter(gains).front().V.array() - offset;
    const Eigen::MatrixXd near = DecomposedSurface(read, {}).filter(gains).front().V;
    const double ulp = offset * std::numeric_limits<double>::epsilon();
    EXPECT_LE((far - near).cwiseAbs().maxCoeff(), 8 * ulp + 1e-12) << "offset " << offset;
  }
  const Eigen::MatrixXd unit = DecomposedSurface(m, {}).filter(gains).front().V;
  for (const double scale : {1e-40, 1e-20, 1e20, 1e40}) {
    Mesh scaled = m;
    scaled.V *= scale;
    const Eigen::MatrixXd back = DecomposedSurface(scaled, {}).filter(gains).front().V / scale;
    EXPECT_LE((back - unit).cwiseAbs().maxCoeff(), 1e-9) << "scale " << scale;
  }
}

TEST(Operations, AMeshWhoseCoordinatesLostItsShapeIsRefused) {
  Mesh m = test::load("fandisk.off");
  const Eigen::RowVector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  m.V = (m.V.rowwise() - 0.5 * (lo + hi)) / (hi - lo).norm();
  m.V.array() += 1e15;  // unit size: coordinates on a grid of 0.125
  try {
    DecomposedSurface(m, {});
    ADD_FAILURE() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("times its size from the origin"), std::string::npos) << e.what();
  }
}
