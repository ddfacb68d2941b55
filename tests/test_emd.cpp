// EMD on surfaces (Algorithm 1, docs/method.md §3): exact sums, envelopes against an independent dense
#include "decompose/envelope.h"
#include "linalg/constrained_quadratic_solver.h"
#include "linalg/ordering.h"
#include "linalg/sparse_cholesky.h"
#include "meshemd/decompose/extrema.h"
// solve, scale separation on a strip, coarsening of the IMFs on real meshes.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>

#include "test_helpers.h"

using namespace meshemd;

namespace {

double correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd x = a.array() - a.mean(), y = b.array() - b.mean();
  return x.dot(y) / std::sqrt(x.squaredNorm() * y.squaredNorm());
}

}  // namespace

// The residue is what Algorithm 1's recurrence r_k = r_{k-1} - f_k leaves, not g - sum f_k, so
// the sum is a check of the decomposition, not an identity; and the residue, the slowest part,
// has fewer extrema than any IMF.
TEST(Emd, ImfsPlusResidueSumToTheInput) {
  for (const char* name : {"lion.off", "fandisk.off"}) {
    const Mesh m = test::load(name);
    const SurfaceOperators ops = build_surface_operators(m);
    const Eigen::VectorXd s = mean_curvature_signal(ops, m.V);
    const Decomposition d = emd(ops, s);
    ASSERT_EQ(d.imfs.size(), 3u) << d.stop_reason;
    Eigen::VectorXd sum = d.residue;
    for (const auto& f : d.imfs) sum += f;
    EXPECT_LT((sum - s).norm() / s.norm(), 1e-12) << name;
    const Extrema er = find_extrema(ops.topology, d.residue);
    for (const auto& f : d.imfs) {
      const Extrema ef = find_extrema(ops.topology, f);
      EXPECT_LT(er.maxima.size() + er.minima.size(), ef.maxima.size() + ef.minima.size()) << name;
    }
    for (const auto& st : d.stats) {
      EXPECT_GE(st.sifting_iterations, 1);
      EXPECT_LE(st.sifting_iterations, EmdOptions{}.max_sift);
      EXPECT_GT(st.energy, 0.0);
    }
  }
}

TEST(Envelope, InterpolatesAndMinimisesThinPlateEnergy) {
  // Small open mesh: compare with a dense KKT solve (Lagrange multipliers, no elimination)
  // of  min Phi^T Q Phi  s.t.  Phi_C = g_C, with Q = L^T M^{-1} L assembled densely.
  const Mesh m = test::jitter(hemisphere(6, 16), 0.02, 8);
  const SurfaceOperators ops = build_surface_operators(m);
  const int n = m.num_vertices();
  const Eigen::VectorXd g = mean_curvature_signal(ops, m.V) + 0.1 * m.V.col(0);
  const Extrema e = find_extrema(ops.topology, g);
  ASSERT_GE(e.maxima.size(), 2u);
  std::vector<char> mask(static_cast<size_t>(n), 0);
  for (int v : e.maxima) mask[static_cast<size_t>(v)] = 1;
  ThinPlateInterpolator tp(ops);
  const Eigen::VectorXd phi = tp.interpolate(g, mask, {g.maxCoeff()});
  for (int v : e.maxima) EXPECT_EQ(phi[v], g[v]);

  const Eigen::MatrixXd L = Eigen::MatrixXd(ops.L);
  const Eigen::MatrixXd Q = L.transpose() * ops.areas.cwiseInverse().asDiagonal() * L;
  const int c = static_cast<int>(e.maxima.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + c, n + c);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + c);
  K.topLeftCorner(n, n) = 2 * Q;
  for (int k = 0; k < c; ++k) {
    K(n + k, e.maxima[static_cast<size_t>(k)]) = 1;
    K(e.maxima[static_cast<size_t>(k)], n + k) = 1;
    rhs[n + k] = g[e.maxima[static_cast<size_t>(k)]];
  }
  const Eigen::VectorXd x = K.fullPivLu().solve(rhs);
  EXPECT_LT((x.head(n) - phi).cwiseAbs().maxCoeff(), 1e-9 * g.cwiseAbs().maxCoeff());
  // And any admissible perturbation (zero on C) raises the energy.
  Eigen::VectorXd dphi = Eigen::VectorXd::Random(n) * 1e-3;
  for (int v : e.maxima) dphi[v] = 0;
  EXPECT_GT((phi + dphi).dot(Q * (phi + dphi)), phi.dot(Q * phi));
}

// The reduced path (A_FF alone, in the order of the one analysis) against the full fixed
// pattern and an independent factorisation of A_FF x_F = b_F - A_FC g_C, on a 10k-vertex
// 2-ring system (supernodal): one envelope with 30 % of its vertices fixed (reduced), one with
// 5 % (full pattern), in one parallel pair and serially.
namespace {
// L^T L + 1e-3 I: a 2-ring system of the envelopes' kind, positive definite.
Eigen::SparseMatrix<double> shifted_bilaplacian(const SurfaceOperators& ops) {
  const Eigen::Index n = ops.L.rows();
  Eigen::SparseMatrix<double> I(n, n);
  I.setIdentity();
  return Eigen::SparseMatrix<double>(ops.L.transpose()) * ops.L + 1e-3 * I;
}
}  // namespace

TEST(Envelope, ReducedSystemSolvesLikeTheFullFixedPattern) {
  const Mesh m = test::jitter(icosphere(5), 0.01, 3);
  const SurfaceOperators ops = build_surface_operators(m);
  const Eigen::Index n = m.num_vertices();
  const Eigen::SparseMatrix<double> A = shifted_bilaplacian(ops);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n), values = Eigen::VectorXd::Random(n);
  std::vector<char> many(static_cast<size_t>(n), 0), few(static_cast<size_t>(n), 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto h = (static_cast<std::uint64_t>(i) * 2654435761u) % 100;
    many[static_cast<size_t>(i)] = h < 30;
    few[static_cast<size_t>(i)] = h >= 95;
  }
  { ConstrainedQuadraticSolver unused(A, &ops.topology); }  // destroyed while it may still analyse
  ConstrainedQuadraticSolver reduced(A, &ops.topology), full(A, &ops.topology);
  full.set_reduced_systems(false);
  const auto [xa, xb] = reduced.solve_pair(b, many, values, few, values, true);
  const auto [ya, yb] = full.solve_pair(b, many, values, few, values, true);
  if (SparseCholesky::backend() == "cholmod") {
    EXPECT_EQ(reduced.reduced_solves(), 1);  // only the envelope with 30 % fixed
    // The symbolic analysis ran in the background (METIS builds), and once for both solves.
    EXPECT_EQ(reduced.analysis_in_background(), nested_dissection_available());
    EXPECT_EQ(reduced.analyses(), 1);
  }
  EXPECT_EQ(full.reduced_solves(), 0);
  EXPECT_LT((xa - ya).norm() / ya.norm(), 1e-10);
  EXPECT_EQ((xb - yb).norm(), 0.0);  // the same path and arithmetic
  const Eigen::VectorXd xs = reduced.solve(b, many, values);
  EXPECT_LT((xs - xa).norm() / xa.norm(), 1e-14);
  // Independently: the free vertices' system, assembled and factorised by Eigen.
  std::vector<int> freev, rank(static_cast<size_t>(n), -1);
  for (Eigen::Index i = 0; i < n; ++i)
    if (!many[static_cast<size_t>(i)]) {
      rank[static_cast<size_t>(i)] = static_cast<int>(freev.size());
      freev.push_back(static_cast<int>(i));
    }
  const auto nf = static_cast<Eigen::Index>(freev.size());
  Eigen::VectorXd rhs(nf);
  for (Eigen::Index k = 0; k < nf; ++k) rhs[k] = b[freev[static_cast<size_t>(k)]];
  std::vector<Eigen::Triplet<double>> trip;
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) {
      const int r = rank[static_cast<size_t>(it.row())];
      if (r < 0) continue;
      if (many[static_cast<size_t>(j)])
        rhs[r] -= it.value() * values[j];
      else
        trip.emplace_back(r, rank[static_cast<size_t>(j)], it.value());
    }
  Eigen::SparseMatrix<double> Aff(nf, nf);
  Aff.setFromTriplets(trip.begin(), trip.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Aff);
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::VectorXd xf = ldlt.solve(rhs);
  double worst = 0;
  for (Eigen::Index k = 0; k < nf; ++k) worst = std::max(worst, std::abs(xa[freev[static_cast<size_t>(k)]] - xf[k]));
  EXPECT_LT(worst, 1e-9 * xf.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < n; ++i)
    if (many[static_cast<size_t>(i)]) {
      ASSERT_EQ(xa[i], values[i]);  // exact, not up to round-off
    }
}

// The reduced path on small systems too, where CHOLMOD's analysis of A_FF is simplicial (the
// factorisation then reads A_FF in its own numbering instead of the analysis' final order):
// the same solution as the full fixed pattern, the fixed vertices exact.
TEST(Envelope, ReducedSystemOfASmallMeshSolvesLikeTheFullFixedPattern) {
  for (int level = 1; level <= 3; ++level) {
    const Mesh m = test::jitter(icosphere(level), 0.01, 5);
    const SurfaceOperators ops = build_surface_operators(m);
    const Eigen::Index n = m.num_vertices();
    const Eigen::SparseMatrix<double> A = shifted_bilaplacian(ops);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(n), values = Eigen::VectorXd::Random(n);
    std::vector<char> fixed(static_cast<size_t>(n), 0);
    for (Eigen::Index i = 0; i < n; ++i)
      fixed[static_cast<size_t>(i)] = (static_cast<std::uint64_t>(i) * 2654435761u) % 100 < 40;
    ConstrainedQuadraticSolver reduced(A, &ops.topology), full(A, &ops.topology);
    full.set_reduced_systems(false);
    const Eigen::VectorXd x = reduced.solve(b, fixed, values), y = full.solve(b, fixed, values);
    if (SparseCholesky::backend() == "cholmod") {
      EXPECT_EQ(reduced.reduced_solves(), 1) << "icosphere " << level;
    }
    EXPECT_LT((x - y).norm() / y.norm(), 1e-10) << "icosphere " << level;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (fixed[static_cast<size_t>(i)]) {
        ASSERT_EQ(x[i], values[i]);
      }
    }
  }
}

TEST(Envelope, ComponentWithoutConstraintsGetsItsFallback) {
  const Mesh a = icosphere(1);
  const Mesh two = test::disjoint_union(a, a, 5.0);
  const SurfaceOperators ops = build_surface_operators(two);
  const Eigen::VectorXd g = two.V.col(2);
  std::vector<char> mask(static_cast<size_t>(two.num_vertices()), 0);
  mask[0] = 1;  // only the first sphere is constrained
  ThinPlateInterpolator tp(ops);
  const Eigen::VectorXd phi = tp.interpolate(g, mask, {0.0, 7.5});
  EXPECT_TRUE(phi.allFinite());
  for (Eigen::Index i = a.V.rows(); i < two.V.rows(); ++i) EXPECT_EQ(phi[i], 7.5);
  for (Eigen::Index i = 0; i < a.V.rows(); ++i) EXPECT_NEAR(phi[i], g[0], 1e-9);  // one constraint: constant
}

TEST(Emd, SeparatesTwoTonesOnAStrip) {
  // A long thin strip with g = fast + slow along its length, frequencies 8:1.
  const double length = 40.0;
  const Mesh m = grid(800, 4, length, 0.2);
  const SurfaceOperators ops = build_surface_operators(m);
  const Eigen::ArrayXd x = m.V.col(0).array() * (2 * std::numbers::pi / length);
  const Eigen::VectorXd fast = (16.0 * x).sin().matrix(), slow = (2.0 * x).sin().matrix();
  const Eigen::VectorXd g = fast + slow;
  const Decomposition d = emd(ops, g);
  ASSERT_GE(d.imfs.size(), 1u);
  const double c_fast = correlation(d.imfs[0], fast);
  const double c_slow = correlation(g - d.imfs[0], slow);
  std::printf("  strip: corr(IMF1, fast) = %.4f, corr(residue + later IMFs, slow) = %.4f\n", c_fast, c_slow);
  EXPECT_GT(c_fast, 0.9);
  EXPECT_GT(c_slow, 0.9);
}

TEST(Emd, ExtremaBecomeFewerFromImfOneToThree) {
  for (const char* name : {"lion.off", "armadillo.off", "fandisk.off"}) {
    const Mesh m = test::load(name);
    const SurfaceOperators ops = build_surface_operators(m);
    const Eigen::VectorXd s = mean_curvature_signal(ops, m.V);
    const Decomposition d = emd(ops, s);
    ASSERT_EQ(d.imfs.size(), 3u) << name << ": " << d.stop_reason;
    int counts[3];
    for (int k = 0; k < 3; ++k) {
      // Plateau vertices (fandisk's flat faces, where the IMFs are 0) are not oscillations.
      const Extrema e =
          find_strict_extrema(ops.topology, d.imfs[static_cast<size_t>(k)], 1e-9 * s.cwiseAbs().maxCoeff());
      counts[k] = static_cast<int>(e.maxima.size() + e.minima.size());
    }
    std::printf("  %-14s extrema of IMF 1..3: %d %d %d\n", name, counts[0], counts[1], counts[2]);
    EXPECT_GT(counts[0], counts[1]) << name;
    EXPECT_GT(counts[1], counts[2]) << name;
  }
}

TEST(Emd, StopsOnMonotonicResidueAndValidatesInput) {
  // A height function on a sphere has one maximum and one minimum: nothing to sift.
  const Mesh m = icosphere(3);
  const SurfaceOperators ops = build_surface_operators(m);
  const Decomposition d = emd(ops, m.V.col(2));
  EXPECT_EQ(d.imfs.size(), 0u);
  EXPECT_NE(d.stop_reason.find("monotonic"), std::string::npos);
  EXPECT_EQ((d.residue - m.V.col(2)).norm(), 0.0);
  EmdOptions bad;
  bad.levels = 0;
  EXPECT_THROW(emd(ops, m.V.col(2), bad), InvalidInput);
  EXPECT_THROW(emd(ops, Eigen::VectorXd::Zero(3)), InvalidInput);
}

TEST(Emd, FasterEnvelopeSolversDoNotChangeTheImfs) {
  // The optimised envelopes (two threads with one BLAS thread each, one shared analysis)
  // against serial ones and against the naive pipeline (every system analysed afresh): same
  // sifting, IMFs equal up to round-off (stated tolerance 1e-10 of |g|).
  for (const char* name : {"fandisk.off", "lion.off"}) {
    const Mesh m = test::load(name);
    const SurfaceOperators ops = build_surface_operators(m);
    const Eigen::VectorXd s = mean_curvature_signal(ops, m.V);
    EmdOptions serial, naive;
    serial.execution.parallel_envelopes = false;
    naive.execution.parallel_envelopes = false;
    naive.execution.reuse_analysis = false;
    const Decomposition a = emd(ops, s), b = emd(ops, s, serial), c = emd(ops, s, naive);
    ASSERT_EQ(a.imfs.size(), b.imfs.size()) << name;
    ASSERT_EQ(a.imfs.size(), c.imfs.size()) << name;
    double worst = 0;
    for (size_t k = 0; k < a.imfs.size(); ++k) {
      EXPECT_EQ(a.stats[k].sifting_iterations, b.stats[k].sifting_iterations) << name;
      EXPECT_EQ(a.stats[k].sifting_iterations, c.stats[k].sifting_iterations) << name;
      worst = std::max({worst, (a.imfs[k] - b.imfs[k]).norm(), (a.imfs[k] - c.imfs[k]).norm()});
    }
    std::printf("%s: largest IMF difference optimised vs serial / naive %.2e (|g| %.2e)\n", name, worst, s.norm());
    EXPECT_LT(worst, 1e-10 * s.norm()) << name;
  }
}
