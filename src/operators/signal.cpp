#include "meshemd/operators/signal.h"

namespace meshemd {

Eigen::VectorXd mean_curvature_signal(const SurfaceOperators& ops, const Eigen::MatrixXd& V,
                                      const SignalOptions& options) {
  const Eigen::MatrixXd D = laplacian_vectors(ops, V, options.boundary_rows);
  return (D.array() * ops.normals.array()).rowwise().sum();
}

}  // namespace meshemd
