// Detail transfer across connectivities (transfer/): the closest-point correspondence, the
// misfit check, and the transfer onto a remeshed lion against the same-connectivity result
// (docs/transfer.md has the figures these bounds come from).
#include <gtest/gtest.h>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <cmath>
#include <cstdio>
#include <memory>

#include "test_helpers.h"

using namespace meshemd;

namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

// OpenMesh's quadric decimation (Garland and Heckbert) down to `vertices`, collapses that flip
// a face normal refused.
Mesh decimate(const Mesh& m, int vertices) {
  OMesh om;
  std::vector<OMesh::VertexHandle> vh;
  for (int i = 0; i < m.num_vertices(); ++i) vh.push_back(om.add_vertex(OMesh::Point(m.V(i, 0), m.V(i, 1), m.V(i, 2))));
  for (int f = 0; f < m.num_faces(); ++f) om.add_face(vh[m.F(f, 0)], vh[m.F(f, 1)], vh[m.F(f, 2)]);
  om.request_face_normals();
  om.update_face_normals();
  OpenMesh::Decimater::DecimaterT<OMesh> decimater(om);
  OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OMesh>::Handle flipping;
  decimater.add(quadric);
  decimater.add(flipping);
  decimater.initialize();
  decimater.decimate_to(static_cast<size_t>(vertices));
  om.garbage_collection();
  Mesh out;
  out.V.resize(static_cast<Eigen::Index>(om.n_vertices()), 3);
  for (const auto v : om.vertices()) out.V.row(v.idx()) << om.point(v)[0], om.point(v)[1], om.point(v)[2];
  out.F.resize(static_cast<Eigen::Index>(om.n_faces()), 3);
  for (const auto f : om.faces()) {
    int k = 0;
    for (const auto v : om.fv_range(f)) out.F(f.idx(), k++) = v.idx();
  }
  return out;
}

// Distances of a's vertices to b's surface and of b's to a's.
struct TwoWay {
  double hausdorff = 0, mean = 0;  // the larger of the two maxima; the mean of the two means
};
TwoWay two_way(const Mesh& a, const Mesh& b) {
  const Eigen::VectorXd ab = SurfaceDistance(b).distances(a.V), ba = SurfaceDistance(a).distances(b.V);
  return {std::max(ab.maxCoeff(), ba.maxCoeff()), 0.5 * (ab.mean() + ba.mean())};
}

Mesh moved(const Mesh& m, const Eigen::MatrixXd& V) { return Mesh{V, m.F}; }

// Lion (S), its EMD, and the smooth target T = S rebuilt from its residue (lion's
// connectivity), shared by the tests below.
struct Lion {
  Mesh S, T;
  Decomposition d;
  double diag = 0, h = 0;
};
const Lion& lion() {
  static const std::unique_ptr<Lion> l = [] {
    auto x = std::make_unique<Lion>();
    x->S = test::load("lion.off");
    const SurfaceOperators ops = build_surface_operators(x->S);
    x->d = emd(ops, mean_curvature_signal(ops, x->S.V));
    x->T = Mesh{SurfaceReconstructor(x->S, ops).reconstruct(x->d.residue, ReconstructionTarget::Delta), x->S.F};
    x->diag = bounding_box_diagonal(x->S.V);
    x->h = ops.mean_edge_length;
    return x;
  }();
  return *l;
}

// T remeshed: Loop-subdivided once, then decimated back to T's vertex count (the same
// resolution, another connectivity).
const Mesh& remeshed_target() {
  static const Mesh m = decimate(loop_subdivide(lion().T, 1), lion().T.num_vertices());
  return m;
}

}  // namespace

TEST(Correspondence, InterpolatesExactlyOnTheSameSurface) {
  // A midpoint subdivision is the same surface: its first vertices are the coarse ones, the
  // others edge midpoints. Values linear on each coarse face come back exactly.
  const Mesh coarse = icosphere(2), fine = midpoint_subdivide(coarse, 1);
  Eigen::VectorXd f(coarse.num_vertices());
  for (int i = 0; i < coarse.num_vertices(); ++i)
    f[i] = coarse.V(i, 0) + 2 * coarse.V(i, 1) * coarse.V(i, 1) - std::sin(3 * coarse.V(i, 2));
  const SurfaceCorrespondence c = surface_correspondence(coarse, fine.V);
  EXPECT_LT(c.distances.maxCoeff(), 1e-14);
  const Eigen::VectorXd g = interpolate(c, f);
  for (int i = 0; i < coarse.num_vertices(); ++i) EXPECT_NEAR(g[i], f[i], 1e-13) << i;
  // Fine to coarse: every coarse vertex is a fine vertex, which carries its value.
  Eigen::VectorXd on_fine(fine.num_vertices());
  on_fine << f, Eigen::VectorXd::LinSpaced(fine.num_vertices() - coarse.num_vertices(), -1, 1);
  const Eigen::VectorXd back = interpolate(surface_correspondence(fine, coarse.V), on_fine);
  EXPECT_LT((back - f).cwiseAbs().maxCoeff(), 1e-13);
  // Midpoints get the mean of their edge's ends: f linear along the edge.
  const Eigen::VectorXd mid = g.tail(fine.num_vertices() - coarse.num_vertices());
  const SurfaceCorrespondence cm = surface_correspondence(coarse, fine.V.bottomRows(mid.size()));
  for (Eigen::Index i = 0; i < mid.size(); ++i) {
    int zeros = 0;
    for (int k = 0; k < 3; ++k) zeros += cm.weights(i, k) < 1e-12;
    EXPECT_EQ(zeros, 1) << "midpoint " << i << " lies on an edge";
  }
}

TEST(Correspondence, WeightsGiveTheClosestPoint) {
  const Mesh m = test::load("lion.off");
  const Mesh p = test::jitter(m, 0.3 * mean_edge_length(m), 7);
  const SurfaceCorrespondence c = surface_correspondence(m, p.V);
  const Eigen::VectorXd d = SurfaceDistance(m).distances(p.V);
  EXPECT_LT((c.distances - d).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GE(c.weights.minCoeff(), 0.0);
  EXPECT_LT((c.weights.rowwise().sum().array() - 1).abs().maxCoeff(), 1e-14);
  const Eigen::MatrixXd q = interpolate_columns(c, m.V);  // positions interpolate to the closest points
  EXPECT_LT(((q - p.V).rowwise().norm() - c.distances).cwiseAbs().maxCoeff(), 1e-9 * mean_edge_length(m));
  for (Eigen::Index i = 0; i < c.faces.size(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(c.corners(i, k), m.F(c.faces[i], k));
  EXPECT_THROW(interpolate(c, Eigen::VectorXd(Eigen::VectorXd::Zero(3))), InvalidInput);
}

TEST(Misfit, SeparatesARemeshingFromAMovedOrInvertedTarget) {
  // Figures (docs/transfer.md): the remeshing's 99th percentile is 7e-4 diagonals, a 10 %
  // translation's 0.099, a scaling by 1.1 0.034; inverted faces oppose 99.96 % of the normals.
  const Lion& l = lion();
  auto misfit = [&](const Mesh& target) { return measure_misfit(surface_correspondence(l.T, target.V), l.T, target); };
  const MisfitReport same = misfit(remeshed_target());
  std::printf("  remeshed lion: misfit %.3g (mean %.3g, max %.3g) diagonals, opposed %.3g%%\n", same.quantile_distance,
              same.mean_distance, same.max_distance, 100 * same.opposed_share);
  EXPECT_TRUE(same.aligned) << same.problem;
  EXPECT_LT(same.quantile_distance, 0.1 * MisfitOptions{}.max_distance);
  EXPECT_LT(same.opposed_share, 0.2 * MisfitOptions{}.max_opposed_share);
  EXPECT_EQ(same.quantile, 0.99);

  const double shift = 0.1 * l.diag / std::sqrt(3.0);  // 10 % of the diagonal
  const MisfitReport translated = misfit(moved(l.T, (l.T.V.array() + shift).matrix()));
  EXPECT_FALSE(translated.aligned);
  EXPECT_GT(translated.quantile_distance, 0.05);
  EXPECT_NE(translated.problem.find("misfit 0.09"), std::string::npos) << translated.problem;
  EXPECT_NE(translated.problem.find("threshold 0.02"), std::string::npos) << translated.problem;

  const MisfitReport scaled = misfit(moved(l.T, 1.1 * l.T.V));
  EXPECT_FALSE(scaled.aligned);
  EXPECT_GT(scaled.quantile_distance, 0.02);

  Mesh inverted = l.T;
  inverted.F.col(1).swap(inverted.F.col(2));
  const MisfitReport opposed = misfit(inverted);
  EXPECT_FALSE(opposed.aligned);
  EXPECT_LT(opposed.quantile_distance, 1e-12);
  EXPECT_GT(opposed.opposed_share, 0.99);
  EXPECT_NE(opposed.problem.find("opposed normals"), std::string::npos) << opposed.problem;

  MisfitOptions bad;
  bad.max_distance = -1;
  EXPECT_THROW(measure_misfit(surface_correspondence(l.T, l.T.V), l.T, l.T, bad), InvalidInput);
  bad = {};
  bad.quantile = 0;
  EXPECT_FALSE(bad.validate().empty());
}

TEST(Transfer, SameConnectivityIsEquation21) {
  const Lion& l = lion();
  const TransferResult r = transfer_detail(l.S, l.d, l.T);
  EXPECT_TRUE(r.same_connectivity);
  EXPECT_EQ(r.detail, detail_signal(l.d, 3));
  const SurfaceOperators ops = build_surface_operators(l.T);
  const Eigen::VectorXd s2 = mean_curvature_signal(ops, l.T.V) + detail_signal(l.d, 3);
  EXPECT_LT((r.signal - s2).norm(), 1e-14 * s2.norm());
  const Eigen::MatrixXd V = SurfaceReconstructor(l.T, ops).reconstruct(s2, ReconstructionTarget::Delta);
  EXPECT_LT((r.mesh.V - V).rowwise().norm().maxCoeff(), 1e-9 * l.h);
  EXPECT_EQ(r.mesh.F, l.T.F);
  // Onto the source itself: the detail twice (s + d), farther from the base than the source.
  const TransferResult twice = transfer_detail(l.S, l.d, l.S);
  EXPECT_LT((twice.signal - (l.d.input + detail_signal(l.d, 3))).norm(), 1e-12 * l.d.input.norm());
  const double source_off = (l.S.V - l.T.V).rowwise().norm().mean();
  EXPECT_GT((twice.mesh.V - l.T.V).rowwise().norm().mean(), 1.5 * source_off);
  // Computing the decomposition inside gives the same (it is deterministic).
  const TransferResult inside = transfer_detail(l.S, l.T);
  EXPECT_LT((inside.mesh.V - r.mesh.V).rowwise().norm().maxCoeff(), 1e-9 * l.h);
}

TEST(Transfer, ClosestPointsOnTheBaseItselfReproduceTheSameConnectivityResult) {
  // The target is the source's base: every target vertex is a base vertex, its weight 1.
  const Lion& l = lion();
  TransferOptions o;
  const TransferResult by_index = transfer_detail(l.S, l.d, l.T, o);
  o.mapping = TransferMapping::ClosestPoint;
  const TransferResult closest = transfer_detail(l.S, l.d, l.T, o);
  EXPECT_FALSE(closest.same_connectivity);
  EXPECT_LT(closest.misfit.max_distance, 1e-12);
  EXPECT_NEAR(closest.area_ratio, 1.0, 1e-12);
  EXPECT_LT((closest.base.V - l.T.V).rowwise().norm().maxCoeff(), 1e-9 * l.h);
  EXPECT_LT((closest.detail - by_index.detail).cwiseAbs().maxCoeff(), 1e-9 * by_index.detail.cwiseAbs().maxCoeff());
  EXPECT_LT((closest.mesh.V - by_index.mesh.V).rowwise().norm().maxCoeff(), 1e-8 * l.h);
}

TEST(Transfer, RemeshedLionGetsTheSameConnectivityResult) {
  // Measured (docs/transfer.md): H(R1, R2) = 0.0217 diagonals (2.0 mean edge lengths) against
  // H(T, T') = 0.0109; mean R1-R2 distance 0.0022 diagonals; R2 lies 0.22 edge lengths from lion
  // on average, T' 0.55, R1 0.07.
  const Lion& l = lion();
  const Mesh& Tr = remeshed_target();
  ASSERT_FALSE(same_connectivity(l.T, Tr));
  const TransferResult r1 = transfer_detail(l.S, l.d, l.T);
  const TransferResult r2 = transfer_detail(l.S, l.d, Tr);
  EXPECT_FALSE(r2.same_connectivity);
  EXPECT_NEAR(r2.area_ratio, 1.0, 0.05);
  EXPECT_FALSE(r2.area_reference_is_source);  // T' lies on the base
  const TwoWay tt = two_way(l.T, Tr), rr = two_way(r1.mesh, r2.mesh);
  const TwoWay to_s = two_way(Tr, l.S), r2_s = two_way(r2.mesh, l.S), r1_s = two_way(r1.mesh, l.S);
  std::printf("  H(T,T') %.4g, H(R1,R2) %.4g (mean %.3g) diagonals; to lion (mean): T' %.4g, R2 %.4g, R1 %.4g\n",
              tt.hausdorff / l.diag, rr.hausdorff / l.diag, rr.mean / l.diag, to_s.mean / l.diag, r2_s.mean / l.diag,
              r1_s.mean / l.diag);
  EXPECT_LT(rr.hausdorff, 3 * tt.hausdorff);
  EXPECT_LT(rr.hausdorff, 0.03 * l.diag);
  EXPECT_LT(rr.mean, 0.004 * l.diag);
  // The detail arrived: R2 is much closer to lion than T' is.
  EXPECT_LT(r2_s.mean, 0.5 * to_s.mean);
}

TEST(Transfer, AFinerTargetNeedsTheResolutionScaling) {
  // T Loop-subdivided (4x the vertices, a quarter of the vertex area). Measured: with the
  // scaling H(R1, R2) = 0.61 mean edge lengths; without it 2.7 (the detail 4x too strong for
  // its areas and μ too strong for the finer mesh's Laplacian rows).
  const Lion& l = lion();
  const Mesh fine = loop_subdivide(l.T, 1);
  TransferOptions o;
  const TransferResult r1 = transfer_detail(l.S, l.d, l.T, o);
  const TransferResult scaled = transfer_detail(l.S, l.d, fine, o);
  o.scaling = DetailScaling::None;
  const TransferResult plain = transfer_detail(l.S, l.d, fine, o);
  EXPECT_NEAR(scaled.area_ratio, 0.25, 0.01);
  EXPECT_NEAR(scaled.mu, 0.1 * scaled.area_ratio, 1e-15);
  EXPECT_EQ(plain.mu, 0.1);
  const TwoWay with = two_way(r1.mesh, scaled.mesh), without = two_way(r1.mesh, plain.mesh);
  std::printf("  finer target: H(R1,R2) %.3f mean edge lengths scaled, %.3f not\n", with.hausdorff / l.h,
              without.hausdorff / l.h);
  EXPECT_LT(with.hausdorff, l.h);
  EXPECT_LT(with.hausdorff, 0.5 * without.hausdorff);
}

TEST(Transfer, ATargetMadeLikeTheSourceIsAlignedToo) {
  // Lion itself Loop-subdivided lies on lion, off its base (misfit 4.9e-4 diagonals against
  // the nearer of the two; against the base alone the grooves the base filled count).
  const Lion& l = lion();
  const TransferResult r = transfer_detail(l.S, l.d, loop_subdivide(l.S, 1));
  EXPECT_FALSE(r.same_connectivity);
  EXPECT_TRUE(r.area_reference_is_source);
  EXPECT_LT(r.misfit.quantile_distance, 0.1 * MisfitOptions{}.max_distance);
  EXPECT_LT(r.misfit.opposed_share, 0.01);
  EXPECT_NEAR(r.area_ratio, 0.25, 0.01);
}

TEST(Transfer, MisalignedTargetsAreRefusedWithTheMisfitNamed) {
  const Lion& l = lion();
  const Mesh& Tr = remeshed_target();
  const double shift = 0.1 * l.diag / std::sqrt(3.0);
  try {
    transfer_detail(l.S, l.d, moved(Tr, (Tr.V.array() + shift).matrix()));
    ADD_FAILURE() << "a translated target was accepted";
  } catch (const MisfitError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("not aligned"), std::string::npos) << what;
    EXPECT_NE(what.find("misfit 0.09"), std::string::npos) << what;
    EXPECT_NE(what.find("threshold 0.02"), std::string::npos) << what;
    EXPECT_GT(e.report().quantile_distance, 0.05);
  }
  EXPECT_THROW(transfer_detail(l.S, l.d, moved(Tr, 1.1 * Tr.V)), MisfitError);
  // Looser thresholds accept the scaled one (misfit 0.028 diagonals, 1.1 % opposed normals:
  // where the ears are thin, a scaled ear's closest point lies on the other side).
  TransferOptions loose;
  loose.misfit.max_distance = 0.05;
  loose.misfit.max_opposed_share = 0.05;
  EXPECT_NO_THROW(transfer_detail(l.S, l.d, moved(Tr, 1.1 * Tr.V), loose));
  Mesh inverted = Tr;
  inverted.F.col(1).swap(inverted.F.col(2));
  EXPECT_THROW(transfer_detail(l.S, l.d, inverted), MisfitError);
  // Other bad input.
  EXPECT_THROW(transfer_detail(l.S, Decomposition{}, Tr), InvalidInput);
  TransferOptions bad;
  bad.misfit.max_opposed_share = 2;
  EXPECT_THROW(transfer_detail(l.S, l.d, Tr, bad), InvalidInput);
  EXPECT_THROW(parse_detail_scaling("area"), InvalidInput);
  EXPECT_EQ(parse_detail_scaling("none"), DetailScaling::None);
}
