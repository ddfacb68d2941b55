// SparseCholesky against an independent dense factorisation; parallel_chunks.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "linalg/gram.h"
#include "linalg/ordering.h"
#include "linalg/sparse_cholesky.h"
#include "meshemd/errors.h"
#include "meshemd/generators/generators.h"
#include "meshemd/linalg/cholesky_solver.h"
#include "meshemd/linalg/constrained_quadratic.h"
#include "meshemd/operators/surface_operators.h"
#include "meshemd/runtime/process_runtime.h"
#include "meshemd/util/diagnostics.h"
#include "util/parallel.h"

#ifdef MESHEMD_TEST_OPENMP
#include <omp.h>
#endif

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
    SparseCholesky s(o);
    s.compute(A);
    const Eigen::MatrixXd X1 = s.solve(B), X2 = s.solve_two_threads(B);
    EXPECT_LT((X1 - Xd).norm() / Xd.norm(), 1e-10);
    EXPECT_LT((X2 - X1).norm() / X1.norm(), 1e-14);  // the same arithmetic, split by columns
    EXPECT_LT((A * X2 - B).norm() / B.norm(), 1e-10);
  }
}

// The two-thread supernodal solve against CHOLMOD's and a direct residual: on one sphere (the
// tree split below its top separators) and on two disjoint ones (a forest), for 1, 3 and 7
// right-hand sides; a factor below the size limit takes CHOLMOD's solve.
TEST(Cholesky, ParallelSolveMatchesTheSerialSolve) {
  const Eigen::SparseMatrix<double> one = two_ring_system(0.01, 6);
  Eigen::SparseMatrix<double> two(2 * one.rows(), 2 * one.cols());
  {
    std::vector<Eigen::Triplet<double>> t;
    for (int c = 0; c < one.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(one, c); it; ++it) {
        t.emplace_back(static_cast<int>(it.row()), c, it.value());
        t.emplace_back(static_cast<int>(it.row() + one.rows()), static_cast<int>(c + one.cols()), 2 * it.value());
      }
    two.setFromTriplets(t.begin(), t.end());
  }
  for (const Eigen::SparseMatrix<double>* A : {&one, static_cast<const Eigen::SparseMatrix<double>*>(&two)}) {
    SparseCholesky s(Ordering::Metis);
    s.compute(*A);
    ASSERT_GE(s.factor_nonzeros(), SparseCholesky::kParallelSolveMinNonzeros);
    for (int cols : {1, 3, 7}) {
      const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A->rows(), cols);
      const auto before = s.parallel_solves();
      const Eigen::MatrixXd X = s.solve_parallel(B), Xs = s.solve(B);
      if (default_threads() > 1) {
        EXPECT_EQ(s.parallel_solves(), before + 1);
      }
      EXPECT_LT((X - Xs).norm() / Xs.norm(), 1e-13) << cols;
      EXPECT_LT((*A * X - B).norm() / B.norm(), 1e-11) << cols;
    }
  }
  SparseCholesky small(Ordering::Metis);
  small.compute(two_ring_system(0.01, 3));
  ASSERT_LT(small.factor_nonzeros(), SparseCholesky::kParallelSolveMinNonzeros);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(small.rows(), 3);
  EXPECT_EQ(small.solve_parallel(B), small.solve(B));
  EXPECT_EQ(small.parallel_solves(), 0);
}

// B^T A^{-1} B from sparse triangular solves (the Woodbury capacitance of the reconstruction)
// against dense solves: on a small system (CHOLMOD picks a simplicial LDL' factor) and on a
// 10k one (supernodal), with columns of B as sparse as the reconstruction's (a few entries).
// B^T A^{-1} B against dense solves, on supernodal factors (the blocked solve on the reaches:
// 150 columns, so several blocks of 32 and groups of supernodes, one column empty, two
// sharing a row) and on a simplicial one (sparse solves on the factor's simplicial copy).
TEST(Cholesky, InverseGramMatchesDenseSolves) {
  Eigen::SparseMatrix<double> path(3000, 3000);  // tridiagonal: CHOLMOD factors it simplicially
  {
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < 3000; ++i) {
      t.emplace_back(i, i, 2.01);
      if (i > 0) t.emplace_back(i, i - 1, -1.0);
      if (i + 1 < 3000) t.emplace_back(i, i + 1, -1.0);
    }
    path.setFromTriplets(t.begin(), t.end());
  }
  const std::vector<std::pair<Eigen::SparseMatrix<double>, bool>> cases = {
      {two_ring_system(0.01, 3), true}, {two_ring_system(0.01, 5), true}, {path, false}};
  for (const auto& [A, supernodal] : cases) {
    const Eigen::Index n = A.rows(), m = 150;
    std::vector<Eigen::Triplet<double>> trip;
    for (Eigen::Index k = 0; k < m; ++k)
      for (Eigen::Index j = 0; j < 4 && k != 7; ++j)
        trip.emplace_back(static_cast<int>((k * 97 + j * 13) % n), static_cast<int>(k),
                          1.0 + 0.1 * static_cast<double>(j));
    trip.emplace_back(0, 3, -2.0);  // two columns sharing a row
    Eigen::SparseMatrix<double> B(n, m);
    B.setFromTriplets(trip.begin(), trip.end());
    const Eigen::MatrixXd Bd = Eigen::MatrixXd(B);
    for (Ordering o : {Ordering::Amd, Ordering::Metis}) {
      SparseCholesky s(o);
      s.compute(A);
      if (SparseCholesky::backend() == "cholmod") {
        EXPECT_EQ(s.supernodes() > 0, supernodal) << n;
      }
      const Eigen::MatrixXd ref =
          Bd.transpose() * (n < 1000 ? Eigen::MatrixXd(Eigen::MatrixXd(A).llt().solve(Bd)) : s.solve(Bd));
      const std::int64_t before = s.solves();
      const Eigen::MatrixXd G = s.inverse_gram(B);
      // With CHOLMOD the sparse path itself ran (one call), not the dense fallback (2 per block).
      if (SparseCholesky::backend() == "cholmod") {
        EXPECT_EQ(s.solves() - before, 1) << n;
      }
      EXPECT_LT((G - ref).norm() / ref.norm(), 1e-10) << n;
      EXPECT_LT((G - G.transpose()).norm() / G.norm(), 1e-14) << n;
      EXPECT_EQ(G.row(7).norm() + G.col(7).norm(), 0.0) << n;
      // The solver's own factor is untouched: a dense solve still works and agrees.
      const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
      EXPECT_LT((A * s.solve(b) - b).norm() / b.norm(), 1e-9) << n;
    }
  }
}

TEST(Cholesky, CopiedAnalysisFactorisesAnotherMatrixOfThePattern) {
  const Eigen::SparseMatrix<double> A = two_ring_system(0.01), C = two_ring_system(1.0);
  SparseCholesky a(Ordering::Metis), c(Ordering::Metis);
  a.analyze(A);
  c.copy_analysis(a);
  a.factorize(A);
  c.factorize(C);
  EXPECT_EQ(c.analyses(), 0);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(A.rows());
  EXPECT_LT((C * c.solve(b) - b).norm() / b.norm(), 1e-12);
  EXPECT_LT((A * a.solve(b) - b).norm() / b.norm(), 1e-10);
}

// S = tril(P A P^T) gathered through PermutedLower against Eigen's own symmetric permutation.
TEST(Cholesky, PermutedLowerIsTheLowerTriangleOfThePermutedMatrix) {
  if (SparseCholesky::backend() != "cholmod") GTEST_SKIP() << "needs CHOLMOD";
  Eigen::SparseMatrix<double> A = two_ring_system(0.01);
  for (Eigen::Index k = 0; k < A.nonZeros(); ++k)
    A.valuePtr()[k] += 1e-3 * static_cast<double>(k % 7);              // distinct values
  A = Eigen::SparseMatrix<double>(A.selfadjointView<Eigen::Lower>());  // symmetric again
  A.makeCompressed();
  SparseCholesky s(Ordering::Metis);
  s.analyze(A);
  const std::vector<int> perm = s.permutation();
  ASSERT_EQ(static_cast<Eigen::Index>(perm.size()), A.rows());
  const PermutedLower p = PermutedLower::build(A, perm);
  ASSERT_TRUE(p.valid());
  Eigen::SparseMatrix<double> S;
  p.gather(A.valuePtr(), S);
  // Eigen: (P A P^T)(i, j) = A(perm[i], perm[j]), i.e. new index of old row r is inv[r].
  Eigen::VectorXi inv(A.rows());
  for (int k = 0; k < A.rows(); ++k) inv[perm[static_cast<size_t>(k)]] = k;
  const Eigen::PermutationMatrix<Eigen::Dynamic> P(inv);
  Eigen::SparseMatrix<double> full;
  full = A.twistedBy(P);
  const Eigen::SparseMatrix<double> ref = full.triangularView<Eigen::Lower>();
  ASSERT_EQ(S.nonZeros(), ref.nonZeros());
  EXPECT_EQ((Eigen::MatrixXd(S) - Eigen::MatrixXd(ref)).cwiseAbs().maxCoeff(), 0.0);
  // Rows ascending in every column, the diagonal first.
  for (Eigen::Index j = 0; j < S.cols(); ++j) {
    ASSERT_EQ(S.innerIndexPtr()[S.outerIndexPtr()[j]], j);
    for (int q = S.outerIndexPtr()[j] + 1; q < S.outerIndexPtr()[j + 1]; ++q)
      ASSERT_LT(S.innerIndexPtr()[q - 1], S.innerIndexPtr()[q]);
  }
  EXPECT_FALSE(PermutedLower::build(A, std::vector<int>(perm.begin(), perm.end() - 1)).valid());
  std::vector<int> twice(perm);
  twice[1] = twice[0];
  EXPECT_FALSE(PermutedLower::build(A, twice).valid());
}

// The supernodal factorisation fed with S directly against cholmod_factorize on A, on a 10k
// system (CHOLMOD chooses supernodal there): the same solution; not positive definite throws.
TEST(Cholesky, FactorisingThePermutedLowerTriangleSolvesLikeTheMatrix) {
  if (SparseCholesky::backend() != "cholmod") GTEST_SKIP() << "needs CHOLMOD";
  const Eigen::SparseMatrix<double> A = two_ring_system(0.01, 5);
  SparseCholesky a(Ordering::Metis), b(Ordering::Metis);
  a.compute(A);
  b.copy_analysis(a);
  ASSERT_TRUE(b.accepts_permuted());
  const PermutedLower p = PermutedLower::build(A, b.permutation());
  Eigen::SparseMatrix<double> S;
  p.gather(A.valuePtr(), S);
  b.factorize_permuted_lower(S);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
  const Eigen::MatrixXd Xa = a.solve(B), Xb = b.solve(B);
  EXPECT_LT((Xb - Xa).norm() / Xa.norm(), 1e-13);
  EXPECT_LT((A * Xb - B).norm() / B.norm(), 1e-10);
  // -A is negative definite.
  Eigen::SparseMatrix<double> N = S;
  N *= -1.0;
  EXPECT_THROW(b.factorize_permuted_lower(N), SolverError);
  EXPECT_FALSE(b.factorized());
  b.factorize_permuted_lower(S);  // and the solver recovers
  EXPECT_LT((A * b.solve(B) - B).norm() / B.norm(), 1e-10);
  // Without an analysis it refuses.
  SparseCholesky c(Ordering::Metis);
  EXPECT_FALSE(c.accepts_permuted());
  EXPECT_THROW(c.factorize_permuted_lower(S), SolverError);
}

// CHOLMOD's OpenMP regions (Debian's build opens them in its supernodal factorisation) run
// inline inside the solver (the process runtime's GOMP_parallel, runtime/inline_openmp.cpp,
// with ExecutionPolicy::serial_solver_openmp, as in this test program: test_main.cpp). Called from a thread of a team
// of two (a caller's own parallel region), where an inline body would see two threads and do half of each loop, they go
// through libgomp as nested teams of one: the same arithmetic, so the same solution bit for bit.
TEST(Cholesky, OpenMPRegionsRunInlineOutsideATeamAndThroughLibgompInOne) {
  if (SparseCholesky::backend() != "cholmod") GTEST_SKIP() << "needs CHOLMOD";
  if (!dlsym(RTLD_DEFAULT, "omp_get_num_threads")) GTEST_SKIP() << "no OpenMP runtime in the process";
  const Eigen::SparseMatrix<double> A = two_ring_system(0.01, 5);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
  SparseCholesky s(Ordering::Metis);
  s.analyze(A);
  ASSERT_GT(s.factor_flops(), 0.0);
  const long before = meshemd::runtime::inline_openmp_regions_run();
  s.factorize(A);
  const Eigen::MatrixXd X1 = s.solve(B);
  EXPECT_GT(meshemd::runtime::inline_openmp_regions_run() - before, 100);  // one or more per supernode
  EXPECT_LT((A * X1 - B).norm() / B.norm(), 1e-10);
#ifdef MESHEMD_TEST_OPENMP
  Eigen::MatrixXd X2;
  int team = 0;
  long inlined = -1;
  std::string error;
#pragma omp parallel num_threads(2)
  {
    if (omp_get_thread_num() == 0) {
      team = omp_get_num_threads();
      const long b = meshemd::runtime::inline_openmp_regions_run();
      try {  // an exception must not leave the region
        s.factorize(A);
        X2 = s.solve(B);
      } catch (const std::exception& e) {
        error = e.what();
      }
      inlined = meshemd::runtime::inline_openmp_regions_run() - b;
    }
  }
  if (team != 2) GTEST_SKIP() << "OpenMP gave a team of " << team;
  ASSERT_EQ(error, "");
  EXPECT_EQ(inlined, 0);
  EXPECT_EQ((X2 - X1).cwiseAbs().maxCoeff(), 0.0);
#endif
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

// A principal submatrix analysed in the order that an analysis of the whole matrix gave it:
// by the fill-path lemma its factor's pattern is a subset of the whole's (never more fill),
// and it solves like an independent factorisation of that submatrix.
TEST(Cholesky, PrincipalSubmatrixInTheInheritedOrderFillsNoMore) {
  if (SparseCholesky::backend() != "cholmod") GTEST_SKIP() << "needs CHOLMOD";
  const Eigen::SparseMatrix<double> A = two_ring_system(0.01, 5);
  const Eigen::Index n = A.rows();
  SparseCholesky whole(Ordering::Metis);
  whole.analyze(A);
  const std::vector<int> perm = whole.permutation();
  ASSERT_EQ(static_cast<Eigen::Index>(perm.size()), n);
  // Drop every fourth vertex (by a hash, not by the ordering), keep the rest in the whole's order.
  std::vector<int> keep;
  for (int k = 0; k < n; ++k)
    if ((perm[static_cast<size_t>(k)] * 2654435761u) % 4 != 0) keep.push_back(perm[static_cast<size_t>(k)]);
  const auto m = static_cast<Eigen::Index>(keep.size());
  std::vector<int> rank(static_cast<size_t>(n), -1);
  for (Eigen::Index k = 0; k < m; ++k) rank[static_cast<size_t>(keep[static_cast<size_t>(k)])] = static_cast<int>(k);
  std::vector<Eigen::Triplet<double>> trip;
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) {
      const int r = rank[static_cast<size_t>(it.row())], c = rank[static_cast<size_t>(j)];
      if (r >= 0 && c >= 0) trip.emplace_back(r, c, it.value());
    }
  Eigen::SparseMatrix<double> sub(m, m);
  sub.setFromTriplets(trip.begin(), trip.end());
  SparseCholesky inherited(Ordering::Metis);
  inherited.analyze_in_order(sub);
  EXPECT_EQ(inherited.analyses(), 1);
  EXPECT_LE(inherited.factor_nonzeros(), whole.factor_nonzeros());
  EXPECT_LT(inherited.factor_flops(), whole.factor_flops());
  inherited.factorize(sub);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(m);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> independent(sub);
  ASSERT_EQ(independent.info(), Eigen::Success);
  const Eigen::VectorXd x = inherited.solve(b), y = independent.solve(b);
  EXPECT_LT((x - y).norm() / y.norm(), 1e-10);
  EXPECT_LT((sub * x - b).norm() / b.norm(), 1e-10);
}

// The analysis read from S = tril(P A P^T) in S's own order against CHOLMOD's analysis of A
// with P as the given ordering (what analyze() does with the nested dissection): the same
// final permutation (P followed by the postorder), fill and flops; factorised, the same
// solution. And the permuted pattern of that final order, renumbered from P's, against one
// built from A: the same entries, taken from the same positions of A.
TEST(Cholesky, AnalysisOfThePermutedLowerTriangleIsTheAnalysisWithThatOrdering) {
  if (SparseCholesky::backend() != "cholmod" || !nested_dissection_available()) GTEST_SKIP() << "needs CHOLMOD, METIS";
  const Eigen::SparseMatrix<double> A = two_ring_system(0.01, 5);
  const std::vector<int> p0 = nested_dissection(A);
  ASSERT_EQ(static_cast<Eigen::Index>(p0.size()), A.rows());
  SparseCholesky direct(Ordering::Metis);
  direct.analyze(A);  // the same nested dissection inside, then CHOLMOD's own permuting
  const PermutedLower order = PermutedLower::build(A, p0);
  SparseCholesky fromS(Ordering::Metis);
  fromS.analyze_permuted(order);  // its pattern only
  EXPECT_EQ(fromS.analyses(), 1);
  const std::vector<int> pf = fromS.permutation();
  EXPECT_EQ(pf, direct.permutation());
  EXPECT_NE(pf, p0);  // the postorder did renumber (else this test shows little)
  EXPECT_EQ(fromS.factor_nonzeros(), direct.factor_nonzeros());
  EXPECT_EQ(fromS.factor_flops(), direct.factor_flops());
  const PermutedLower final_order = order.reordered(pf), built = PermutedLower::build(A, pf);
  ASSERT_TRUE(final_order.valid());
  EXPECT_EQ(final_order.perm, built.perm);
  EXPECT_EQ(final_order.outer, built.outer);
  EXPECT_EQ(final_order.inner, built.inner);
  EXPECT_EQ(final_order.source, built.source);
  ASSERT_TRUE(fromS.accepts_permuted());
  Eigen::SparseMatrix<double> F;
  final_order.gather(A.valuePtr(), F);
  fromS.factorize_permuted_lower(F);
  direct.factorize(A);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 2);
  const Eigen::MatrixXd X = fromS.solve(B);
  EXPECT_LT((X - direct.solve(B)).norm() / X.norm(), 1e-13);
  EXPECT_LT((A * X - B).norm() / B.norm(), 1e-10);
  // A renumbering that is not a postorder of S's tree (the reverse) is refused.
  EXPECT_FALSE(order.reordered(std::vector<int>(p0.rbegin(), p0.rend())).valid());
  EXPECT_FALSE(order.reordered(std::vector<int>(p0.begin(), p0.end() - 1)).valid());
}

// Wide amalgamation (the default up to kWideAmalgamationMaxRows rows) against CHOLMOD's: fewer
// supernodes for the same system, and the same solution to round-off (both against a direct
// residual); a factor of more entries, since zeros are stored. Auto follows the size.
TEST(Cholesky, WideAmalgamationMergesSupernodesAndSolvesTheSame) {
  const Eigen::SparseMatrix<double> A = two_ring_system(0.01, 5);  // 10,242 vertices
  const Eigen::VectorXd b = Eigen::VectorXd::Random(A.rows());
  SparseCholesky cholmod(Ordering::Metis), wide(Ordering::Metis);
  cholmod.set_amalgamation(Amalgamation::Cholmod);
  wide.set_amalgamation(Amalgamation::Wide);
  cholmod.compute(A);
  wide.compute(A);
  if (SparseCholesky::backend() == "cholmod") {
    ASSERT_GT(cholmod.supernodes(), 0);
    ASSERT_GT(wide.supernodes(), 0);
    EXPECT_LT(wide.supernodes(), cholmod.supernodes() * 3 / 4);
  }
  const Eigen::VectorXd x1 = cholmod.solve(b), x2 = wide.solve(b);
  EXPECT_LT((A * x1 - b).norm() / b.norm(), 1e-10);
  EXPECT_LT((A * x2 - b).norm() / b.norm(), 1e-10);
  EXPECT_LT((x2 - x1).norm() / x1.norm(), 1e-11);

  SparseCholesky automatic;
  automatic.set_amalgamation(Amalgamation::Cholmod);
  EXPECT_FALSE(automatic.wide_amalgamation(1000));
  automatic.set_amalgamation(Amalgamation::Wide);
  EXPECT_TRUE(automatic.wide_amalgamation(SparseCholesky::kWideAmalgamationMaxRows + 1));
  automatic.set_amalgamation(Amalgamation::Auto);
  EXPECT_TRUE(automatic.wide_amalgamation(SparseCholesky::kWideAmalgamationMaxRows));
  EXPECT_FALSE(automatic.wide_amalgamation(SparseCholesky::kWideAmalgamationMaxRows + 1));
  {  // the execution policy's amalgamation applies where the solver's is Auto
    ExecutionPolicy p;
    p.wide_supernodes = false;
    const ScopedExecutionPolicy scope(p);
    EXPECT_FALSE(automatic.wide_amalgamation(1000));
  }
}

// The public solver API (meshemd/linalg/): a factorisation reused for many right-hand sides,
// and the constrained quadratic against an independent dense elimination.
TEST(PublicLinalg, CholeskySolverSolvesManyColumnsAndRefactorises) {
  const Eigen::SparseMatrix<double> A = two_ring_system(0.01, 3);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 5);
  CholeskySolver solver(Ordering::Amd);
  EXPECT_THROW(solver.solve(B), SolverError);  // before a factorisation
  solver.analyze(A);
  solver.factorize(A);
  const Eigen::MatrixXd X = solver.solve(B);
  const Eigen::MatrixXd dense = Eigen::MatrixXd(A).llt().solve(B);
  EXPECT_LT((X - dense).norm() / dense.norm(), 1e-10);
  const Eigen::SparseMatrix<double> A2 = 2.0 * A;  // new values, same pattern: no new analysis
  solver.factorize(A2);
  EXPECT_LT((solver.solve(B) - 0.5 * dense).norm() / dense.norm(), 1e-10);
  EXPECT_EQ(solver.analyses(), 1);
  EXPECT_EQ(solver.factorizations(), 2);
  EXPECT_THROW(solver.solve(Eigen::MatrixXd::Ones(3, 1)), SolverError);
  Eigen::SparseMatrix<double> indefinite = A;
  indefinite.coeffRef(0, 0) = -1.0;
  EXPECT_THROW(solver.factorize(indefinite), SolverError);
}

TEST(PublicLinalg, ConstrainedQuadraticEqualsADenseElimination) {
  const Eigen::SparseMatrix<double> A = two_ring_system(0.0, 2);  // singular: a bi-Laplacian
  const Eigen::Index n = A.rows();
  std::vector<char> fixed(static_cast<size_t>(n), 0);
  for (Eigen::Index i = 0; i < n; i += 7) fixed[static_cast<size_t>(i)] = 1;
  const Eigen::VectorXd values = Eigen::VectorXd::Random(n), b = Eigen::VectorXd::Random(n);
  ConstrainedQuadratic q(A);
  const Eigen::VectorXd x = q.solve(b, fixed, values);
  // Independent: x_F = A_FF^{-1} (b_F - A_FC values_C) with dense blocks.
  std::vector<Eigen::Index> F, C;
  for (Eigen::Index i = 0; i < n; ++i) (fixed[static_cast<size_t>(i)] ? C : F).push_back(i);
  const Eigen::MatrixXd D(A);
  Eigen::MatrixXd AFF(F.size(), F.size()), AFC(F.size(), C.size());
  Eigen::VectorXd bF(F.size()), gC(C.size());
  for (size_t r = 0; r < F.size(); ++r) {
    bF[static_cast<Eigen::Index>(r)] = b[F[r]];
    for (size_t c = 0; c < F.size(); ++c)
      AFF(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = D(F[r], F[c]);
    for (size_t c = 0; c < C.size(); ++c)
      AFC(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = D(F[r], C[c]);
  }
  for (size_t c = 0; c < C.size(); ++c) gC[static_cast<Eigen::Index>(c)] = values[C[c]];
  const Eigen::VectorXd xF = AFF.llt().solve(bF - AFC * gC);
  for (size_t c = 0; c < C.size(); ++c) EXPECT_EQ(x[C[c]], values[C[c]]);
  double err = 0;
  for (size_t r = 0; r < F.size(); ++r) err = std::max(err, std::abs(x[F[r]] - xF[static_cast<Eigen::Index>(r)]));
  EXPECT_LT(err / xF.cwiseAbs().maxCoeff(), 1e-8);
  // Another constraint set and new values of A: one factorisation each, one analysis.
  std::vector<char> other(static_cast<size_t>(n), 0);
  for (Eigen::Index i = 3; i < n; i += 5) other[static_cast<size_t>(i)] = 1;
  q.solve(b, other, values);
  q.set_matrix(3.0 * A);
  const Eigen::VectorXd x3 = q.solve(3.0 * b, fixed, values);
  EXPECT_LT((x3 - x).cwiseAbs().maxCoeff() / x.cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(q.analyses(), 1);
  EXPECT_EQ(q.factorizations(), 3);
  EXPECT_THROW(q.solve(b, std::vector<char>(3, 0), values), InvalidInput);
}

TEST(Cholesky, NotPositiveDefiniteByRoundingIsRegularisedAndNoted) {
  // A 2x2 block [[1, 1], [1, 1 - 1e-12]] (one eigenvalue -5e-13) beside a well-conditioned
  // diagonal: not positive definite, but well within 1e-10 of the largest diagonal entry.
  const int n = 6;
  std::vector<Eigen::Triplet<double>> t{{0, 0, 1.0}, {1, 0, 1.0}, {0, 1, 1.0}, {1, 1, 1.0 - 1e-12}};
  for (int i = 2; i < n; ++i) t.emplace_back(i, i, 2.0);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Diagnostics diagnostics;
  ExecutionPolicy policy;
  policy.diagnostics = &diagnostics;
  const ScopedExecutionPolicy scope(policy);
  SparseCholesky solver;
  solver.compute(A);
  EXPECT_TRUE(solver.factorized());
  EXPECT_DOUBLE_EQ(solver.regularization(), SparseCholesky::kRegularization * 2.0);
  ASSERT_EQ(diagnostics.warnings().size(), 1u);
  EXPECT_NE(diagnostics.warnings()[0].find("not positive definite"), std::string::npos);
  // The factor is the regularised matrix's: it solves (A + δI) x = b.
  Eigen::SparseMatrix<double> R = A;
  for (int i = 0; i < n; ++i) R.coeffRef(i, i) += solver.regularization();
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  const Eigen::VectorXd x = solver.solve(b);
  // Backward stable: the residual is rounding times |R| |x|, and |x| ~ |b| / δ here.
  EXPECT_LT((R * x - b).norm(), 1e-4 * b.norm());
  // A positive definite matrix again: no regularisation.
  solver.factorize(A + Eigen::SparseMatrix<double>(Eigen::VectorXd::Ones(n).asDiagonal()));
  EXPECT_EQ(solver.regularization(), 0.0);
  // Clearly indefinite: an error, not a regularised answer.
  Eigen::SparseMatrix<double> B = A;
  B.coeffRef(3, 3) = -1.0;
  EXPECT_THROW(solver.factorize(B), SolverError);
  EXPECT_FALSE(solver.factorized());
}

TEST(Cholesky, AFactorBeyondTheMemoryLimitIsRefusedBeforeItIsAllocated) {
  const Eigen::SparseMatrix<double> A = two_ring_system(1.0);
  ExecutionPolicy policy;
  policy.max_factor_bytes = 1000;  // far below any factor of this system
  {
    const ScopedExecutionPolicy scope(policy);
    SparseCholesky solver;
    try {
      solver.analyze(A);
      FAIL() << "no ResourceError";
    } catch (const ResourceError& e) {
      EXPECT_NE(std::string(e.what()).find(std::to_string(A.rows()) + " rows"), std::string::npos) << e.what();
    }
  }
  policy.max_factor_bytes = std::size_t{1} << 40;
  const ScopedExecutionPolicy scope(policy);
  SparseCholesky solver;
  solver.compute(A);
  EXPECT_TRUE(solver.factorized());
}
