#include "meshemd/operators/voronoi_areas.h"

#include <algorithm>

namespace meshemd {

Eigen::VectorXd voronoi_areas(const Mesh& mesh, const CotanOptions& options) {
  Eigen::VectorXd A = Eigen::VectorXd::Zero(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d p[3] = {mesh.V.row(mesh.F(f, 0)), mesh.V.row(mesh.F(f, 1)), mesh.V.row(mesh.F(f, 2))};
    const double longest =
        std::max({(p[1] - p[0]).squaredNorm(), (p[2] - p[1]).squaredNorm(), (p[0] - p[2]).squaredNorm()});
    const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(twice_area > options.degenerate_area * longest)) continue;
    const double area = 0.5 * twice_area;
    double dots[3];
    for (int k = 0; k < 3; ++k) dots[k] = (p[(k + 1) % 3] - p[k]).dot(p[(k + 2) % 3] - p[k]);
    const int obtuse = dots[0] < 0 ? 0 : dots[1] < 0 ? 1 : dots[2] < 0 ? 2 : -1;
    for (int k = 0; k < 3; ++k) {
      double a;
      if (obtuse < 0) {
        // Voronoi region of corner k: edges k->k+1 and k->k+2 with the cot of the opposite
        // corners: (|k,k+1|^2 cot(k+2) + |k,k+2|^2 cot(k+1)) / 8.
        const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        const double cot1 = dots[k1] / twice_area, cot2 = dots[k2] / twice_area;
        a = ((p[k1] - p[k]).squaredNorm() * cot2 + (p[k2] - p[k]).squaredNorm() * cot1) / 8.0;
      } else {
        a = (k == obtuse) ? area / 2 : area / 4;
      }
      A[mesh.F(f, k)] += a;
    }
  }
  return A;
}

}  // namespace meshemd
