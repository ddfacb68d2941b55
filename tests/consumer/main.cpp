#include <meshemd/meshemd.h>

#include <cstdio>

int main() {
  const meshemd::Mesh m = meshemd::icosphere(3, 2.0);
  const meshemd::SurfaceOperators ops = meshemd::build_surface_operators(m);
  const Eigen::VectorXd s = meshemd::mean_curvature_signal(ops, m.V);
  const double expected = -4.0 * ops.areas.sum() / 2.0;  // sum of -4 A_i / r
  const double rel = std::abs(s.sum() - expected) / std::abs(expected);
  std::printf("consumer: sum s = %.6g, expected %.6g, rel %.2g\n", s.sum(), expected, rel);
  return rel < 0.02 ? 0 : 1;
}
