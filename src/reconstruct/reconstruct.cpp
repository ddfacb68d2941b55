#include "meshemd/reconstruct/reconstruct.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "decompose/context.h"
#include "linalg/constrained_quadratic_solver.h"
#include "linalg/gram.h"
#include "linalg/ordering.h"
#include "linalg/sparse_cholesky.h"
#include "meshemd/errors.h"
#include "meshemd/operators/signal.h"
#include "util/execution.h"
#include "util/parallel.h"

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
  // Up to 1e12: the system's diagonal holds μ² and ν², and beyond that the positions swamp
  // the Laplacian rows in double precision (the reconstruction returns the input unchanged).
  if (!(mu > 0) || !(mu <= kMaxPositionWeight)) return "mu must be a number > 0 and <= 1e12";
  if (!(nu > 0) || !(nu <= kMaxPositionWeight)) return "nu must be a number > 0 and <= 1e12";
  if (!(held_weight > 0) || !(held_weight <= kMaxPositionWeight)) return "held_weight must be a number > 0 and <= 1e12";
  if (!(cg_tolerance > 0)) return "cg_tolerance must be positive";
  if (cg_max_iterations < 1) return "cg_max_iterations must be at least 1";
  if (woodbury_after_cg_iterations < 0 || max_woodbury_directions < 0)
    return "woodbury_after_cg_iterations and max_woodbury_directions must be >= 0";
  return {};
}

struct SurfaceReconstructor::Impl {
  Impl(const Mesh& mesh, const SurfaceOperators& ops, const ReconstructionOptions& options,
       const DecompositionContext* context);
  Eigen::MatrixXd reconstruct(const Eigen::VectorXd& s_new, ReconstructionTarget target) const;
  Eigen::MatrixXd solve_targets(const Eigen::MatrixXd& targets) const;
  Eigen::MatrixXd apply_system(const Eigen::MatrixXd& X) const;
  void project(Eigen::MatrixXd& rows) const;
  Eigen::MatrixXd precondition(const Eigen::MatrixXd& R) const;  // A^{-1} (Woodbury) or M^{-1}

  ReconstructionOptions options_;
  Eigen::MatrixXd V_;          // original positions
  Eigen::MatrixXd N_;          // original normals
  Eigen::MatrixXd laplacian_;  // Delta(v_i) of the original mesh (projected rows if enabled)
  Eigen::VectorXd signal_;
  Eigen::SparseMatrix<double> L_, Lt_;
  Eigen::VectorXd D_;                        // mu^2 / nu^2 per vertex
  std::vector<int> boundary_;                // boundary vertices whose rows are projected
  std::vector<Eigen::Matrix3d> projectors_;  // P_i of those vertices
  void build_capacitance() const;
  std::vector<int> dir_vertex_;                      // Woodbury: vertex of each removed direction
  Eigen::MatrixXd dir_;                              // ... and the direction (rows)
  mutable Eigen::LLT<Eigen::MatrixXd> capacitance_;  // C = I - U^T M^{-1} U, built lazily
  mutable bool woodbury_ = false;
  mutable bool capacitance_tried_ = false;
  std::unique_ptr<SparseCholesky> solver_;
  mutable ReconstructionStats stats_;
};

SurfaceReconstructor::Impl::Impl(const Mesh& mesh, const SurfaceOperators& ops, const ReconstructionOptions& options,
                                 const DecompositionContext* context)
    : options_(options), V_(mesh.V), N_(ops.normals), L_(ops.L) {
  if (const std::string why = options.validate(); !why.empty()) throw InvalidInput(why);
  const detail::ExecutionScope execution(options.execution);
  solver_ = std::make_unique<SparseCholesky>(SparseCholesky::ordering_for(options.ordering));
  if (mesh.V.rows() != ops.L.rows()) throw InvalidInput("operators do not belong to this mesh");
  const Eigen::Index n = mesh.V.rows();
  Lt_ = L_.transpose();
  D_ = Eigen::VectorXd::Constant(n, options.mu * options.mu);
  for (int v : ops.boundary_vertices) D_[v] = options.nu * options.nu;
  for (int v : options.held_vertices) {
    if (v < 0 || v >= n) throw InvalidInput("held vertex " + std::to_string(v) + " is out of range");
    D_[v] = options.held_weight * options.held_weight;
  }
  if (options.boundary_rows != BoundaryRows::Plain) {
    boundary_ = ops.boundary_vertices;
    projectors_ = boundary_projectors(ops, options.boundary_rows);
  }
  laplacian_ = laplacian_vectors(ops, V_, options.boundary_rows);
  SignalOptions so;
  so.boundary_rows = options.boundary_rows;
  signal_ = mean_curvature_signal(ops, V_, so);

  // M = L^T L + D: D added to the stored diagonal in place (L has every diagonal entry, so
  // its Gram matrix does; the same matrix as the sparse sum, 60 ms less at 416k vertices), or
  // as a sparse diagonal where an entry is missing, so that isolated vertices (no entry in
  // L^T L) are pinned too.
  Eigen::SparseMatrix<double> M = gram(L_);
  if (has_full_diagonal(M)) {
    const int* outer = M.outerIndexPtr();
    const int* inner = M.innerIndexPtr();
    double* value = M.valuePtr();
    parallel_chunks(n, [&](std::int64_t c0, std::int64_t c1) {
      for (auto c = static_cast<int>(c0); c < static_cast<int>(c1); ++c)
        value[std::lower_bound(inner + outer[c], inner + outer[c + 1], c) - inner] += D_[c];
    });
  } else {
    Eigen::SparseMatrix<double> Dm(n, n);
    Dm.setIdentity();
    Dm.diagonal() = D_;
    Eigen::SparseMatrix<double> sum = M + Dm;
    M.swap(sum);
  }
  const SharedAnalysis* shared = context ? detail::ContextAccess::of(*context).analysis.get() : nullptr;
  if (shared && shared->matches(M) && SparseCholesky::can_copy_analysis()) {
    solver_->copy_analysis(shared->solver);
    if (shared->permuted && solver_->accepts_permuted()) {
      // The envelopes' permuted pattern: M straight into the matrix the factorisation reads.
      Eigen::SparseMatrix<double> S;
      shared->permuted->gather(M.valuePtr(), S);
      solver_->factorize_permuted_lower(S);
    } else {
      solver_->factorize(M);
    }
  } else {
    // M has the 2-ring pattern of the mesh: its 1-ring guides a Metis ordering (ordering.h).
    const SeparatorGraph ring{ops.topology.vv_offsets.data(), ops.topology.vv.data(), ops.topology.num_vertices};
    solver_->analyze(M, ops.topology.num_vertices == M.rows() ? &ring : nullptr);
    solver_->factorize(M);
  }

  // Woodbury: the directions removed by the boundary projectors, and C = I - U^T M^{-1} U with
  // (U^T M^{-1} U)_kl = (l_k^T M^{-1} l_l)(e_k . e_l).
  std::vector<Eigen::RowVector3d> dirs;
  for (size_t b = 0; b < boundary_.size(); ++b) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Eigen::Matrix3d::Identity() - projectors_[b]);
    for (int k = 0; k < 3; ++k)
      if (es.eigenvalues()[k] > 0.5) {
        dir_vertex_.push_back(boundary_[b]);
        dirs.push_back(es.eigenvectors().col(k).transpose());
      }
  }
  dir_.resize(static_cast<Eigen::Index>(dirs.size()), 3);
  for (size_t k = 0; k < dirs.size(); ++k) dir_.row(static_cast<Eigen::Index>(k)) = dirs[k];
}

void SurfaceReconstructor::Impl::build_capacitance() const {
  const Eigen::Index n = V_.rows();
  const Eigen::Index m = static_cast<Eigen::Index>(dir_vertex_.size());
  {
    std::vector<Eigen::Triplet<double>> trip;
    for (Eigen::Index k = 0; k < m; ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(Lt_, dir_vertex_[static_cast<size_t>(k)]); it; ++it)
        trip.emplace_back(static_cast<int>(it.row()), static_cast<int>(k), it.value());
    Eigen::SparseMatrix<double> Lam(n, m);  // column k = l_{i_k}, the i_k-th row of L
    Lam.setFromTriplets(trip.begin(), trip.end());
    const Eigen::MatrixXd G = solver_->inverse_gram(Lam);
    const Eigen::MatrixXd C =
        Eigen::MatrixXd::Identity(m, m) - (G.array() * (dir_ * dir_.transpose()).array()).matrix();
    capacitance_.compute(0.5 * (C + C.transpose()));
    woodbury_ = capacitance_.info() == Eigen::Success;
  }
}

SurfaceReconstructor::SurfaceReconstructor(const Mesh& mesh, const SurfaceOperators& ops,
                                           const ReconstructionOptions& options, const DecompositionContext* context)
    : impl_(std::make_unique<Impl>(mesh, ops, options, context)) {}
SurfaceReconstructor::~SurfaceReconstructor() = default;
SurfaceReconstructor::SurfaceReconstructor(SurfaceReconstructor&&) noexcept = default;
SurfaceReconstructor& SurfaceReconstructor::operator=(SurfaceReconstructor&&) noexcept = default;
const Eigen::VectorXd& SurfaceReconstructor::signal() const { return impl_->signal_; }
const ReconstructionOptions& SurfaceReconstructor::options() const { return impl_->options_; }
const ReconstructionStats& SurfaceReconstructor::last_stats() const { return impl_->stats_; }
std::int64_t SurfaceReconstructor::factorizations() const { return impl_->solver_->factorizations(); }
std::int64_t SurfaceReconstructor::analyses() const { return impl_->solver_->analyses(); }
std::int64_t SurfaceReconstructor::solves() const { return impl_->solver_->solves(); }
Eigen::MatrixXd SurfaceReconstructor::reconstruct(const Eigen::VectorXd& s_new, ReconstructionTarget target) const {
  return impl_->reconstruct(s_new, target);
}
Eigen::MatrixXd SurfaceReconstructor::solve_targets(const Eigen::MatrixXd& targets) const {
  return impl_->solve_targets(targets);
}

Eigen::MatrixXd SurfaceReconstructor::Impl::precondition(const Eigen::MatrixXd& R) const {
  Eigen::MatrixXd X0 = solver_->solve_parallel(R);
  if (!woodbury_) return X0;
  const Eigen::MatrixXd LX = L_ * X0;
  const Eigen::Index m = static_cast<Eigen::Index>(dir_vertex_.size());
  Eigen::VectorXd w(m);
  for (Eigen::Index k = 0; k < m; ++k) w[k] = LX.row(dir_vertex_[static_cast<size_t>(k)]).dot(dir_.row(k));
  const Eigen::VectorXd y = capacitance_.solve(w);
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(R.rows(), 3);
  for (Eigen::Index k = 0; k < m; ++k) Y.row(dir_vertex_[static_cast<size_t>(k)]) += y[k] * dir_.row(k);
  return X0 + solver_->solve_parallel(Lt_ * Y);
}

void SurfaceReconstructor::Impl::project(Eigen::MatrixXd& rows) const {
  for (size_t b = 0; b < boundary_.size(); ++b) rows.row(boundary_[b]) = rows.row(boundary_[b]) * projectors_[b];
}

Eigen::MatrixXd SurfaceReconstructor::Impl::apply_system(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd LX = L_ * X;
  project(LX);
  Eigen::MatrixXd Y = Lt_ * LX;
  Y += D_.asDiagonal() * X;
  return Y;
}

Eigen::MatrixXd SurfaceReconstructor::Impl::solve_targets(const Eigen::MatrixXd& targets) const {
  const detail::ExecutionScope execution(options_.execution);
  if (targets.rows() != V_.rows() || targets.cols() != 3) throw InvalidInput("reconstruction targets must be #V by 3");
  if (!targets.allFinite()) throw InvalidInput("reconstruction targets are not finite");
  Eigen::MatrixXd T = targets;
  project(T);
  const Eigen::MatrixXd rhs = Lt_ * T + D_.asDiagonal() * V_;
  // The Woodbury capacitance, once per reconstructor, when CG with M^{-1} alone is slow.
  const int dirs = static_cast<int>(dir_vertex_.size());
  const bool may_build = !capacitance_tried_ && dirs > 0 && dirs <= options_.max_woodbury_directions;
  auto build_once = [this] {
    capacitance_tried_ = true;
    build_capacitance();
  };
  Eigen::MatrixXd X = precondition(rhs);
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
  // The first direct solve has not converged: with no CG steps allowed before it, the
  // capacitance now (and the correction below is then exact).
  if (may_build && options_.woodbury_after_cg_iterations == 0) build_once();
  Eigen::MatrixXd Z = precondition(R);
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
    if (!capacitance_tried_ && may_build && it + 1 >= options_.woodbury_after_cg_iterations) {
      build_once();
      if (woodbury_) {  // restart from X with the exact preconditioner
        Z = precondition(R);
        P = Z;
        rz = (R.array() * Z.array()).sum();
        continue;
      }
    }
    Z = precondition(R);
    const double rz_new = (R.array() * Z.array()).sum();
    P = Z + (rz_new / rz) * P;
    rz = rz_new;
  }
  stats_.cg_iterations = it;
  stats_.relative_residual = rel;
  if (!X.allFinite()) throw SolverError("reconstruction produced non-finite positions");
  return X;
}

Eigen::MatrixXd SurfaceReconstructor::Impl::reconstruct(const Eigen::VectorXd& s_new,
                                                        ReconstructionTarget target) const {
  const detail::ExecutionScope execution(options_.execution);
  if (s_new.size() != V_.rows())
    throw InvalidInput("signal has " + std::to_string(s_new.size()) + " values for " + std::to_string(V_.rows()) +
                       " vertices");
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
