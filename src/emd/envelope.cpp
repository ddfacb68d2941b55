#include "meshemd/emd/envelope.h"

#include <algorithm>

#include "meshemd/core/errors.h"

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
  work_ = A_;
  diag_ = A_.diagonal();
  solver_.analyze(work_);
}

void ConstrainedQuadraticSolver::set_matrix(const Eigen::SparseMatrix<double>& A) {
  Eigen::SparseMatrix<double> B = with_full_diagonal(A);
  const bool same = B.rows() == A_.rows() && B.nonZeros() == A_.nonZeros() &&
                    std::equal(B.outerIndexPtr(), B.outerIndexPtr() + B.outerSize() + 1, A_.outerIndexPtr()) &&
                    std::equal(B.innerIndexPtr(), B.innerIndexPtr() + B.nonZeros(), A_.innerIndexPtr());
  A_ = std::move(B);
  diag_ = A_.diagonal();
  if (!same) {
    work_ = A_;
    solver_.analyze(work_);
  }
}

Eigen::VectorXd ConstrainedQuadraticSolver::solve(const Eigen::VectorXd& b, const std::vector<char>& fixed,
                                                  const Eigen::VectorXd& values) {
  const Eigen::Index n = A_.rows();
  if (b.size() != n || values.size() != n || static_cast<Eigen::Index>(fixed.size()) != n)
    throw InvalidInput("constrained solve: sizes do not match the matrix");
  Eigen::VectorXd gC = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i)
    if (fixed[static_cast<size_t>(i)]) gC[i] = values[i];
  Eigen::VectorXd rhs = b - A_ * gC;
  const double* a = A_.valuePtr();
  double* w = work_.valuePtr();
  for (Eigen::Index c = 0; c < n; ++c) {
    const bool fc = fixed[static_cast<size_t>(c)];
    for (Eigen::Index k = A_.outerIndexPtr()[c]; k < A_.outerIndexPtr()[c + 1]; ++k) {
      const Eigen::Index r = A_.innerIndexPtr()[k];
      if (!fc && !fixed[static_cast<size_t>(r)]) w[k] = a[k];
      else if (r == c) w[k] = a[k] > 0 ? a[k] : 1.0;
      else w[k] = 0.0;
    }
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (fixed[static_cast<size_t>(i)]) rhs[i] = (diag_[i] > 0 ? diag_[i] : 1.0) * values[i];
  solver_.factorize(work_);
  Eigen::VectorXd x = solver_.solve(rhs);
  for (Eigen::Index i = 0; i < n; ++i)
    if (fixed[static_cast<size_t>(i)]) x[i] = values[i];  // exact, not up to round-off
  return x;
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
  return ops.L.transpose() * inv.asDiagonal() * ops.L;
}
}  // namespace

ThinPlateInterpolator::ThinPlateInterpolator(const SurfaceOperators& ops)
    : topology_(&ops.topology), solver_(thin_plate_matrix(ops)) {}

Eigen::VectorXd ThinPlateInterpolator::interpolate(const Eigen::VectorXd& values, const std::vector<char>& constrained,
                                                   const std::vector<double>& fallback) {
  if (values.size() != topology_->num_vertices || static_cast<int>(constrained.size()) != topology_->num_vertices)
    throw InvalidInput("interpolate: values and constraints must have one entry per vertex");
  std::vector<char> fixed(constrained);
  Eigen::VectorXd target = values;
  pin_free_components(*topology_, fixed, target, fallback);
  return solver_.solve(Eigen::VectorXd::Zero(values.size()), fixed, target);
}

}  // namespace meshemd
