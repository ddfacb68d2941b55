#include "meshemd/metrics/noise.h"

#include <random>
#include <sstream>

#include "meshemd/errors.h"
#include "meshemd/operators/vertex_normals.h"

namespace meshemd {

Mesh add_gaussian_noise(const Mesh& mesh, const NoiseOptions& o) {
  // K is in mean edge lengths: beyond 1000 the noise is no longer noise of this surface (and far
  // beyond, coordinates overflow), so it is refused as the option's value, not the mesh's.
  if (!(o.sigma >= 0 && o.sigma <= 1e3)) {
    std::ostringstream text;
    text << o.sigma;
    throw InvalidArgument("sigma", "must be from 0 to 1000 (mean edge lengths), not " + text.str());
  }
  validate_mesh(mesh);
  const double s = o.sigma * mean_edge_length(mesh);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Mesh out = mesh;
  if (o.along_normal) {
    const Eigen::MatrixXd N = vertex_normals(mesh);
    for (Eigen::Index i = 0; i < out.V.rows(); ++i) out.V.row(i) += s * g(rng) * N.row(i);
  } else {
    for (Eigen::Index i = 0; i < out.V.rows(); ++i)
      for (int k = 0; k < 3; ++k) out.V(i, k) += s * g(rng);
  }
  return out;
}

}  // namespace meshemd
