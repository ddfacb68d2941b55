#if defined(MESHEMD_WITH_CHOLMOD) && defined(MESHEMD_WITH_BLAS)
#include "linalg/supernodal_solve.h"

#include <algorithm>
#include <thread>
#include <vector>

#include "linalg/blas.h"
#include "linalg/blas_threads.h"
#include "util/execution.h"

namespace meshemd::detail {

namespace {

// Forward: supernode k of L Y = B on Y (n x m, column-major); updates to the rows flagged in
// `other` go to T instead (T may be Y).
void forward(const Supernodes& S, int k, double* Y, double* T, const char* other, int n, int m,
             std::vector<double>& w) {
  const int c0 = S.super[k], nc = S.ncols(k), nr = S.nrows(k), below = nr - nc;
  const double* L = S.x + S.px[k];
  const double one = 1.0, zero = 0.0;
  dtrsm_("L", "L", "N", "N", &nc, &m, &one, L, &nr, Y + c0, &n);
  if (below == 0) return;
  w.resize(static_cast<size_t>(below) * static_cast<size_t>(m));
  dgemm_("N", "N", &below, &m, &nc, &one, L + nc, &nr, Y + c0, &n, &zero, w.data(), &below);
  const int* rows = S.s + S.pi[k] + nc;
  for (int c = 0; c < m; ++c) {
    const double* wc = w.data() + static_cast<std::ptrdiff_t>(c) * below;
    double* yc = Y + static_cast<std::ptrdiff_t>(c) * n;
    double* tc = T + static_cast<std::ptrdiff_t>(c) * n;
    for (int q = 0; q < below; ++q) {
      const int r = rows[q];
      (other[r] ? tc : yc)[r] -= wc[q];
    }
  }
}

// Backward: supernode k of L' X = Y on Y.
void backward(const Supernodes& S, int k, double* Y, int n, int m, std::vector<double>& w) {
  const int c0 = S.super[k], nc = S.ncols(k), nr = S.nrows(k), below = nr - nc;
  const double* L = S.x + S.px[k];
  const double one = 1.0, minus_one = -1.0;
  if (below > 0) {
    w.resize(static_cast<size_t>(below) * static_cast<size_t>(m));
    const int* rows = S.s + S.pi[k] + nc;
    for (int c = 0; c < m; ++c) {
      double* wc = w.data() + static_cast<std::ptrdiff_t>(c) * below;
      const double* yc = Y + static_cast<std::ptrdiff_t>(c) * n;
      for (int q = 0; q < below; ++q) wc[q] = yc[rows[q]];
    }
    dgemm_("T", "N", &nc, &m, &below, &minus_one, L + nc, &nr, w.data(), &below, &one, Y + c0, &n);
  }
  dtrsm_("L", "L", "T", "N", &nc, &m, &one, L, &nr, Y + c0, &n);
}

}  // namespace

bool supernodal_solve_two_threads(const cholmod_factor* L, const Eigen::MatrixXd& B, Eigen::MatrixXd& X) {
  if (!L || !L->is_super || !L->is_ll || L->xtype != CHOLMOD_REAL || L->itype != CHOLMOD_INT || !L->Perm) return false;
  const auto n = static_cast<int>(L->n);
  const auto m = static_cast<int>(B.cols());
  if (B.rows() != n || n == 0 || m == 0) return false;
  const Supernodes S(L);
  const auto ns = static_cast<int>(L->nsuper);
  const int* perm = static_cast<const int*>(L->Perm);

  // The supernodal elimination tree. CHOLMOD numbers it in postorder, so the subtree of k is
  // the range [first[k], k]; size[k] = the factor's entries in it.
  std::vector<int> owner(static_cast<size_t>(n)), first(static_cast<size_t>(ns));
  std::vector<double> size(static_cast<size_t>(ns));
  for (int k = 0; k < ns; ++k) {
    for (int c = S.super[k]; c < S.super[k + 1]; ++c) owner[static_cast<size_t>(c)] = k;
    first[static_cast<size_t>(k)] = k;
    size[static_cast<size_t>(k)] = static_cast<double>(S.nrows(k)) * S.ncols(k);
  }
  std::vector<std::vector<int>> children(static_cast<size_t>(ns));
  std::vector<int> open;                               // subtree roots not yet given to a thread
  std::vector<int> count(static_cast<size_t>(ns), 1);  // supernodes in the subtree
  for (int k = 0; k < ns; ++k) {
    // Postorder: the subtree of k is exactly [first[k], k] (else leave it to CHOLMOD).
    if (first[static_cast<size_t>(k)] != k - count[static_cast<size_t>(k)] + 1) return false;
    if (S.nrows(k) > S.ncols(k)) {
      const int p = owner[static_cast<size_t>(S.s[S.pi[k] + S.ncols(k)])];
      if (p <= k) return false;
      count[static_cast<size_t>(p)] += count[static_cast<size_t>(k)];
      children[static_cast<size_t>(p)].push_back(k);
      first[static_cast<size_t>(p)] = std::min(first[static_cast<size_t>(p)], first[static_cast<size_t>(k)]);
      size[static_cast<size_t>(p)] += size[static_cast<size_t>(k)];
    } else {
      open.push_back(k);
    }
  }
  double total = 0;
  for (int r : open) total += size[static_cast<size_t>(r)];
  std::vector<char> top(static_cast<size_t>(ns), 0);
  const auto by_size = [&size](int a, int b) { return size[static_cast<size_t>(a)] < size[static_cast<size_t>(b)]; };
  while (true) {
    const auto big = std::max_element(open.begin(), open.end(), by_size);
    if (big == open.end() || size[static_cast<size_t>(*big)] <= 0.5 * total ||
        children[static_cast<size_t>(*big)].empty())
      break;
    const int k = *big;
    open.erase(big);
    top[static_cast<size_t>(k)] = 1;
    open.insert(open.end(), children[static_cast<size_t>(k)].begin(), children[static_cast<size_t>(k)].end());
  }
  std::sort(open.begin(), open.end(), [&by_size](int a, int b) { return by_size(b, a); });
  std::vector<int> mine[2];
  double load[2] = {0, 0};
  for (int r : open) {
    const int t = load[0] <= load[1] ? 0 : 1;
    mine[t].push_back(r);
    load[t] += size[static_cast<size_t>(r)];
  }
  for (auto& roots : mine) std::sort(roots.begin(), roots.end());
  std::vector<char> top_row(static_cast<size_t>(n), 0);
  for (int k = 0; k < ns; ++k)
    if (top[static_cast<size_t>(k)])
      for (int c = S.super[k]; c < S.super[k + 1]; ++c) top_row[static_cast<size_t>(c)] = 1;

  Eigen::MatrixXd Y(n, m);
  for (int k = 0; k < n; ++k) Y.row(k) = B.row(perm[k]);
  // Forward: the two threads' subtrees, then the supernodes above.
  Eigen::MatrixXd T[2] = {Eigen::MatrixXd::Zero(n, m), Eigen::MatrixXd::Zero(n, m)};
  const auto run_forward = [&](int t) {
    std::vector<double> w;
    for (int r : mine[t])
      for (int k = first[static_cast<size_t>(r)]; k <= r; ++k)
        forward(S, k, Y.data(), T[t].data(), top_row.data(), n, m, w);
  };
  {
    const ScopedBlasThreads one_each(1);
    std::thread second([&run_forward] { run_forward(1); });
    run_forward(0);
    second.join();
  }
  for (int c = 0; c < n; ++c)
    if (top_row[static_cast<size_t>(c)]) Y.row(c) += T[0].row(c) + T[1].row(c);
  {
    std::vector<double> w;
    const std::vector<char> none(static_cast<size_t>(n), 0);
    for (int k = 0; k < ns; ++k)
      if (top[static_cast<size_t>(k)]) forward(S, k, Y.data(), Y.data(), none.data(), n, m, w);
    // Backward: the supernodes above, then the two threads' subtrees (each reads rows above it
    // and writes its own). The supernodes above (the top separators: large dense blocks) run
    // with the caller's BLAS threads.
    for (int k = ns - 1; k >= 0; --k)
      if (top[static_cast<size_t>(k)]) backward(S, k, Y.data(), n, m, w);
  }
  const auto run_backward = [&](int t) {
    std::vector<double> w;
    for (auto it = mine[t].rbegin(); it != mine[t].rend(); ++it)
      for (int k = *it; k >= first[static_cast<size_t>(*it)]; --k) backward(S, k, Y.data(), n, m, w);
  };
  {
    const ScopedBlasThreads one_each(1);
    std::thread second([&run_backward] { run_backward(1); });
    run_backward(0);
    second.join();
  }
  X.resize(n, m);
  for (int k = 0; k < n; ++k) X.row(perm[k]) = Y.row(k);
  return true;
}

}  // namespace meshemd::detail
#endif
