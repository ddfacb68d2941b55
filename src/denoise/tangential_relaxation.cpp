#include "meshemd/denoise/tangential_relaxation.h"

#include <cmath>
#include <string>

#include "meshemd/errors.h"
#include "meshemd/operators/vertex_normals.h"

namespace meshemd {

void relax_tangentially(Mesh& m, const MeshTopology& t, int iterations, double step, const std::vector<char>& fixed,
                        double max_move) {
  const int n = m.num_vertices();
  if (!(step > 0 && step <= 1)) throw InvalidInput("relax_tangentially: step must be in (0, 1]");
  if (!(max_move >= 0) || !std::isfinite(max_move)) throw InvalidInput("relax_tangentially: max_move must be >= 0");
  if (!fixed.empty() && fixed.size() != static_cast<size_t>(n))
    throw InvalidInput("relax_tangentially: one fixed flag per vertex is needed (" + std::to_string(n) + ")");
  if (t.num_vertices != n) throw InvalidInput("relax_tangentially: the topology is of another mesh");
  const Eigen::MatrixXd V0 = max_move > 0 ? m.V : Eigen::MatrixXd();  // for the cap
  for (int it = 0; it < iterations; ++it) {
    const Eigen::MatrixXd N = vertex_normals(m);
    Eigen::MatrixXd V = m.V;
    for (int i = 0; i < n; ++i) {
      const auto ring = t.neighbors(i);
      if (ring.empty() || t.is_boundary[static_cast<size_t>(i)]) continue;
      if (!fixed.empty() && fixed[static_cast<size_t>(i)]) continue;
      const Eigen::RowVector3d normal = N.row(i);
      if (normal.squaredNorm() == 0) continue;
      Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
      for (int j : ring) c += m.V.row(j);
      Eigen::RowVector3d d = c / static_cast<double>(ring.size()) - m.V.row(i);
      d -= normal.dot(d) * normal;
      V.row(i) += step * d;
    }
    m.V = V;
  }
  if (max_move > 0)
    for (int i = 0; i < n; ++i) {
      const Eigen::RowVector3d d = m.V.row(i) - V0.row(i);
      const double l = d.norm();
      if (l > max_move) m.V.row(i) = V0.row(i) + (max_move / l) * d;
    }
}

}  // namespace meshemd
