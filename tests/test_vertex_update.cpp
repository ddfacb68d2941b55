// Vertex update towards target face normals (fit_vertices_to_normals).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "meshemd/denoise/vertex_update.h"
#include "meshemd/generators/generators.h"
#include "meshemd/metrics/compare.h"
#include "meshemd/metrics/noise.h"
#include "meshemd/operators/vertex_normals.h"
#include "test_helpers.h"

using namespace meshemd;

TEST(VertexUpdate, AMeshIsAFixedPointOfItsOwnFaceNormals) {
  // Every vertex lies in the plane of each of its faces, so n_f . (c_f - v_i) = 0.
  Mesh m = icosphere(3);
  const Eigen::MatrixXd V0 = m.V;
  fit_vertices_to_normals(m, build_topology(m), face_normals(m), 10);
  EXPECT_LT((m.V - V0).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(VertexUpdate, FlattensANoisyPlaneMovingOnlyAlongTheTargetNormal) {
  Mesh m = grid(20, 20);
  std::mt19937 rng(5);
  std::normal_distribution<double> nd(0.0, 0.02);
  for (int i = 0; i < m.num_vertices(); ++i) m.V(i, 2) = nd(rng);
  const Eigen::MatrixXd V0 = m.V;
  const Eigen::MatrixXd up = Eigen::RowVector3d(0, 0, 1).replicate(m.num_faces(), 1);
  const MeshTopology t = build_topology(m);
  double spread = V0.col(2).maxCoeff() - V0.col(2).minCoeff();
  const double spread0 = spread;
  for (int step = 0; step < 300; ++step) {
    fit_vertices_to_normals(m, t, up, 1);
    // Each new height is an average of face-centroid heights: the spread cannot grow.
    const double s = m.V.col(2).maxCoeff() - m.V.col(2).minCoeff();
    ASSERT_LE(s, spread * (1 + 1e-12)) << "step " << step;
    spread = s;
  }
  EXPECT_LT(spread, 1e-2 * spread0);
  EXPECT_EQ((m.V.leftCols(2) - V0.leftCols(2)).cwiseAbs().maxCoeff(), 0.0);
}

TEST(VertexUpdate, TheCleanNormalsRestoreANoisyCube) {
  const Mesh clean = midpoint_subdivide(test::load("cube.off"), 4);
  NoiseOptions no;
  no.sigma = 0.1;
  Mesh m = add_gaussian_noise(clean, no);
  const QualityMetrics q0 = compare_meshes(m, clean);
  fit_vertices_to_normals(m, build_topology(m), face_normals(clean), 50);
  const QualityMetrics q1 = compare_meshes(m, clean);
  std::printf("  Ea/Ev*1e3 noisy %.2f/%.3f -> %.3f/%.3f\n", q0.ea_degrees, q0.ev * 1e3, q1.ea_degrees, q1.ev * 1e3);
  EXPECT_LT(q1.ea_degrees, 0.05 * q0.ea_degrees);
  EXPECT_LT(q1.ev, 0.5 * q0.ev);
}

TEST(VertexUpdate, RejectsOneNormalPerVertex) {
  Mesh m = icosphere(1);
  EXPECT_THROW(fit_vertices_to_normals(m, build_topology(m), vertex_normals(m), 1), InvalidInput);
}
