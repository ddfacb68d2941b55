// Example 1: the mean-curvature signal of an icosphere, compared with -4 A / r, and a round
// trip through the reconstruction.
#include <cstdio>

#include "meshemd/meshemd.h"

int main() {
  using namespace meshemd;
  const double r = 2.0;
  const Mesh sphere = icosphere(4, r);
  const SurfaceOperators ops = build_surface_operators(sphere);
  const Eigen::VectorXd s = mean_curvature_signal(ops, sphere.V);
  const Eigen::VectorXd expected = -4.0 * ops.areas / r;
  std::printf("icosphere: %d vertices, mean s = %.6g, mean -4A/r = %.6g\n", sphere.num_vertices(), s.mean(),
              expected.mean());
  const SurfaceReconstructor rec(sphere, ops);
  const Eigen::MatrixXd V = rec.reconstruct(s, ReconstructionTarget::Delta);
  std::printf("reconstruction from s: max displacement %.3g\n", (V - sphere.V).rowwise().norm().maxCoeff());
  return 0;
}
