#include "linalg/constrained_quadratic_solver.h"

#include <algorithm>
#include <future>
#include <numeric>
#include <system_error>

#include "linalg/blas_threads.h"
#include "linalg/gram.h"
#include "linalg/ordering.h"
#include "linalg/process_hooks.h"
#include "meshemd/errors.h"
#include "util/execution.h"
#include "util/parallel.h"

namespace meshemd {

Eigen::SparseMatrix<double> with_full_diagonal(const Eigen::SparseMatrix<double>& A) {
  Eigen::SparseMatrix<double> I(A.rows(), A.cols());
  I.setIdentity();
  Eigen::SparseMatrix<double> out = A + 0.0 * I;
  out.makeCompressed();
  return out;
}

namespace {
// A with every diagonal entry stored, in place (Eigen 3.4's SparseMatrix has no move
// operations: swaps, not std::move, avoid copies of the 2-ring matrices).
void set_full(Eigen::SparseMatrix<double>& A) {
  if (has_full_diagonal(A)) return;
  Eigen::SparseMatrix<double> full = with_full_diagonal(A);
  A.swap(full);
}
}  // namespace

bool has_full_diagonal(const Eigen::SparseMatrix<double>& A) {
  if (!A.isCompressed() || A.rows() != A.cols()) return false;
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  for (Eigen::Index c = 0; c < A.cols(); ++c)
    if (!std::binary_search(inner + outer[c], inner + outer[c + 1], static_cast<int>(c))) return false;
  return true;
}

ConstrainedQuadraticSolver::ConstrainedQuadraticSolver(const Eigen::SparseMatrix<double>& A,
                                                       const MeshTopology* topology)
    : ConstrainedQuadraticSolver(Eigen::SparseMatrix<double>(A), topology) {}

ConstrainedQuadraticSolver::ConstrainedQuadraticSolver(Eigen::SparseMatrix<double>&& A, const MeshTopology* topology)
    : topology_(topology && topology->num_vertices == A.rows() ? topology : nullptr),
      solver_(SparseCholesky::ordering_for(Ordering::Metis)) {
  set_full(A);
  A_.swap(A);
  diag_ = A_.diagonal();
  analyze_pattern();
}

void ConstrainedQuadraticSolver::set_reuse_analysis(bool reuse) {
  if (reuse == reuse_analysis_) return;  // (no wait for a background analysis)
  join_analysis();
  reuse_analysis_ = reuse;
  if (!reuse) {  // the naive baseline takes CHOLMOD's own path
    permuted_.reset();
    ordered_.reset();
  }
  permuted_stale_ = reuse && !permuted_;
}

SeparatorGraph ConstrainedQuadraticSolver::separator_graph() const {
  SeparatorGraph g;
  if (topology_) {
    g.offsets = topology_->vv_offsets.data();
    g.adjacency = topology_->vv.data();
    g.vertices = topology_->num_vertices;
  }
  return g;
}

void ConstrainedQuadraticSolver::analyze_pattern() {
  join_analysis();
  work_ = Work{};
  work2_ = Work{};
  second_current_ = false;
  permuted_.reset();
  ordered_.reset();
  permuted_stale_ = true;
  const SeparatorGraph g = separator_graph();
  if (!start_background_analysis(topology_ ? &g : nullptr)) solver_.analyze(A_, topology_ ? &g : nullptr);
}

// The nested dissection (most of an analysis: 1.7 of 2.1 s at 416k vertices) is done here;
// CHOLMOD's symbolic pass over its order (0.3-0.4 s there, on one core) and the permuted
// pattern of its final order then run in a thread of the lowest priority. A solve that
// fixes enough vertices for the reduced path (every FPMD envelope) takes A_FF in the
// dissection's own order from ordered_ and needs neither, so FPMD's first pair of
// factorisations starts at once and the symbolic pass takes the cores the pair leaves idle;
// any other solve waits for it (prepare). The analysis is the same as solver_.analyze() with
// this ordering (SparseCholesky::analyze_permuted), so solves on the full pattern and the
// analysis handed to the reconstruction do not change.
bool ConstrainedQuadraticSolver::start_background_analysis(const SeparatorGraph* guide) {
  if (!reuse_analysis_ || solver_.ordering() != Ordering::Metis || !nested_dissection_available() ||
      !SparseCholesky::can_copy_analysis())
    return false;
  std::vector<int> perm = nested_dissection(A_, {}, guide);
  if (static_cast<Eigen::Index>(perm.size()) != A_.rows()) return false;
  auto order = std::make_shared<const PermutedLower>(PermutedLower::build(A_, std::move(perm)));
  if (!order->valid()) return false;
  ordered_ = order;
  permuted_stale_ = false;  // set again by the task if it cannot make permuted_
  auto task = [this, order] {
    solver_.analyze_permuted(*order);         // (reads order's pattern in place)
    if (!solver_.accepts_permuted()) return;  // simplicial: solves go through A itself
    auto p = std::make_shared<const PermutedLower>(order->reordered(solver_.permutation()));
    if (p->valid())
      permuted_ = std::move(p);
    else
      permuted_stale_ = true;  // built from A after the join
  };
  if (detail::execution().background_analysis && default_threads() >= 2) {
    try {
      pending_ = std::async(std::launch::async, [task, policy = detail::execution()] {
        const detail::ExecutionScope inherited(policy, true);
        if (const auto started = detail::process_hooks().background_thread_started) started();
        task();
      });
      return true;
    } catch (const std::system_error&) {  // no thread to be had: analyse here
    }
  }
  task();
  return true;
}

void ConstrainedQuadraticSolver::join_analysis() const {
  if (pending_.valid()) pending_.get();
}

void ConstrainedQuadraticSolver::prepare(const std::vector<char>& fixed) {
  if (ordered_ && reduce(fixed)) return;
  join_analysis();
  build_permuted();
}

void ConstrainedQuadraticSolver::build_permuted() {
  if (!permuted_stale_) return;
  permuted_stale_ = false;
  permuted_.reset();
  if (!reuse_analysis_ || !solver_.accepts_permuted()) return;
  auto p = std::make_shared<PermutedLower>(PermutedLower::build(A_, solver_.permutation()));
  if (p->valid()) permuted_ = std::move(p);
}

void ConstrainedQuadraticSolver::set_matrix(const Eigen::SparseMatrix<double>& A) {
  set_matrix(Eigen::SparseMatrix<double>(A));
}

void ConstrainedQuadraticSolver::set_matrix(Eigen::SparseMatrix<double>&& A) {
  set_full(A);
  // (A background analysis reads ordered_, not A_: a matrix of the same pattern is swapped in
  // while it runs.)
  const bool same = A.rows() == A_.rows() && A.nonZeros() == A_.nonZeros() &&
                    std::equal(A.outerIndexPtr(), A.outerIndexPtr() + A.outerSize() + 1, A_.outerIndexPtr()) &&
                    std::equal(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros(), A_.innerIndexPtr());
  A_.swap(A);
  diag_ = A_.diagonal();
  if (!same) analyze_pattern();
}

void ConstrainedQuadraticSolver::eliminate(const Eigen::VectorXd& b, const std::vector<char>& fixed,
                                           const Eigen::VectorXd& values, Work& w, int threads) const {
  const Eigen::Index n = A_.rows();
  if (b.size() != n || values.size() != n || static_cast<Eigen::Index>(fixed.size()) != n)
    throw InvalidInput("constrained solve: sizes do not match the matrix");
  const int* outer = A_.outerIndexPtr();
  const int* inner = A_.innerIndexPtr();
  const double* a = A_.valuePtr();
  // b_F - A_FC g_C from the fixed columns only; fixed rows: A_cc x_c = A_cc g_c.
  w.rhs = b;
  for (Eigen::Index c = 0; c < n; ++c)
    if (fixed[static_cast<size_t>(c)])
      for (int k = outer[c]; k < outer[c + 1]; ++k) w.rhs[inner[k]] -= a[k] * values[c];
  for (Eigen::Index i = 0; i < n; ++i)
    if (fixed[static_cast<size_t>(i)]) w.rhs[i] = (diag_[i] > 0 ? diag_[i] : 1.0) * values[i];
  w.use_reduced = reduce(fixed);
  w.threads = threads;
  if (const PermutedLower* order = w.use_reduced ? reduced_order() : permuted_.get()) {
    const PermutedLower& p = *order;
    w.fixed_permuted.resize(static_cast<size_t>(n));
    for (Eigen::Index k = 0; k < n; ++k)
      w.fixed_permuted[static_cast<size_t>(k)] = fixed[static_cast<size_t>(p.perm[static_cast<size_t>(k)])];
    if (w.use_reduced) {
      build_reduced(p, w, threads);
      return;
    }
    p.shape(w.permuted);
    double* m = w.permuted.valuePtr();
    const char* fp = w.fixed_permuted.data();
    parallel_chunks(
        n,
        [&](std::int64_t j0, std::int64_t j1) {
          for (auto j = static_cast<size_t>(j0); j < static_cast<size_t>(j1); ++j) {
            const auto q0 = static_cast<size_t>(p.outer[j]), q1 = static_cast<size_t>(p.outer[j + 1]);
            if (fp[j]) {
              // Column of a fixed vertex: its diagonal (first, rows ascending), zeros below.
              const double d = a[p.source[q0]];
              m[q0] = d > 0 ? d : 1.0;
              for (size_t q = q0 + 1; q < q1; ++q) m[q] = 0.0;
            } else {
              for (size_t q = q0; q < q1; ++q) m[q] = fp[p.inner[q]] ? 0.0 : a[p.source[q]];
            }
          }
        },
        threads);
    return;
  }
  if (w.matrix.nonZeros() != A_.nonZeros() || w.matrix.rows() != n) w.matrix = A_;
  double* m = w.matrix.valuePtr();
  for (Eigen::Index c = 0; c < n; ++c) {
    const bool fc = fixed[static_cast<size_t>(c)];
    for (Eigen::Index k = outer[c]; k < outer[c + 1]; ++k) {
      const Eigen::Index r = inner[k];
      if (!fc && !fixed[static_cast<size_t>(r)])
        m[k] = a[k];
      else if (r == c)
        m[k] = a[k] > 0 ? a[k] : 1.0;
      else
        m[k] = 0.0;
    }
  }
}

bool ConstrainedQuadraticSolver::reduce(const std::vector<char>& fixed) const {
  if (!reduced_order() || reduced_min_fixed_ > 1) return false;
  const auto n_fixed = std::count_if(fixed.begin(), fixed.end(), [](char c) { return c != 0; });
  return n_fixed < static_cast<std::ptrdiff_t>(fixed.size()) &&
         static_cast<double>(n_fixed) >= reduced_min_fixed_ * static_cast<double>(fixed.size());
}

void ConstrainedQuadraticSolver::build_reduced(const PermutedLower& p, Work& w, int threads) const {
  // A_FF's lower triangle in the order of p (the dissection's, or the analysis'): the free
  // columns of the permuted lower pattern, renumbered by rank (a monotone map: rows stay
  // sorted, diagonal first), each entry's value by its position in A's value array.
  const auto n = static_cast<Eigen::Index>(p.perm.size());
  const char* fp = w.fixed_permuted.data();
  std::vector<int> rank(static_cast<size_t>(n), -1);
  w.reduced_vertex.clear();
  for (Eigen::Index j = 0; j < n; ++j)
    if (!fp[j]) {
      rank[static_cast<size_t>(j)] = static_cast<int>(w.reduced_vertex.size());
      w.reduced_vertex.push_back(p.perm[static_cast<size_t>(j)]);
    }
  const auto m = static_cast<Eigen::Index>(w.reduced_vertex.size());
  PermutedLower& R = w.reduced_pattern;
  R.perm.resize(static_cast<size_t>(m));
  std::iota(R.perm.begin(), R.perm.end(), 0);  // already in the order to analyse
  std::vector<int>& outer = R.outer;
  outer.assign(static_cast<size_t>(m) + 1, 0);
  parallel_chunks(
      n,
      [&](std::int64_t j0, std::int64_t j1) {
        for (auto j = static_cast<size_t>(j0); j < static_cast<size_t>(j1); ++j) {
          if (fp[j]) continue;
          int c = 0;
          for (int q = p.outer[j]; q < p.outer[j + 1]; ++q) c += fp[p.inner[static_cast<size_t>(q)]] ? 0 : 1;
          outer[static_cast<size_t>(rank[j]) + 1] = c;
        }
      },
      threads);
  for (Eigen::Index k = 0; k < m; ++k) outer[static_cast<size_t>(k) + 1] += outer[static_cast<size_t>(k)];
  R.inner.resize(static_cast<size_t>(outer.back()));
  R.source.resize(static_cast<size_t>(outer.back()));
  parallel_chunks(
      n,
      [&](std::int64_t j0, std::int64_t j1) {
        for (auto j = static_cast<size_t>(j0); j < static_cast<size_t>(j1); ++j) {
          if (fp[j]) continue;
          auto out = static_cast<size_t>(outer[static_cast<size_t>(rank[j])]);
          for (int q = p.outer[j]; q < p.outer[j + 1]; ++q) {
            const auto row = static_cast<size_t>(p.inner[static_cast<size_t>(q)]);
            if (fp[row]) continue;
            R.inner[out] = rank[row];
            R.source[out++] = p.source[static_cast<size_t>(q)];
          }
        }
      },
      threads);
}

Eigen::VectorXd ConstrainedQuadraticSolver::factor_and_solve(SparseCholesky& solver, Work& w,
                                                             const std::vector<char>& fixed,
                                                             const Eigen::VectorXd& values) const {
  if (w.use_reduced) {
    // The analysis from the pattern alone; the matrix then gathered straight into the
    // analysis' final order (its postorder of the elimination tree), as the full path's is
    // (PermutedLower::reordered), so that the factorisation reads it without CHOLMOD's two
    // transposes (~70 ms of a 0.6-0.9 s reduced factorisation at 416k vertices). Simplicial
    // analyses factorise the matrix in its own numbering.
    w.reduced_solver.analyze_permuted(w.reduced_pattern);
    Eigen::SparseMatrix<double>().swap(w.reduced);  // (gather keeps a pattern of the same size)
    PermutedLower final_order;
    if (w.reduced_solver.accepts_permuted()) final_order = w.reduced_pattern.reordered(w.reduced_solver.permutation());
    if (final_order.valid()) {
      final_order.gather(A_.valuePtr(), w.reduced, w.threads);
      final_order = PermutedLower{};  // both patterns freed before the factor is allocated
      w.reduced_pattern = PermutedLower{};
      w.reduced_solver.factorize_permuted_lower(w.reduced);
    } else {
      w.reduced_pattern.gather(A_.valuePtr(), w.reduced, w.threads);
      w.reduced_solver.factorize(w.reduced);
    }
    const auto m = static_cast<Eigen::Index>(w.reduced_vertex.size());
    Eigen::VectorXd rhs(m);
    for (Eigen::Index k = 0; k < m; ++k) rhs[k] = w.rhs[w.reduced_vertex[static_cast<size_t>(k)]];
    const Eigen::VectorXd y = w.reduced_solver.solve(rhs);
    w.reduced_solver = SparseCholesky(Ordering::Default);  // its factor is not needed again
    Eigen::VectorXd x = values;                            // fixed vertices exact
    for (Eigen::Index k = 0; k < m; ++k) x[w.reduced_vertex[static_cast<size_t>(k)]] = y[k];
    return x;
  }
  if (permuted_)
    solver.factorize_permuted_lower(w.permuted);
  else
    solver.factorize(w.matrix);
  Eigen::VectorXd x = solver.solve(w.rhs);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (fixed[static_cast<size_t>(i)]) x[i] = values[i];  // exact, not up to round-off
  return x;
}

Eigen::VectorXd ConstrainedQuadraticSolver::solve(const Eigen::VectorXd& b, const std::vector<char>& fixed,
                                                  const Eigen::VectorXd& values) {
  prepare(fixed);
  eliminate(b, fixed, values, work_, 0);
  if (!reuse_analysis_) {
    const SeparatorGraph g = separator_graph();
    solver_.analyze(work_.matrix, topology_ ? &g : nullptr);
  }
  Eigen::VectorXd x = factor_and_solve(solver_, work_, fixed, values);
  if (work_.use_reduced) ++reduced_solves_;
  return x;
}

std::shared_ptr<const SharedAnalysis> ConstrainedQuadraticSolver::release_analysis() {
  join_analysis();
  build_permuted();
  ordered_.reset();
  second_.reset();
  second_current_ = false;
  work_ = Work{};
  work2_ = Work{};
  if (!reuse_analysis_ || !SparseCholesky::can_copy_analysis()) return nullptr;
  solver_.keep_analysis_only();
  auto sa = std::make_shared<SharedAnalysis>(SharedAnalysis{std::move(solver_), {}, {}, permuted_});
  sa->outer.assign(A_.outerIndexPtr(), A_.outerIndexPtr() + A_.outerSize() + 1);
  sa->inner.assign(A_.innerIndexPtr(), A_.innerIndexPtr() + A_.nonZeros());
  return sa;
}

SparseCholesky& ConstrainedQuadraticSolver::second_solver() {
  join_analysis();
  if (!second_) second_ = std::make_unique<SparseCholesky>(solver_.ordering());
  if (!second_current_) {
    if (SparseCholesky::can_copy_analysis())
      second_->copy_analysis(solver_);
    else
      second_->analyze(A_);  // (non-CHOLMOD builds: the ordering is AMD)
    second_current_ = true;
  }
  return *second_;
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> ConstrainedQuadraticSolver::solve_pair(
    const Eigen::VectorXd& b, const std::vector<char>& fixed_a, const Eigen::VectorXd& values_a,
    const std::vector<char>& fixed_b, const Eigen::VectorXd& values_b, bool parallel) {
  if (!parallel || !reuse_analysis_ || !detail::concurrent_factorizations()) {
    Eigen::VectorXd xa = solve(b, fixed_a, values_a);
    Eigen::VectorXd xb = solve(b, fixed_b, values_b);
    return {std::move(xa), std::move(xb)};
  }
  prepare(fixed_a);
  prepare(fixed_b);
  // The second envelope needs a solver with the analysis only off the reduced path.
  SparseCholesky& other = reduce(fixed_b) ? solver_ : second_solver();
  const ScopedBlasThreads one_each(1);
  // Each thread eliminates its own constraints (one thread each) and factorises.
  auto fut = std::async(std::launch::async, [&, policy = detail::execution()] {
    const detail::ExecutionScope inherited(policy, true);
    const ScopedBlasThreads one(1);  // this thread's OpenMP setting
    eliminate(b, fixed_b, values_b, work2_, 1);
    return factor_and_solve(other, work2_, fixed_b, values_b);
  });
  Eigen::VectorXd xa;
  try {
    eliminate(b, fixed_a, values_a, work_, 1);
    xa = factor_and_solve(solver_, work_, fixed_a, values_a);
  } catch (...) {
    fut.wait();
    throw;
  }
  Eigen::VectorXd xb = fut.get();
  reduced_solves_ += (work_.use_reduced ? 1 : 0) + (work2_.use_reduced ? 1 : 0);
  return {std::move(xa), std::move(xb)};
}

}  // namespace meshemd
