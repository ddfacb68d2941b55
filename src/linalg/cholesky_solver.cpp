#include "meshemd/linalg/cholesky_solver.h"

#include "linalg/sparse_cholesky.h"
#include "util/execution.h"

namespace meshemd {

CholeskySolver::CholeskySolver(Ordering ordering, const ExecutionPolicy& execution)
    : impl_(std::make_unique<SparseCholesky>(ordering)), execution_(execution) {}
CholeskySolver::~CholeskySolver() = default;
CholeskySolver::CholeskySolver(CholeskySolver&&) noexcept = default;
CholeskySolver& CholeskySolver::operator=(CholeskySolver&&) noexcept = default;

void CholeskySolver::analyze(const Eigen::SparseMatrix<double>& A) {
  const detail::ExecutionScope scope(execution_);
  impl_->analyze(A);
}

void CholeskySolver::factorize(const Eigen::SparseMatrix<double>& A) {
  const detail::ExecutionScope scope(execution_);
  impl_->factorize(A);
}

void CholeskySolver::compute(const Eigen::SparseMatrix<double>& A) {
  analyze(A);
  factorize(A);
}

Eigen::MatrixXd CholeskySolver::solve(const Eigen::MatrixXd& B) const {
  const detail::ExecutionScope scope(execution_);
  return impl_->solve(B);
}

bool CholeskySolver::factorized() const { return impl_->factorized(); }
Eigen::Index CholeskySolver::rows() const { return impl_->rows(); }
std::int64_t CholeskySolver::analyses() const { return impl_->analyses(); }
std::int64_t CholeskySolver::factorizations() const { return impl_->factorizations(); }
std::string CholeskySolver::backend() { return SparseCholesky::backend(); }

}  // namespace meshemd
