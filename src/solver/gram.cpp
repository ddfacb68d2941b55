#include "meshemd/solver/gram.h"

#include <algorithm>
#include <vector>

#include "meshemd/core/errors.h"
#include "meshemd/util/parallel.h"

namespace meshemd {

Eigen::SparseMatrix<double> gram(const Eigen::SparseMatrix<double>& L, const Eigen::VectorXd* w, int threads) {
  if (w && w->size() != L.rows()) throw InvalidInput("gram: one weight per row of L is needed");
  Eigen::SparseMatrix<double> Lc = L;  // compressed copies: column access to L and to its rows
  Lc.makeCompressed();
  Eigen::SparseMatrix<double> Lt = Lc.transpose();
  Lt.makeCompressed();
  const int n = static_cast<int>(Lc.cols());
  const int* lp = Lc.outerIndexPtr();
  const int* li = Lc.innerIndexPtr();
  const double* lx = Lc.valuePtr();
  const int* tp = Lt.outerIndexPtr();
  const int* ti = Lt.innerIndexPtr();
  const double* tx = Lt.valuePtr();
  constexpr std::int64_t min_chunk = 4096;
  // Pass 1: the number of entries of each column (marker per chunk, stamped with the column).
  std::vector<int> outer(static_cast<size_t>(n) + 1, 0);
  parallel_chunks(
      n,
      [&](std::int64_t j0, std::int64_t j1) {
        std::vector<int> mark(static_cast<size_t>(n), -1);
        for (auto j = static_cast<int>(j0); j < static_cast<int>(j1); ++j) {
          int count = 0;
          for (int p = lp[j]; p < lp[j + 1]; ++p) {
            const int k = li[p];
            for (int q = tp[k]; q < tp[k + 1]; ++q)
              if (int& s = mark[static_cast<size_t>(ti[q])]; s != j) {
                s = j;
                ++count;
              }
          }
          outer[static_cast<size_t>(j) + 1] = count;
        }
      },
      threads, min_chunk);
  for (int j = 0; j < n; ++j) outer[static_cast<size_t>(j) + 1] += outer[static_cast<size_t>(j)];
  Eigen::SparseMatrix<double> A(n, n);
  A.resizeNonZeros(outer.back());
  std::copy(outer.begin(), outer.end(), A.outerIndexPtr());
  int* ai = A.innerIndexPtr();
  double* ax = A.valuePtr();
  // Pass 2: accumulate each column densely, then write it with sorted row indices.
  parallel_chunks(
      n,
      [&](std::int64_t j0, std::int64_t j1) {
        std::vector<double> acc(static_cast<size_t>(n), 0.0);
        std::vector<int> mark(static_cast<size_t>(n), -1);
        for (auto j = static_cast<int>(j0); j < static_cast<int>(j1); ++j) {
          int* rows = ai + outer[static_cast<size_t>(j)];
          int count = 0;
          for (int p = lp[j]; p < lp[j + 1]; ++p) {
            const int k = li[p];
            const double ljk = lx[p], wk = w ? (*w)[k] : 1.0;
            for (int q = tp[k]; q < tp[k + 1]; ++q) {
              const int i = ti[q];
              if (int& s = mark[static_cast<size_t>(i)]; s != j) {
                s = j;
                rows[count++] = i;
              }
              // (L_kj L_ki) w_k, summed over k in increasing order: A_ij and A_ji are the
              // same sum of the same products, so A is exactly symmetric.
              acc[static_cast<size_t>(i)] += (ljk * tx[q]) * wk;
            }
          }
          std::sort(rows, rows + count);
          double* vals = ax + outer[static_cast<size_t>(j)];
          for (int e = 0; e < count; ++e) {
            vals[e] = acc[static_cast<size_t>(rows[e])];
            acc[static_cast<size_t>(rows[e])] = 0.0;
          }
        }
      },
      threads, min_chunk);
  return A;
}

}  // namespace meshemd
