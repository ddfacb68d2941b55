#include "meshemd/operators/cotan_laplacian.h"

#include <algorithm>
#include <vector>

namespace meshemd {
namespace {

// Cotangents of the three angles of face f (angle at corner k), or false if degenerate.
bool face_cotangents(const Mesh& mesh, int f, const CotanOptions& o, double cot[3]) {
  const Eigen::Vector3d p[3] = {mesh.V.row(mesh.F(f, 0)), mesh.V.row(mesh.F(f, 1)),
                                mesh.V.row(mesh.F(f, 2))};
  const double longest = std::max({(p[1] - p[0]).squaredNorm(), (p[2] - p[1]).squaredNorm(),
                                   (p[0] - p[2]).squaredNorm()});
  const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
  if (!(twice_area > o.degenerate_area * longest)) return false;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
    cot[k] = std::clamp(a.dot(b) / twice_area, -o.max_cot, o.max_cot);
  }
  return true;
}

}  // namespace

Eigen::SparseMatrix<double> cotan_laplacian(const Mesh& mesh, const CotanOptions& options) {
  const int n = mesh.num_vertices();
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<size_t>(mesh.num_faces()) * 12);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    double cot[3];
    if (!face_cotangents(mesh, f, options, cot)) continue;
    for (int k = 0; k < 3; ++k) {
      // The angle at corner k is opposite the edge (k+1, k+2).
      const int i = mesh.F(f, (k + 1) % 3), j = mesh.F(f, (k + 2) % 3);
      const double w = cot[k];
      trip.emplace_back(i, j, w);
      trip.emplace_back(j, i, w);
      trip.emplace_back(i, i, -w);
      trip.emplace_back(j, j, -w);
    }
  }
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(trip.begin(), trip.end());
  L.makeCompressed();
  return L;
}

int count_degenerate_triangles(const Mesh& mesh, const CotanOptions& options) {
  int count = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    double cot[3];
    if (!face_cotangents(mesh, f, options, cot)) ++count;
  }
  return count;
}

}  // namespace meshemd
