#include "meshemd/linalg/constrained_quadratic.h"

#include <string>

#include "linalg/constrained_quadratic_solver.h"
#include "meshemd/errors.h"
#include "util/execution.h"

namespace meshemd {

ConstrainedQuadratic::ConstrainedQuadratic(const Eigen::SparseMatrix<double>& A, const ExecutionPolicy& execution)
    : execution_(execution) {
  if (A.rows() != A.cols()) throw InvalidInput("constrained quadratic: the matrix is not square");
  const detail::ExecutionScope scope(execution_);
  Eigen::SparseMatrix<double> full = with_full_diagonal(A);
  impl_ = std::make_unique<ConstrainedQuadraticSolver>(std::move(full));
}
ConstrainedQuadratic::~ConstrainedQuadratic() = default;
ConstrainedQuadratic::ConstrainedQuadratic(ConstrainedQuadratic&&) noexcept = default;
ConstrainedQuadratic& ConstrainedQuadratic::operator=(ConstrainedQuadratic&&) noexcept = default;

Eigen::VectorXd ConstrainedQuadratic::solve(const Eigen::VectorXd& b, const std::vector<char>& fixed,
                                            const Eigen::VectorXd& values) {
  const Eigen::Index n = size();
  if (b.size() != n || values.size() != n || static_cast<Eigen::Index>(fixed.size()) != n)
    throw InvalidInput("constrained quadratic: b, fixed and values need " + std::to_string(n) + " entries each");
  const detail::ExecutionScope scope(execution_);
  return impl_->solve(b, fixed, values);
}

void ConstrainedQuadratic::set_matrix(const Eigen::SparseMatrix<double>& A) {
  if (A.rows() != size() || A.cols() != size())
    throw InvalidInput("constrained quadratic: the new matrix has another size");
  const detail::ExecutionScope scope(execution_);
  impl_->set_matrix(with_full_diagonal(A));
}

Eigen::Index ConstrainedQuadratic::size() const { return impl_->matrix().rows(); }
std::int64_t ConstrainedQuadratic::analyses() const { return impl_->analyses(); }
std::int64_t ConstrainedQuadratic::factorizations() const { return impl_->factorizations(); }

}  // namespace meshemd
