#include "meshemd/denoise/vertex_update.h"

#include "meshemd/errors.h"

namespace meshemd {

void fit_vertices_to_normals(Mesh& m, const MeshTopology& t, const Eigen::MatrixXd& N, int iterations) {
  if (N.rows() != m.num_faces() || N.cols() != 3)
    throw InvalidInput("fit_vertices_to_normals: one target normal per face is needed");
  const int n = m.num_vertices(), nf = m.num_faces();
  Eigen::MatrixXd C(nf, 3);
  for (int it = 0; it < iterations; ++it) {
    for (int f = 0; f < nf; ++f) C.row(f) = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3;
    Eigen::MatrixXd V = m.V;
    for (int i = 0; i < n; ++i) {
      const auto& faces = t.faces_of(i);
      if (faces.empty()) continue;
      Eigen::RowVector3d d = Eigen::RowVector3d::Zero();
      for (int f : faces) d += N.row(f) * N.row(f).dot(C.row(f) - m.V.row(i));
      V.row(i) += d / static_cast<double>(faces.size());
    }
    m.V = V;
  }
}

}  // namespace meshemd
