#include "meshemd/reconstruct/reconstruct.h"

#include <cmath>

#include "meshemd/core/errors.h"
#include "meshemd/core/signal.h"

namespace meshemd {

ReconstructionTarget parse_reconstruction_target(const std::string& name) {
  if (name == "paper") return ReconstructionTarget::Paper;
  if (name == "delta") return ReconstructionTarget::Delta;
  throw InvalidInput("unknown reconstruction target '" + name + "' (use paper or delta)");
}

const char* target_name(ReconstructionTarget target) {
  return target == ReconstructionTarget::Paper ? "paper" : "delta";
}

std::string ReconstructionOptions::validate() const {
  if (!(mu > 0) || !std::isfinite(mu)) return "mu must be a positive number";
  if (!(nu > 0) || !std::isfinite(nu)) return "nu must be a positive number";
  if (!(cg_tolerance > 0)) return "cg_tolerance must be positive";
  if (cg_max_iterations < 1) return "cg_max_iterations must be at least 1";
  return {};
}

SurfaceReconstructor::SurfaceReconstructor(const Mesh& mesh, const SurfaceOperators& ops,
                                           const ReconstructionOptions& options)
    : options_(options), V_(mesh.V), N_(ops.normals), L_(ops.L),
      solver_(CholeskySolver::ordering_or_env(Ordering::Amd)) {
  if (const std::string why = options.validate(); !why.empty()) throw InvalidInput(why);
  if (mesh.V.rows() != ops.L.rows()) throw InvalidInput("operators do not belong to this mesh");
  const Eigen::Index n = mesh.V.rows();
  Lt_ = L_.transpose();
  D_ = Eigen::VectorXd::Constant(n, options.mu * options.mu);
  for (int v : ops.boundary_vertices) D_[v] = options.nu * options.nu;
  if (options.boundary_rows != BoundaryRows::Plain) {
    boundary_ = ops.boundary_vertices;
    projectors_ = boundary_projectors(ops, options.boundary_rows);
  }
  laplacian_ = laplacian_vectors(ops, V_, options.boundary_rows);
  SignalOptions so;
  so.boundary_rows = options.boundary_rows;
  signal_ = mean_curvature_signal(ops, V_, so);

  // M = L^T L + D; D is added as a sparse diagonal so that isolated vertices (no entry in
  // L^T L) are pinned too.
  Eigen::SparseMatrix<double> Dm(n, n);
  Dm.setIdentity();
  Dm.diagonal() = D_;
  const Eigen::SparseMatrix<double> M = Lt_ * L_ + Dm;
  solver_.compute(M);
}

void SurfaceReconstructor::project(Eigen::MatrixXd& rows) const {
  for (size_t b = 0; b < boundary_.size(); ++b) rows.row(boundary_[b]) = rows.row(boundary_[b]) * projectors_[b];
}

Eigen::MatrixXd SurfaceReconstructor::apply_system(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd LX = L_ * X;
  project(LX);
  Eigen::MatrixXd Y = Lt_ * LX;
  Y += D_.asDiagonal() * X;
  return Y;
}

Eigen::MatrixXd SurfaceReconstructor::solve_targets(const Eigen::MatrixXd& targets) const {
  if (targets.rows() != V_.rows() || targets.cols() != 3)
    throw InvalidInput("reconstruction targets must be #V by 3");
  if (!targets.allFinite()) throw InvalidInput("reconstruction targets are not finite");
  Eigen::MatrixXd T = targets;
  project(T);
  const Eigen::MatrixXd rhs = Lt_ * T + D_.asDiagonal() * V_;
  Eigen::MatrixXd X = solver_.solve(rhs);
  stats_ = {};

  // Preconditioned CG on the matrix space (Frobenius inner product) with M^{-1} as the
  // preconditioner. With Pi = I the first step is exact and CG only refines round-off (a
  // near-degenerate mesh can make M ill-conditioned); with projected rows it converges in a
  // number of steps bounded by the rank of the low-rank change.
  const double rhs_norm = rhs.norm();
  Eigen::MatrixXd R = rhs - apply_system(X);
  double rel = rhs_norm > 0 ? R.norm() / rhs_norm : 0.0;
  if (rel <= options_.cg_tolerance) {
    stats_.relative_residual = rel;
    return X;
  }
  Eigen::MatrixXd Z = solver_.solve(R);
  Eigen::MatrixXd P = Z;
  double rz = (R.array() * Z.array()).sum();
  int it = 0;
  for (; it < options_.cg_max_iterations && rel > options_.cg_tolerance; ++it) {
    const Eigen::MatrixXd AP = apply_system(P);
    const double pap = (P.array() * AP.array()).sum();
    if (!(pap > 0)) break;
    const double alpha = rz / pap;
    X += alpha * P;
    R -= alpha * AP;
    rel = R.norm() / rhs_norm;
    if (rel <= options_.cg_tolerance) {
      ++it;
      break;
    }
    Z = solver_.solve(R);
    const double rz_new = (R.array() * Z.array()).sum();
    P = Z + (rz_new / rz) * P;
    rz = rz_new;
  }
  stats_.cg_iterations = it;
  stats_.relative_residual = rel;
  if (!X.allFinite()) throw SolverError("reconstruction produced non-finite positions");
  return X;
}

Eigen::MatrixXd SurfaceReconstructor::reconstruct(const Eigen::VectorXd& s_new,
                                                  ReconstructionTarget target) const {
  if (s_new.size() != V_.rows())
    throw InvalidInput("signal has " + std::to_string(s_new.size()) + " values for " +
                       std::to_string(V_.rows()) + " vertices");
  if (!s_new.allFinite()) throw InvalidInput("signal contains NaN or Inf");
  Eigen::MatrixXd T;
  if (target == ReconstructionTarget::Paper) {
    T = N_.array().colwise() * s_new.array();
  } else {
    T = laplacian_ + (N_.array().colwise() * (s_new - signal_).array()).matrix();
  }
  return solve_targets(T);
}

DisplacementStats displacement_stats(const Eigen::MatrixXd& V0, const Eigen::MatrixXd& V1,
                                     const std::vector<int>& boundary_vertices) {
  DisplacementStats s;
  if (V0.rows() == 0) return s;
  const Eigen::VectorXd d = (V1 - V0).rowwise().norm();
  s.mean = d.mean();
  s.max = d.maxCoeff();
  if (!boundary_vertices.empty()) {
    for (int v : boundary_vertices) {
      s.boundary_mean += d[v];
      s.boundary_max = std::max(s.boundary_max, d[v]);
    }
    s.boundary_mean /= static_cast<double>(boundary_vertices.size());
  }
  return s;
}

}  // namespace meshemd
