#include "meshemd/emd/envelope.h"

#include <algorithm>
#include <future>

#include "meshemd/core/errors.h"
#include "meshemd/solver/blas_threads.h"
#include "meshemd/solver/gram.h"

namespace meshemd {

Eigen::SparseMatrix<double> with_full_diagonal(const Eigen::SparseMatrix<double>& A) {
  Eigen::SparseMatrix<double> I(A.rows(), A.cols());
  I.setIdentity();
  Eigen::SparseMatrix<double> out = A + 0.0 * I;
  out.makeCompressed();
  return out;
}

ConstrainedQuadraticSolver::ConstrainedQuadraticSolver(const Eigen::SparseMatrix<double>& A)
    : A_(with_full_diagonal(A)), solver_(CholeskySolver::ordering_or_env(Ordering::Metis)) {
  work_.matrix = A_;
  diag_ = A_.diagonal();
  solver_.analyze(work_.matrix);
}

void ConstrainedQuadraticSolver::set_matrix(const Eigen::SparseMatrix<double>& A) {
  Eigen::SparseMatrix<double> B = with_full_diagonal(A);
  const bool same = B.rows() == A_.rows() && B.nonZeros() == A_.nonZeros() &&
                    std::equal(B.outerIndexPtr(), B.outerIndexPtr() + B.outerSize() + 1, A_.outerIndexPtr()) &&
                    std::equal(B.innerIndexPtr(), B.innerIndexPtr() + B.nonZeros(), A_.innerIndexPtr());
  A_ = std::move(B);
  diag_ = A_.diagonal();
  if (!same) {
    work_.matrix = A_;
    work2_.matrix = Eigen::SparseMatrix<double>();
    solver_.analyze(work_.matrix);
    second_current_ = false;
  }
}

void ConstrainedQuadraticSolver::eliminate(const Eigen::VectorXd& b, const std::vector<char>& fixed,
                                           const Eigen::VectorXd& values, Work& w) const {
  const Eigen::Index n = A_.rows();
  if (b.size() != n || values.size() != n || static_cast<Eigen::Index>(fixed.size()) != n)
    throw InvalidInput("constrained solve: sizes do not match the matrix");
  if (w.matrix.nonZeros() != A_.nonZeros() || w.matrix.rows() != n) w.matrix = A_;
  Eigen::VectorXd gC = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i)
    if (fixed[static_cast<size_t>(i)]) gC[i] = values[i];
  w.rhs = b - A_ * gC;
  const double* a = A_.valuePtr();
  double* m = w.matrix.valuePtr();
  for (Eigen::Index c = 0; c < n; ++c) {
    const bool fc = fixed[static_cast<size_t>(c)];
    for (Eigen::Index k = A_.outerIndexPtr()[c]; k < A_.outerIndexPtr()[c + 1]; ++k) {
      const Eigen::Index r = A_.innerIndexPtr()[k];
      if (!fc && !fixed[static_cast<size_t>(r)]) m[k] = a[k];
      else if (r == c) m[k] = a[k] > 0 ? a[k] : 1.0;
      else m[k] = 0.0;
    }
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (fixed[static_cast<size_t>(i)]) w.rhs[i] = (diag_[i] > 0 ? diag_[i] : 1.0) * values[i];
}

Eigen::VectorXd ConstrainedQuadraticSolver::factor_and_solve(CholeskySolver& solver, Work& w,
                                                             const std::vector<char>& fixed,
                                                             const Eigen::VectorXd& values) {
  solver.factorize(w.matrix);
  Eigen::VectorXd x = solver.solve(w.rhs);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (fixed[static_cast<size_t>(i)]) x[i] = values[i];  // exact, not up to round-off
  return x;
}

Eigen::VectorXd ConstrainedQuadraticSolver::solve(const Eigen::VectorXd& b, const std::vector<char>& fixed,
                                                  const Eigen::VectorXd& values) {
  eliminate(b, fixed, values, work_);
  if (!reuse_analysis_) solver_.analyze(work_.matrix);
  return factor_and_solve(solver_, work_, fixed, values);
}

std::shared_ptr<const SharedAnalysis> ConstrainedQuadraticSolver::release_analysis() {
  second_.reset();
  second_current_ = false;
  if (!reuse_analysis_ || !CholeskySolver::can_copy_analysis()) return nullptr;
  solver_.keep_analysis_only();
  auto sa = std::make_shared<SharedAnalysis>(SharedAnalysis{std::move(solver_), {}, {}});
  sa->outer.assign(A_.outerIndexPtr(), A_.outerIndexPtr() + A_.outerSize() + 1);
  sa->inner.assign(A_.innerIndexPtr(), A_.innerIndexPtr() + A_.nonZeros());
  return sa;
}

CholeskySolver& ConstrainedQuadraticSolver::second_solver() {
  if (!second_) second_ = std::make_unique<CholeskySolver>(solver_.ordering());
  if (!second_current_) {
    if (CholeskySolver::can_copy_analysis()) second_->copy_analysis(solver_);
    else second_->analyze(work_.matrix);
    second_current_ = true;
  }
  return *second_;
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> ConstrainedQuadraticSolver::solve_pair(
    const Eigen::VectorXd& b, const std::vector<char>& fixed_a, const Eigen::VectorXd& values_a,
    const std::vector<char>& fixed_b, const Eigen::VectorXd& values_b, bool parallel) {
  if (!parallel || !reuse_analysis_) {
    Eigen::VectorXd xa = solve(b, fixed_a, values_a);
    Eigen::VectorXd xb = solve(b, fixed_b, values_b);
    return {std::move(xa), std::move(xb)};
  }
  CholeskySolver& other = second_solver();
  eliminate(b, fixed_a, values_a, work_);
  eliminate(b, fixed_b, values_b, work2_);
  const ScopedBlasThreads one_each(1);
  auto fut = std::async(std::launch::async, [&] {
    const ScopedBlasThreads one(1);  // this thread's OpenMP setting
    return factor_and_solve(other, work2_, fixed_b, values_b);
  });
  Eigen::VectorXd xa;
  try {
    xa = factor_and_solve(solver_, work_, fixed_a, values_a);
  } catch (...) {
    fut.wait();
    throw;
  }
  Eigen::VectorXd xb = fut.get();
  return {std::move(xa), std::move(xb)};
}

void pin_free_components(const MeshTopology& t, std::vector<char>& fixed, Eigen::VectorXd& values,
                         const std::vector<double>& fallback, const std::vector<char>* anchored) {
  std::vector<char> has(static_cast<size_t>(t.num_components), 0);
  for (int i = 0; i < t.num_vertices; ++i)
    if (fixed[static_cast<size_t>(i)] || (anchored && (*anchored)[static_cast<size_t>(i)]))
      has[static_cast<size_t>(t.component[static_cast<size_t>(i)])] = 1;
  for (int i = 0; i < t.num_vertices; ++i) {
    const auto c = static_cast<size_t>(t.component[static_cast<size_t>(i)]);
    if (!has[c]) {
      fixed[static_cast<size_t>(i)] = 1;
      values[i] = fallback.at(c);
    }
  }
}

namespace {
Eigen::SparseMatrix<double> thin_plate_matrix(const SurfaceOperators& ops) {
  const Eigen::Index n = ops.L.rows();
  // M^{-1} with a floor: vertices whose faces are all degenerate (or isolated vertices) get a
  // small positive area so that no entry becomes infinite.
  const double mean_area = n > 0 ? ops.areas.sum() / static_cast<double>(n) : 1.0;
  Eigen::VectorXd inv(n);
  for (Eigen::Index i = 0; i < n; ++i) inv[i] = 1.0 / std::max(ops.areas[i], 1e-8 * (mean_area > 0 ? mean_area : 1.0));
  return gram(ops.L, &inv);
}
}  // namespace

ThinPlateInterpolator::ThinPlateInterpolator(const SurfaceOperators& ops, bool reuse_analysis)
    : topology_(&ops.topology), solver_(thin_plate_matrix(ops)) {
  solver_.set_reuse_analysis(reuse_analysis);
}

Eigen::VectorXd ThinPlateInterpolator::interpolate(const Eigen::VectorXd& values, const std::vector<char>& constrained,
                                                   const std::vector<double>& fallback) {
  if (values.size() != topology_->num_vertices || static_cast<int>(constrained.size()) != topology_->num_vertices)
    throw InvalidInput("interpolate: values and constraints must have one entry per vertex");
  std::vector<char> fixed(constrained);
  Eigen::VectorXd target = values;
  pin_free_components(*topology_, fixed, target, fallback);
  return solver_.solve(Eigen::VectorXd::Zero(values.size()), fixed, target);
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> ThinPlateInterpolator::interpolate_pair(
    const Eigen::VectorXd& values, const std::vector<char>& constrained_a, const std::vector<double>& fallback_a,
    const std::vector<char>& constrained_b, const std::vector<double>& fallback_b, bool parallel) {
  const int n = topology_->num_vertices;
  if (values.size() != n || static_cast<int>(constrained_a.size()) != n || static_cast<int>(constrained_b.size()) != n)
    throw InvalidInput("interpolate: values and constraints must have one entry per vertex");
  std::vector<char> fa(constrained_a), fb(constrained_b);
  Eigen::VectorXd ta = values, tb = values;
  pin_free_components(*topology_, fa, ta, fallback_a);
  pin_free_components(*topology_, fb, tb, fallback_b);
  return solver_.solve_pair(Eigen::VectorXd::Zero(values.size()), fa, ta, fb, tb, parallel);
}

}  // namespace meshemd
