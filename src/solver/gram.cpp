#include "meshemd/solver/gram.h"

#include <algorithm>
#include <vector>

#include "meshemd/core/errors.h"
#include "meshemd/util/parallel.h"

namespace meshemd {

namespace {

using RowMajorMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// L^T diag(w) L from L by columns (Lc) and by rows (Lr), both compressed.
Eigen::SparseMatrix<double> gram_core(const Eigen::SparseMatrix<double>& Lc, const RowMajorMatrix& Lr,
                                      const Eigen::VectorXd* w, int threads) {
  if (w && w->size() != Lc.rows()) throw InvalidInput("gram: one weight per row of L is needed");
  const int n = static_cast<int>(Lc.cols());
  const int* lp = Lc.outerIndexPtr();
  const int* li = Lc.innerIndexPtr();
  const double* lx = Lc.valuePtr();
  const int* tp = Lr.outerIndexPtr();  // row k of L: entries tp[k] .. tp[k+1] - 1
  const int* ti = Lr.innerIndexPtr();
  const double* tx = Lr.valuePtr();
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

}  // namespace

Eigen::SparseMatrix<double> gram(const Eigen::SparseMatrix<double>& L, const Eigen::VectorXd* w, int threads) {
  if (!L.isCompressed()) {
    Eigen::SparseMatrix<double> Lc = L;
    Lc.makeCompressed();
    return gram(Lc, w, threads);
  }
  const RowMajorMatrix Lr = L;  // storage order change: compressed rows
  return gram_core(L, Lr, w, threads);
}

Eigen::SparseMatrix<double> gram(const Eigen::SparseMatrix<double, Eigen::RowMajor>& L, const Eigen::VectorXd* w,
                                 int threads) {
  if (!L.isCompressed()) {
    RowMajorMatrix Lr = L;
    Lr.makeCompressed();
    return gram(Lr, w, threads);
  }
  const Eigen::SparseMatrix<double> Lc = L;  // storage order change: compressed columns
  return gram_core(Lc, L, w, threads);
}

}  // namespace meshemd
