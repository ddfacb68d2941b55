#include "meshemd/denoise/normal_filter.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "meshemd/errors.h"
#include "meshemd/operators/vertex_normals.h"
#include "util/parallel.h"
#include "util/spatial_order.h"
#include "util/vector_exp.h"

namespace meshemd {

namespace {

// The faces sharing a vertex with each face and their area x spatial weights. The passes
// gather each face's neighbours' normals: they run over the faces in the Morton order of their
// centroids (position p holds face ord[p]), so that the neighbours sit nearby in memory
// whatever the mesh's own face order. Each face's neighbours keep the order of their indices,
// so the sums, and the result, are those of the mesh's order.
struct FaceNeighbourhood {
  std::vector<int> ord;          // position -> face
  std::vector<int> offsets;      // neighbours of position p: [offsets[p], offsets[p + 1])
  std::vector<int> nbrs;         // positions, not face indices
  std::vector<double> wspatial;  // A_g W_s(|c_f - c_g|)
};

FaceNeighbourhood face_neighbourhood(const Mesh& mesh, const MeshTopology& t) {
  const int nf = mesh.num_faces();
  Eigen::MatrixXd C(nf, 3);
  Eigen::VectorXd A(nf);
  parallel_chunks(nf, [&](std::int64_t f0, std::int64_t f1) {
    for (auto f = static_cast<int>(f0); f < static_cast<int>(f1); ++f) {
      const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
      C.row(f) = ((a + b + c) / 3).transpose();
      A[f] = 0.5 * (b - a).cross(c - a).norm();
    }
  });
  const double h = mean_edge_length(mesh, t);
  FaceNeighbourhood nh;
  nh.ord = morton_order(C);
  const std::vector<int>& ord = nh.ord;
  std::vector<int> pos(static_cast<size_t>(nf));
  for (int p = 0; p < nf; ++p) pos[static_cast<size_t>(ord[static_cast<size_t>(p)])] = p;
  // Built on both cores in one pass, each face's list in a slot as long as its three
  // vertices' face counts, then packed.
  std::vector<int> slot(static_cast<size_t>(nf) + 1, 0);
  for (int p = 0; p < nf; ++p) {
    const int f = ord[static_cast<size_t>(p)];
    int m = 0;
    for (int k = 0; k < 3; ++k) m += static_cast<int>(t.faces_of(mesh.F(f, k)).size());
    slot[static_cast<size_t>(p) + 1] = slot[static_cast<size_t>(p)] + m;
  }
  std::vector<int> lists(static_cast<size_t>(slot.back()));
  std::vector<int>& offsets = nh.offsets;
  offsets.assign(static_cast<size_t>(nf) + 1, 0);
  parallel_chunks(nf, [&](std::int64_t p0, std::int64_t p1) {
    for (auto p = static_cast<int>(p0); p < static_cast<int>(p1); ++p) {
      const int f = ord[static_cast<size_t>(p)];
      int* nb = lists.data() + slot[static_cast<size_t>(p)];
      int m = 0;
      for (int k = 0; k < 3; ++k)
        for (int g : t.faces_of(mesh.F(f, k))) nb[m++] = g;
      std::sort(nb, nb + m);
      offsets[static_cast<size_t>(p) + 1] = static_cast<int>(std::unique(nb, nb + m) - nb);
    }
  });
  for (int p = 0; p < nf; ++p) offsets[static_cast<size_t>(p) + 1] += offsets[static_cast<size_t>(p)];
  const auto nnz = static_cast<size_t>(offsets[static_cast<size_t>(nf)]);
  nh.nbrs.resize(nnz);
  nh.wspatial.resize(nnz);
  parallel_chunks(nf, [&](std::int64_t p0, std::int64_t p1) {
    for (auto p = static_cast<int>(p0); p < static_cast<int>(p1); ++p) {
      const int f = ord[static_cast<size_t>(p)];
      const int* nb = lists.data() + slot[static_cast<size_t>(p)];
      const auto q0 = static_cast<size_t>(offsets[static_cast<size_t>(p)]);
      const auto m = static_cast<size_t>(offsets[static_cast<size_t>(p) + 1]) - q0;
      for (size_t k = 0; k < m; ++k) {
        nh.nbrs[q0 + k] = pos[static_cast<size_t>(nb[k])];
        nh.wspatial[q0 + k] = -(C.row(f) - C.row(nb[k])).squaredNorm() / (2 * h * h);
      }
      exp_in_place(nh.wspatial.data() + q0, m);
      for (size_t k = 0; k < m; ++k) nh.wspatial[q0 + k] *= A[nb[k]];
    }
  });
  return nh;
}

// Normals as columns in the neighbourhood's order (one face's three values contiguous).
Eigen::Matrix3Xd to_positions(const FaceNeighbourhood& nh, const Eigen::MatrixXd& N) {
  Eigen::Matrix3Xd P(3, N.rows());
  for (Eigen::Index p = 0; p < N.rows(); ++p) P.col(p) = N.row(nh.ord[static_cast<size_t>(p)]).transpose();
  return P;
}

Eigen::MatrixXd from_positions(const FaceNeighbourhood& nh, const Eigen::Matrix3Xd& P) {
  Eigen::MatrixXd N(P.cols(), 3);
  for (Eigen::Index p = 0; p < P.cols(); ++p) N.row(nh.ord[static_cast<size_t>(p)]) = P.col(p).transpose();
  return N;
}

// out = normalize(sum_k w[k] v[k] in_{g[k]}), or in_p where the sum vanishes (v: optional second
// weights, multiplied in the same loop).
inline void weighted_normal(const double* Pd, std::ptrdiff_t p, const int* g, const double* w, const double* v,
                            size_t m, double* out) {
  double sx = 0, sy = 0, sz = 0;
  for (size_t k = 0; k < m; ++k) {
    const double* ng = Pd + 3 * static_cast<std::ptrdiff_t>(g[k]);
    const double wk = v ? w[k] * v[k] : w[k];
    sx += wk * ng[0];
    sy += wk * ng[1];
    sz += wk * ng[2];
  }
  const double len = std::sqrt(sx * sx + sy * sy + sz * sz);
  const double* np = Pd + 3 * p;
  if (len > 0) {
    out[0] = sx / len;
    out[1] = sy / len;
    out[2] = sz / len;
  } else {
    out[0] = np[0];
    out[1] = np[1];
    out[2] = np[2];
  }
}

// exp(-|a_p - a_g|^2 / (2 sigma^2)) for the neighbours g of p, into range[0..m).
inline void range_weights(const double* Pd, std::ptrdiff_t p, const int* g, size_t m, double neg_inv_two_s2,
                          double* range) {
  const double* np = Pd + 3 * p;
  for (size_t k = 0; k < m; ++k) {
    const double* ng = Pd + 3 * static_cast<std::ptrdiff_t>(g[k]);
    const double dx = np[0] - ng[0], dy = np[1] - ng[1], dz = np[2] - ng[2];
    range[k] = (dx * dx + dy * dy + dz * dz) * neg_inv_two_s2;
  }
  exp_in_place(range, m);
}

}  // namespace

Eigen::MatrixXd filtered_face_normals(const Mesh& mesh, const MeshTopology& t, int iterations, double sigma) {
  const Eigen::MatrixXd N = face_normals(mesh);
  if (iterations <= 0) return N;
  const FaceNeighbourhood nh = face_neighbourhood(mesh, t);
  const int nf = mesh.num_faces();
  // (Evaluating the symmetric range weight once per pair of faces was tried: no faster. Over
  // half of a pass was the scalar exp; the weights of one face go through exp_in_place
  // together.)
  Eigen::Matrix3Xd P = to_positions(nh, N), Q(3, nf);
  const double neg_inv_two_s2 = -1.0 / (2 * sigma * sigma);
  for (int it = 0; it < iterations; ++it) {
    // Faces are independent within a pass: split them between the cores.
    const double* Pd = P.data();
    double* Qd = Q.data();
    parallel_chunks(nf, [Pd, Qd, &nh, neg_inv_two_s2](std::int64_t p0, std::int64_t p1) {
      std::vector<double> w;
      for (auto p = static_cast<std::ptrdiff_t>(p0); p < static_cast<std::ptrdiff_t>(p1); ++p) {
        const int q0 = nh.offsets[static_cast<size_t>(p)];
        const auto m = static_cast<size_t>(nh.offsets[static_cast<size_t>(p) + 1] - q0);
        const int* g = nh.nbrs.data() + q0;
        w.resize(m);
        range_weights(Pd, p, g, m, neg_inv_two_s2, w.data());
        weighted_normal(Pd, p, g, w.data(), nh.wspatial.data() + q0, m, Qd + 3 * p);
      }
    });
    P.swap(Q);
  }
  return from_positions(nh, P);
}

Eigen::MatrixXd guided_face_normals(const Mesh& mesh, const MeshTopology& t, const Eigen::MatrixXd& normals,
                                    const Eigen::MatrixXd& guide, int iterations, double sigma) {
  const int nf = mesh.num_faces();
  if (normals.rows() != nf || normals.cols() != 3 || guide.rows() != nf || guide.cols() != 3)
    throw InvalidInput("guided_face_normals: normals and guide need one row per face");
  if (iterations <= 0) return normals;
  FaceNeighbourhood nh = face_neighbourhood(mesh, t);
  // The guide is fixed: its range weights are folded into the spatial ones once.
  const Eigen::Matrix3Xd G = to_positions(nh, guide);
  const double neg_inv_two_s2 = -1.0 / (2 * sigma * sigma);
  parallel_chunks(nf, [&G, &nh, neg_inv_two_s2](std::int64_t p0, std::int64_t p1) {
    std::vector<double> w;
    for (auto p = static_cast<std::ptrdiff_t>(p0); p < static_cast<std::ptrdiff_t>(p1); ++p) {
      const int q0 = nh.offsets[static_cast<size_t>(p)];
      const auto m = static_cast<size_t>(nh.offsets[static_cast<size_t>(p) + 1] - q0);
      w.resize(m);
      range_weights(G.data(), p, nh.nbrs.data() + q0, m, neg_inv_two_s2, w.data());
      for (size_t k = 0; k < m; ++k) nh.wspatial[static_cast<size_t>(q0) + k] *= w[k];
    }
  });
  Eigen::Matrix3Xd P = to_positions(nh, normals), Q(3, nf);
  for (int it = 0; it < iterations; ++it) {
    const double* Pd = P.data();
    double* Qd = Q.data();
    parallel_chunks(nf, [Pd, Qd, &nh](std::int64_t p0, std::int64_t p1) {
      for (auto p = static_cast<std::ptrdiff_t>(p0); p < static_cast<std::ptrdiff_t>(p1); ++p) {
        const int q0 = nh.offsets[static_cast<size_t>(p)];
        const auto m = static_cast<size_t>(nh.offsets[static_cast<size_t>(p) + 1] - q0);
        weighted_normal(Pd, p, nh.nbrs.data() + q0, nh.wspatial.data() + q0, nullptr, m, Qd + 3 * p);
      }
    });
    P.swap(Q);
  }
  return from_positions(nh, P);
}

double median_normal_difference(const Mesh& mesh, const MeshTopology& t) {
  const Eigen::MatrixXd N = face_normals(mesh);
  std::vector<double> d;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      for (int g : t.faces_of(mesh.F(f, k)))
        // A pair sharing an edge is met twice (once per shared vertex), so edge neighbours
        // count double: the closest pairs weigh most.
        if (g > f) d.push_back((N.row(f) - N.row(g)).norm());
  if (d.empty()) return 0.0;
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

}  // namespace meshemd
