#include "meshemd/operators/vertex_normals.h"

#include <cmath>

#include "util/parallel.h"

namespace meshemd {

Eigen::MatrixXd vertex_normals(const Mesh& mesh) {
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(mesh.num_vertices(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const Eigen::RowVector3d fn = (b - a).cross(c - a).transpose();
    for (int k = 0; k < 3; ++k) N.row(mesh.F(f, k)) += fn;
  }
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const double len = N.row(i).norm();
    if (len > 0 && std::isfinite(len))
      N.row(i) /= len;
    else
      N.row(i).setZero();
  }
  return N;
}

Eigen::MatrixXd face_normals(const Mesh& mesh) {
  Eigen::MatrixXd N(mesh.num_faces(), 3);
  parallel_chunks(mesh.num_faces(), [&](std::int64_t f0, std::int64_t f1) {
    for (auto f = static_cast<int>(f0); f < static_cast<int>(f1); ++f) {
      const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
      Eigen::Vector3d n = (b - a).cross(c - a);
      const double len = n.norm();
      N.row(f) = (len > 0) ? Eigen::RowVector3d((n / len).transpose()) : Eigen::RowVector3d::Zero();
    }
  });
  return N;
}

}  // namespace meshemd
