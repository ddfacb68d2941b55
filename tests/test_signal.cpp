// The mean-curvature signal s = Delta(v) . n (paper Eq. 4, docs/method.md §2).
#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.h"

using namespace meshemd;

namespace {

Eigen::VectorXd signal_of(const Mesh& m, BoundaryRows rows = BoundaryRows::NormalPlane) {
  const SurfaceOperators ops = build_surface_operators(m);
  SignalOptions o;
  o.boundary_rows = rows;
  return mean_curvature_signal(ops, m.V, o);
}

}  // namespace

TEST(Signal, InvariantUnderRigidMotion) {
  for (const char* name : {"lion.off", "fandisk.off"}) {
    const Mesh m = test::load(name);
    Mesh moved = m;
    const Eigen::Matrix3d R = test::random_rotation(42);
    const Eigen::RowVector3d t(3.5, -120.0, 7.25);
    moved.V = (m.V * R.transpose()).rowwise() + t;
    const Eigen::VectorXd s0 = signal_of(m), s1 = signal_of(moved);
    const double rel = (s1 - s0).cwiseAbs().maxCoeff() / s0.cwiseAbs().maxCoeff();
    EXPECT_LT(rel, 1e-9) << name;
  }
}

TEST(Signal, ScalesLinearlyWithTheMesh) {
  const Mesh m = test::load("fandisk.off");
  Mesh big = m;
  big.V *= 3.0;
  EXPECT_LT((signal_of(big) - 3.0 * signal_of(m)).cwiseAbs().maxCoeff(), 1e-12 * signal_of(big).cwiseAbs().maxCoeff());
}

TEST(Signal, SphereMatchesMinusFourAreaOverRadius) {
  for (double r : {0.5, 3.0}) {
    const Mesh m = icosphere(4, r);
    ASSERT_GE(m.num_vertices(), 2562);
    const SurfaceOperators ops = build_surface_operators(m);
    const Eigen::VectorXd s = mean_curvature_signal(ops, m.V);
    const Eigen::VectorXd expected = -4.0 * ops.areas / r;
    const double mean_rel = ((s - expected).cwiseAbs().array() / expected.cwiseAbs().array()).mean();
    EXPECT_LT(mean_rel, 0.02) << "r = " << r;
    EXPECT_LT(s.maxCoeff(), 0.0) << "convex: s < 0 with outward normals";
    // Also on a UV sphere, whose triangles are far from equilateral near the poles.
    const Mesh uv = uv_sphere(60, 120, r);
    const SurfaceOperators uops = build_surface_operators(uv);
    const Eigen::VectorXd su = mean_curvature_signal(uops, uv.V);
    const Eigen::VectorXd eu = -4.0 * uops.areas / r;
    EXPECT_LT(((su - eu).cwiseAbs().array() / eu.cwiseAbs().array()).mean(), 0.02);
  }
}

TEST(Signal, ZeroOnInteriorOfPlanePatch) {
  const Mesh m = test::jitter(grid(15, 12, 3.0, 2.0), 0.05, 9, /*keep_z=*/true);
  const SurfaceOperators ops = build_surface_operators(m);
  const Eigen::VectorXd s = mean_curvature_signal(ops, m.V);
  for (int i = 0; i < m.num_vertices(); ++i)
    if (!ops.topology.is_boundary[static_cast<size_t>(i)]) {
      EXPECT_NEAR(s[i], 0.0, 1e-13);
    }
}

TEST(Signal, BoundaryRowsLoseTheirAlongBoundaryComponent) {
  // An irregular open hemisphere: the plain cotan Laplacian of boundary vertices has a
  // component along the boundary; the projected rows have none, and s stays finite.
  const Mesh m = test::jitter(hemisphere(10, 40, 1.0), 0.01, 17);
  const SurfaceOperators ops = build_surface_operators(m);
  ASSERT_EQ(ops.boundary_vertices.size(), 40u);
  const Eigen::MatrixXd plain = laplacian_vectors(ops, m.V, BoundaryRows::Plain);
  const Eigen::MatrixXd proj = laplacian_vectors(ops, m.V, BoundaryRows::NormalPlane);
  double max_plain = 0, max_proj = 0;
  for (size_t b = 0; b < ops.boundary_vertices.size(); ++b) {
    const int v = ops.boundary_vertices[b];
    const Eigen::RowVector3d t = ops.boundary_tangents.row(static_cast<Eigen::Index>(b));
    EXPECT_NEAR(t.norm(), 1.0, 1e-12);
    max_plain = std::max(max_plain, std::abs(plain.row(v).dot(t)) / plain.row(v).norm());
    max_proj = std::max(max_proj, std::abs(proj.row(v).dot(t)) / plain.row(v).norm());
  }
  EXPECT_GT(max_plain, 1e-3);
  EXPECT_LT(max_proj, 1e-14);
  const Eigen::VectorXd s = mean_curvature_signal(ops, m.V);
  EXPECT_TRUE(s.allFinite());
  // Interior rows are untouched.
  for (int i = 0; i < m.num_vertices(); ++i)
    if (!ops.topology.is_boundary[static_cast<size_t>(i)]) {
      EXPECT_EQ((plain.row(i) - proj.row(i)).norm(), 0.0);
    }
  // Normal-line rows are parallel to the normal.
  const Eigen::MatrixXd line = laplacian_vectors(ops, m.V, BoundaryRows::NormalLine);
  for (int v : ops.boundary_vertices) {
    const Eigen::Vector3d a = line.row(v).transpose(), n = ops.normals.row(v).transpose();
    EXPECT_LT(a.cross(n).norm(), 1e-12 * a.norm() + 1e-300);
  }
}
