// CholeskySolver against an independent dense factorisation; parallel_chunks.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "meshemd/generators/generators.h"
#include "meshemd/operators/surface_operators.h"
#include "meshemd/solver/cholesky.h"
#include "meshemd/util/parallel.h"

using namespace meshemd;

namespace {
// L^T L + mu^2 I of an icosphere: the 2-ring pattern of every envelope and reconstruction.
Eigen::SparseMatrix<double> two_ring_system(double mu2, int subdivisions = 3) {
  const Mesh m = icosphere(subdivisions);
  const SurfaceOperators ops = build_surface_operators(m);
  Eigen::SparseMatrix<double> I(m.num_vertices(), m.num_vertices());
  I.setIdentity();
  return Eigen::SparseMatrix<double>(ops.L.transpose()) * ops.L + mu2 * I;
}
}  // namespace

TEST(Cholesky, SolvesMatchADenseFactorisationInOneOrTwoThreads) {
  const Eigen::SparseMatrix<double> A = two_ring_system(0.01);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 40);
  const Eigen::MatrixXd Xd = Eigen::MatrixXd(A).llt().solve(B);
  for (Ordering o : {Ordering::Amd, Ordering::Metis}) {
    CholeskySolver s(o);
    s.compute(A);
    const Eigen::MatrixXd X1 = s.solve(B), X2 = s.solve_two_threads(B);
    EXPECT_LT((X1 - Xd).norm() / Xd.norm(), 1e-10);
    EXPECT_LT((X2 - X1).norm() / X1.norm(), 1e-14);  // the same arithmetic, split by columns
    EXPECT_LT((A * X2 - B).norm() / B.norm(), 1e-10);
  }
}

// B^T A^{-1} B from sparse triangular solves (the Woodbury capacitance of the reconstruction)
// against dense solves: on a small system (CHOLMOD picks a simplicial LDL' factor) and on a
// 10k one (supernodal), with columns of B as sparse as the reconstruction's (a few entries).
TEST(Cholesky, InverseGramMatchesDenseSolves) {
  for (int sub : {3, 5}) {
    const Eigen::SparseMatrix<double> A = two_ring_system(0.01, sub);
    const Eigen::Index n = A.rows(), m = 50;
    std::vector<Eigen::Triplet<double>> trip;
    for (Eigen::Index k = 0; k < m; ++k)
      for (Eigen::Index j = 0; j < 4; ++j)
        trip.emplace_back(static_cast<int>((k * 97 + j * 13) % n), static_cast<int>(k), 1.0 + 0.1 * static_cast<double>(j));
    trip.emplace_back(0, 3, -2.0);  // two columns sharing a row
    Eigen::SparseMatrix<double> B(n, m);
    B.setFromTriplets(trip.begin(), trip.end());
    for (Ordering o : {Ordering::Amd, Ordering::Metis}) {
      CholeskySolver s(o);
      s.compute(A);
      const Eigen::MatrixXd Bd = Eigen::MatrixXd(B);
      const Eigen::MatrixXd ref = Bd.transpose() * (sub == 3 ? Eigen::MatrixXd(Eigen::MatrixXd(A).llt().solve(Bd)) : s.solve(Bd));
      const std::int64_t before = s.solves();
      const Eigen::MatrixXd G = s.inverse_gram(B);
      // With CHOLMOD the sparse path itself ran (one call), not the dense fallback (2 per block).
      if (CholeskySolver::backend() == "cholmod") {
        EXPECT_EQ(s.solves() - before, 1) << sub;
      }
      EXPECT_LT((G - ref).norm() / ref.norm(), 1e-10) << sub;
      EXPECT_LT((G - G.transpose()).norm() / G.norm(), 1e-14) << sub;
      // The solver's own factor is untouched: a dense solve still works and agrees.
      const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
      EXPECT_LT((A * s.solve(b) - b).norm() / b.norm(), 1e-9) << sub;
    }
  }
}

TEST(Cholesky, CopiedAnalysisFactorisesAnotherMatrixOfThePattern) {
  const Eigen::SparseMatrix<double> A = two_ring_system(0.01), C = two_ring_system(1.0);
  CholeskySolver a(Ordering::Metis), c(Ordering::Metis);
  a.analyze(A);
  c.copy_analysis(a);
  a.factorize(A);
  c.factorize(C);
  EXPECT_EQ(c.analyses(), 0);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(A.rows());
  EXPECT_LT((C * c.solve(b) - b).norm() / b.norm(), 1e-12);
  EXPECT_LT((A * a.solve(b) - b).norm() / b.norm(), 1e-10);
}

TEST(Parallel, ChunksCoverEveryIndexOnceAndRethrow) {
  for (std::int64_t n : {0, 1, 100, 5000, 100001}) {
    std::vector<int> hits(static_cast<size_t>(n), 0);
    parallel_chunks(
        n,
        [&](std::int64_t b, std::int64_t e) {
          for (std::int64_t i = b; i < e; ++i) ++hits[static_cast<size_t>(i)];
        },
        4, 1000);
    for (int h : hits) ASSERT_EQ(h, 1) << n;
  }
  EXPECT_THROW(parallel_chunks(
                   10000,
                   [](std::int64_t b, std::int64_t) {
                     if (b > 0) throw std::runtime_error("chunk");
                   },
                   2, 100),
               std::runtime_error);
}
