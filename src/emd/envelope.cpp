#include "meshemd/emd/envelope.h"

#include "meshemd/core/errors.h"

namespace meshemd {

ThinPlateInterpolator::ThinPlateInterpolator(const SurfaceOperators& ops) : topology_(&ops.topology) {
  const Eigen::Index n = ops.L.rows();
  // M^{-1} with a floor: vertices whose faces are all degenerate (or isolated vertices) get a
  // small positive area so that no entry becomes infinite.
  const double mean_area = n > 0 ? ops.areas.sum() / static_cast<double>(n) : 1.0;
  Eigen::VectorXd inv(n);
  for (Eigen::Index i = 0; i < n; ++i)
    inv[i] = 1.0 / std::max(ops.areas[i], 1e-8 * (mean_area > 0 ? mean_area : 1.0));
  Q_ = ops.L.transpose() * inv.asDiagonal() * ops.L;
  // Every vertex needs a stored diagonal entry (isolated vertices have none).
  Eigen::SparseMatrix<double> I(n, n);
  I.setIdentity();
  Q_ = Q_ + 0.0 * I;
  Q_.makeCompressed();
  work_ = Q_;
  diag_ = Q_.diagonal();
  solver_.analyze(work_);
}

Eigen::VectorXd ThinPlateInterpolator::interpolate(const Eigen::VectorXd& values,
                                                   const std::vector<char>& constrained,
                                                   const std::vector<double>& fallback) {
  const MeshTopology& t = *topology_;
  const Eigen::Index n = Q_.rows();
  if (values.size() != n || static_cast<Eigen::Index>(constrained.size()) != n)
    throw InvalidInput("interpolate: values and constraints must have one entry per vertex");
  // Components without constraints: fixed to their fallback constant.
  std::vector<char> has(static_cast<size_t>(t.num_components), 0);
  for (Eigen::Index i = 0; i < n; ++i)
    if (constrained[static_cast<size_t>(i)]) has[static_cast<size_t>(t.component[static_cast<size_t>(i)])] = 1;
  std::vector<char> fixed(constrained);
  Eigen::VectorXd target = values;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto c = static_cast<size_t>(t.component[static_cast<size_t>(i)]);
    if (!has[c]) {
      fixed[static_cast<size_t>(i)] = 1;
      target[i] = fallback.at(c);
    }
  }
  // Eliminated system on Q's pattern; right side -Q_FC g_C.
  Eigen::VectorXd gC = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i)
    if (fixed[static_cast<size_t>(i)]) gC[i] = target[i];
  Eigen::VectorXd rhs = -(Q_ * gC);
  const double* q = Q_.valuePtr();
  double* w = work_.valuePtr();
  for (Eigen::Index c = 0; c < n; ++c) {
    const bool fc = fixed[static_cast<size_t>(c)];
    for (Eigen::Index k = Q_.outerIndexPtr()[c]; k < Q_.outerIndexPtr()[c + 1]; ++k) {
      const Eigen::Index r = Q_.innerIndexPtr()[k];
      const bool fr = fixed[static_cast<size_t>(r)];
      if (!fc && !fr) w[k] = q[k];
      else if (r == c) w[k] = q[k] > 0 ? q[k] : 1.0;
      else w[k] = 0.0;
    }
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (fixed[static_cast<size_t>(i)]) rhs[i] = (diag_[i] > 0 ? diag_[i] : 1.0) * target[i];
  solver_.factorize(work_);
  Eigen::VectorXd phi = solver_.solve(rhs);
  for (Eigen::Index i = 0; i < n; ++i)
    if (fixed[static_cast<size_t>(i)]) phi[i] = target[i];  // exact, not up to round-off
  return phi;
}

}  // namespace meshemd
