#include "linalg/gram.h"

#include <algorithm>
#include <vector>

#include "meshemd/errors.h"
#include "util/parallel.h"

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

GramProduct::GramProduct(const RowMajorMatrix& L, int threads)
    : rows_(static_cast<int>(L.rows())), cols_(static_cast<int>(L.cols())), threads_(threads) {
  if (!L.isCompressed()) throw InvalidInput("GramProduct: L must be compressed");
  l_outer_.assign(L.outerIndexPtr(), L.outerIndexPtr() + rows_ + 1);
  l_inner_.assign(L.innerIndexPtr(), L.innerIndexPtr() + L.nonZeros());
  // L by columns, rows ascending within a column (a stable transpose), as gram() reads it.
  c_outer_.assign(static_cast<size_t>(cols_) + 1, 0);
  for (int j : l_inner_) ++c_outer_[static_cast<size_t>(j) + 1];
  for (int j = 0; j < cols_; ++j) c_outer_[static_cast<size_t>(j) + 1] += c_outer_[static_cast<size_t>(j)];
  c_row_.resize(l_inner_.size());
  c_src_.resize(l_inner_.size());
  std::vector<int> next(c_outer_.begin(), c_outer_.end() - 1);
  for (int k = 0; k < rows_; ++k)
    for (int q = l_outer_[static_cast<size_t>(k)]; q < l_outer_[static_cast<size_t>(k) + 1]; ++q) {
      const int p = next[static_cast<size_t>(l_inner_[static_cast<size_t>(q)])]++;
      c_row_[static_cast<size_t>(p)] = k;
      c_src_[static_cast<size_t>(p)] = q;
    }
  // The product's pattern (structural, as gram()'s): column j holds the columns of the rows of
  // L that column j meets. Counted, then written and sorted, on the machine's cores.
  a_outer_.assign(static_cast<size_t>(cols_) + 1, 0);
  auto column = [this](int j, std::vector<int>& mark, int* rows) {
    int count = 0;
    for (int p = c_outer_[static_cast<size_t>(j)]; p < c_outer_[static_cast<size_t>(j) + 1]; ++p) {
      const int k = c_row_[static_cast<size_t>(p)];
      for (int q = l_outer_[static_cast<size_t>(k)]; q < l_outer_[static_cast<size_t>(k) + 1]; ++q)
        if (int& s = mark[static_cast<size_t>(l_inner_[static_cast<size_t>(q)])]; s != j) {
          s = j;
          if (rows) rows[count] = l_inner_[static_cast<size_t>(q)];
          ++count;
        }
    }
    return count;
  };
  parallel_chunks(
      cols_,
      [&](std::int64_t j0, std::int64_t j1) {
        std::vector<int> mark(static_cast<size_t>(cols_), -1);
        for (auto j = static_cast<int>(j0); j < static_cast<int>(j1); ++j)
          a_outer_[static_cast<size_t>(j) + 1] = column(j, mark, nullptr);
      },
      threads_, 4096);
  for (int j = 0; j < cols_; ++j) a_outer_[static_cast<size_t>(j) + 1] += a_outer_[static_cast<size_t>(j)];
  a_inner_.resize(static_cast<size_t>(a_outer_.back()));
  parallel_chunks(
      cols_,
      [&](std::int64_t j0, std::int64_t j1) {
        std::vector<int> mark(static_cast<size_t>(cols_), -1);
        for (auto j = static_cast<int>(j0); j < static_cast<int>(j1); ++j) {
          int* rows = a_inner_.data() + a_outer_[static_cast<size_t>(j)];
          std::sort(rows, rows + column(j, mark, rows));
        }
      },
      threads_, 4096);
}

bool GramProduct::matches(const RowMajorMatrix& L) const {
  return L.isCompressed() && L.rows() == rows_ && L.cols() == cols_ &&
         L.nonZeros() == static_cast<Eigen::Index>(l_inner_.size()) &&
         std::equal(l_outer_.begin(), l_outer_.end(), L.outerIndexPtr()) &&
         std::equal(l_inner_.begin(), l_inner_.end(), L.innerIndexPtr());
}

Eigen::SparseMatrix<double> GramProduct::operator()(const RowMajorMatrix& L, const Eigen::VectorXd* w) const {
  if (!matches(L)) throw InvalidInput("GramProduct: L does not have the analysed pattern");
  if (w && w->size() != rows_) throw InvalidInput("gram: one weight per row of L is needed");
  Eigen::SparseMatrix<double> A(cols_, cols_);
  A.resizeNonZeros(static_cast<Eigen::Index>(a_inner_.size()));
  std::copy(a_outer_.begin(), a_outer_.end(), A.outerIndexPtr());
  std::copy(a_inner_.begin(), a_inner_.end(), A.innerIndexPtr());
  const double* lx = L.valuePtr();
  double* ax = A.valuePtr();
  parallel_chunks(
      cols_,
      [&](std::int64_t j0, std::int64_t j1) {
        std::vector<double> acc(static_cast<size_t>(cols_), 0.0);
        for (auto j = static_cast<int>(j0); j < static_cast<int>(j1); ++j) {
          // The sums of gram(): rows k of column j ascending, each row's entries in order.
          for (int p = c_outer_[static_cast<size_t>(j)]; p < c_outer_[static_cast<size_t>(j) + 1]; ++p) {
            const int k = c_row_[static_cast<size_t>(p)];
            const double ljk = lx[c_src_[static_cast<size_t>(p)]], wk = w ? (*w)[k] : 1.0;
            for (int q = l_outer_[static_cast<size_t>(k)]; q < l_outer_[static_cast<size_t>(k) + 1]; ++q)
              acc[static_cast<size_t>(l_inner_[static_cast<size_t>(q)])] += (ljk * lx[q]) * wk;
          }
          for (int e = a_outer_[static_cast<size_t>(j)]; e < a_outer_[static_cast<size_t>(j) + 1]; ++e) {
            const auto i = static_cast<size_t>(a_inner_[static_cast<size_t>(e)]);
            ax[e] = acc[i];
            acc[i] = 0.0;
          }
        }
      },
      threads_, 4096);
  return A;
}

}  // namespace meshemd
