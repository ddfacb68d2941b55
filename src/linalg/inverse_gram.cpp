#if defined(MESHEMD_WITH_CHOLMOD) && defined(MESHEMD_WITH_BLAS)
#include "linalg/inverse_gram.h"

#include <algorithm>
#include <atomic>
#include <map>
#include <numeric>
#include <thread>
#include <vector>

#include "linalg/blas.h"
#include "linalg/blas_threads.h"
#include "linalg/supernodal_solve.h"
#include "util/execution.h"
#include "util/parallel.h"

namespace meshemd::detail {

namespace {

// One block of columns solved on the union of their reaches: supernode supers[i] (ascending)
// has its rows at Y's rows [offset[i], offset[i] + its column count).
struct Block {
  int first = 0;  // columns [first, first + width) of the sorted order
  int width = 0;
  int rows = 0;
  std::vector<int> supers, offset;
  std::vector<double> Y;  // rows x width, column-major
};

}  // namespace

bool supernodal_inverse_gram(const cholmod_factor* F, const Eigen::SparseMatrix<double>& B, Eigen::MatrixXd& G,
                             int block) {
  if (!F || !F->is_super || !F->is_ll || F->xtype != CHOLMOD_REAL || F->itype != CHOLMOD_INT || block < 1) return false;
  const auto n = static_cast<int>(F->n);
  const auto m = static_cast<int>(B.cols());
  if (B.rows() != n) return false;
  const Supernodes S(F);
  const auto ns = static_cast<int>(F->nsuper);

  // The supernodal elimination tree (parents above their children: CHOLMOD's postorder).
  std::vector<int> owner(static_cast<size_t>(n)), parent(static_cast<size_t>(ns), -1);
  for (int k = 0; k < ns; ++k)
    for (int c = S.super[k]; c < S.super[k + 1]; ++c) owner[static_cast<size_t>(c)] = k;
  for (int k = 0; k < ns; ++k)
    if (S.nrows(k) > S.ncols(k)) {
      const int p = owner[static_cast<size_t>(S.s[S.pi[k] + S.ncols(k)])];
      if (p <= k) return false;
      parent[static_cast<size_t>(k)] = p;
    }
  std::vector<int> iperm(static_cast<size_t>(n));
  const int* perm = static_cast<const int*>(F->Perm);
  for (int k = 0; k < n; ++k) iperm[static_cast<size_t>(perm ? perm[k] : k)] = k;

  // Columns sorted by the lowest supernode of their rows; empty ones (G's row and column zero)
  // last and not solved.
  std::vector<int> key(static_cast<size_t>(m), ns);
  for (int j = 0; j < m; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(B, j); it; ++it)
      key[static_cast<size_t>(j)] =
          std::min(key[static_cast<size_t>(j)], owner[static_cast<size_t>(iperm[static_cast<size_t>(it.row())])]);
  std::vector<int> order(static_cast<size_t>(m));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&key](int a, int b) { return key[static_cast<size_t>(a)] < key[static_cast<size_t>(b)]; });
  const auto solved = static_cast<int>(std::count_if(key.begin(), key.end(), [ns](int k) { return k < ns; }));
  const int nb = (solved + block - 1) / block;
  std::vector<Block> blocks(static_cast<size_t>(nb));

  // Forward solve of one block on its reach. stamp / where: per thread, ns entries.
  const auto solve_block = [&](int b, std::vector<int>& stamp, std::vector<int>& where, std::vector<int>& local,
                               std::vector<double>& w) {
    Block& k = blocks[static_cast<size_t>(b)];
    k.first = b * block;
    k.width = std::min(block, solved - k.first);
    for (int c = 0; c < k.width; ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(B, order[static_cast<size_t>(k.first + c)]); it; ++it)
        for (int q = owner[static_cast<size_t>(iperm[static_cast<size_t>(it.row())])];
             q >= 0 && stamp[static_cast<size_t>(q)] != b; q = parent[static_cast<size_t>(q)]) {
          stamp[static_cast<size_t>(q)] = b;
          k.supers.push_back(q);
        }
    std::sort(k.supers.begin(), k.supers.end());
    k.offset.resize(k.supers.size());
    for (size_t i = 0; i < k.supers.size(); ++i) {
      k.offset[i] = k.rows;
      where[static_cast<size_t>(k.supers[i])] = k.rows;
      k.rows += S.ncols(k.supers[i]);
    }
    const auto at = [&](int r) {  // Y's row of the factor's row r (r in the reach)
      const int q = owner[static_cast<size_t>(r)];
      return where[static_cast<size_t>(q)] + r - S.super[q];
    };
    const int ld = k.rows, width = k.width;
    k.Y.assign(static_cast<size_t>(ld) * static_cast<size_t>(width), 0.0);
    for (int c = 0; c < width; ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(B, order[static_cast<size_t>(k.first + c)]); it; ++it)
        k.Y[static_cast<size_t>(at(iperm[static_cast<size_t>(it.row())])) + static_cast<size_t>(c) * ld] += it.value();
    const double one = 1.0, zero = 0.0;
    for (size_t i = 0; i < k.supers.size(); ++i) {
      const int q = k.supers[i], nc = S.ncols(q), nr = S.nrows(q), below = nr - nc;
      const double* L = S.x + S.px[q];
      double* Yq = k.Y.data() + k.offset[i];
      dtrsm_("L", "L", "N", "N", &nc, &width, &one, L, &nr, Yq, &ld);
      if (below == 0) continue;
      w.resize(static_cast<size_t>(below) * static_cast<size_t>(width));
      dgemm_("N", "N", &below, &width, &nc, &one, L + nc, &nr, Yq, &ld, &zero, w.data(), &below);
      const int* rows = S.s + S.pi[q] + nc;
      local.resize(static_cast<size_t>(below));
      for (int r = 0; r < below; ++r) local[static_cast<size_t>(r)] = at(rows[r]);
      for (int c = 0; c < width; ++c) {
        const double* wc = w.data() + static_cast<std::ptrdiff_t>(c) * below;
        double* yc = k.Y.data() + static_cast<std::ptrdiff_t>(c) * ld;
        for (int r = 0; r < below; ++r) yc[local[static_cast<size_t>(r)]] -= wc[r];
      }
    }
  };
  {
    std::atomic<int> next{0};
    std::atomic<bool> failed{false};
    const auto worker = [&] {
      try {
        std::vector<int> stamp(static_cast<size_t>(ns), -1), where(static_cast<size_t>(ns), 0), local;
        std::vector<double> w;
        for (int b; !failed && (b = next++) < nb;) solve_block(b, stamp, where, local, w);
      } catch (...) {  // (out of memory)
        failed = true;
      }
    };
    const int threads = detail::concurrent_blas() ? std::max(1, std::min(default_threads(), nb)) : 1;
    const ScopedBlasThreads one_each(1);
    std::vector<std::thread> others;
    try {
      for (int t = 1; t < threads; ++t) others.emplace_back(worker);
    } catch (const std::system_error&) {  // fewer threads
    }
    worker();
    for (auto& t : others) t.join();
    if (failed) return false;
  }

  // G (in the sorted order) = sum over supernodes q of Y_q^T Y_q, Y_q: q's rows of the blocks
  // whose reach holds q. Supernodes held by the same blocks are stacked into one update.
  std::vector<std::vector<int>> held(static_cast<size_t>(ns));
  for (int b = 0; b < nb; ++b)
    for (const int q : blocks[static_cast<size_t>(b)].supers) held[static_cast<size_t>(q)].push_back(b);
  std::map<std::vector<int>, std::vector<int>> groups;  // blocks -> supernodes (ascending)
  for (int q = 0; q < ns; ++q)
    if (!held[static_cast<size_t>(q)].empty()) groups[held[static_cast<size_t>(q)]].push_back(q);
  held = {};
  Eigen::MatrixXd Gs = Eigen::MatrixXd::Zero(solved, solved);
  Eigen::MatrixXd Z, C;
  for (const auto& [bs, qs] : groups) {
    int rows = 0, cols = 0;
    for (const int q : qs) rows += S.ncols(q);
    for (const int b : bs) cols += blocks[static_cast<size_t>(b)].width;
    Z.resize(rows, cols);
    int c0 = 0;
    for (const int b : bs) {
      const Block& k = blocks[static_cast<size_t>(b)];
      int r0 = 0;
      for (const int q : qs) {
        const auto i = static_cast<size_t>(std::lower_bound(k.supers.begin(), k.supers.end(), q) - k.supers.begin());
        const int nc = S.ncols(q);
        const Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> Yk(k.Y.data() + k.offset[i], nc, k.width,
                                                                            Eigen::OuterStride<>(k.rows));
        Z.block(r0, c0, nc, k.width) = Yk;
        r0 += nc;
      }
      c0 += k.width;
    }
    C.resize(cols, cols);
    const char uplo = 'L', trans = 'T';
    const double one = 1.0, zero = 0.0;
    dsyrk_(&uplo, &trans, &cols, &rows, &one, Z.data(), &rows, &zero, C.data(), &cols);
    // C's lower triangle into Gs's (the blocks ascending, so their columns are).
    int ca = 0;
    for (size_t a = 0; a < bs.size(); ++a) {
      const Block& ka = blocks[static_cast<size_t>(bs[a])];
      int cb = 0;
      for (size_t b = 0; b <= a; ++b) {
        const Block& kb = blocks[static_cast<size_t>(bs[b])];
        for (int j = 0; j < kb.width; ++j)
          for (int i = a == b ? j : 0; i < ka.width; ++i) Gs(ka.first + i, kb.first + j) += C(ca + i, cb + j);
        cb += kb.width;
      }
      ca += ka.width;
    }
  }
  G = Eigen::MatrixXd::Zero(m, m);
  for (int j = 0; j < solved; ++j)
    for (int i = j; i < solved; ++i) {
      const double v = Gs(i, j);
      G(order[static_cast<size_t>(i)], order[static_cast<size_t>(j)]) = v;
      G(order[static_cast<size_t>(j)], order[static_cast<size_t>(i)]) = v;
    }
  return true;
}

}  // namespace meshemd::detail
#endif
