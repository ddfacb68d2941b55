#include "meshemd/operators/cotan_laplacian.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "util/parallel.h"

namespace meshemd {
namespace {

// Cotangents of the three angles of face f (angle at corner k), or false if degenerate.
bool face_cotangents(const Mesh& mesh, int f, const CotanOptions& o, double cot[3]) {
  const Eigen::Vector3d p[3] = {mesh.V.row(mesh.F(f, 0)), mesh.V.row(mesh.F(f, 1)), mesh.V.row(mesh.F(f, 2))};
  const double longest =
      std::max({(p[1] - p[0]).squaredNorm(), (p[2] - p[1]).squaredNorm(), (p[0] - p[2]).squaredNorm()});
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

Eigen::SparseMatrix<double> cotan_laplacian(const Mesh& mesh, const MeshTopology& t, const CotanOptions& options) {
  const int n = mesh.num_vertices(), nf = mesh.num_faces();
  // The three cotangents of every face (NaN marks a skipped, degenerate face).
  std::vector<double> cot(static_cast<size_t>(nf) * 3);
  parallel_chunks(nf, [&](std::int64_t f0, std::int64_t f1) {
    for (auto f = static_cast<int>(f0); f < static_cast<int>(f1); ++f)
      if (double* c = cot.data() + 3 * static_cast<size_t>(f); !face_cotangents(mesh, f, options, c))
        c[0] = std::numeric_limits<double>::quiet_NaN();
  });
  // Column i: rows {i} and its 1-ring ascending, slots at vv_offsets[i] + i; the sums in face
  // order (vf lists faces ascending) and corner order, as setFromTriplets adds the triplets.
  // Only entries some face touched are kept, so the pattern is the triplet version's.
  const auto slots = t.vv.size() + static_cast<size_t>(n);
  std::vector<int> rows(slots);
  std::vector<double> vals(slots);
  std::vector<char> touched(slots, 0);
  std::vector<int> count(static_cast<size_t>(n) + 1, 0);
  parallel_chunks(n, [&](std::int64_t i0, std::int64_t i1) {
    for (auto i = static_cast<int>(i0); i < static_cast<int>(i1); ++i) {
      const auto nb = t.neighbors(i);
      const size_t base = static_cast<size_t>(t.vv_offsets[static_cast<size_t>(i)]) + static_cast<size_t>(i);
      const size_t m = nb.size() + 1;
      int* r = rows.data() + base;
      const auto split = static_cast<size_t>(std::lower_bound(nb.begin(), nb.end(), i) - nb.begin());
      std::copy(nb.begin(), nb.begin() + static_cast<std::ptrdiff_t>(split), r);
      r[split] = i;
      std::copy(nb.begin() + static_cast<std::ptrdiff_t>(split), nb.end(), r + split + 1);
      double* v = vals.data() + base;
      char* used = touched.data() + base;
      std::fill(v, v + m, 0.0);
      auto add = [&](int row, double w) {
        const size_t k = static_cast<size_t>(std::lower_bound(r, r + m, row) - r);
        v[k] = used[k] ? v[k] + w : w;
        used[k] = 1;
      };
      for (int f : t.faces_of(i)) {
        const double* c = cot.data() + 3 * static_cast<size_t>(f);
        if (std::isnan(c[0])) continue;
        for (int k = 0; k < 3; ++k) {
          const int a = mesh.F(f, (k + 1) % 3), b = mesh.F(f, (k + 2) % 3);
          // Triplets of corner k: (a,b,w) (b,a,w) (a,a,-w) (b,b,-w); those in column i.
          if (a == i) {
            add(b, c[k]);
            add(i, -c[k]);
          } else if (b == i) {
            add(a, c[k]);
            add(i, -c[k]);
          }
        }
      }
      int used_count = 0;
      for (size_t k = 0; k < m; ++k) used_count += used[k];
      count[static_cast<size_t>(i) + 1] = used_count;
    }
  });
  for (int i = 0; i < n; ++i) count[static_cast<size_t>(i) + 1] += count[static_cast<size_t>(i)];
  Eigen::SparseMatrix<double> L(n, n);
  L.resizeNonZeros(count.back());
  std::copy(count.begin(), count.end(), L.outerIndexPtr());
  parallel_chunks(n, [&](std::int64_t i0, std::int64_t i1) {
    for (auto i = static_cast<int>(i0); i < static_cast<int>(i1); ++i) {
      const size_t base = static_cast<size_t>(t.vv_offsets[static_cast<size_t>(i)]) + static_cast<size_t>(i);
      const size_t m = t.neighbors(i).size() + 1;
      int q = count[static_cast<size_t>(i)];
      for (size_t k = base; k < base + m; ++k)
        if (touched[k]) {
          L.innerIndexPtr()[q] = rows[k];
          L.valuePtr()[q++] = vals[k];
        }
    }
  });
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
