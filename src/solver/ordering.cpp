#include "meshemd/solver/ordering.h"

#include <algorithm>
#include <cerrno>
#include <limits>
#include <numeric>

#include "meshemd/util/parallel.h"

#ifdef MESHEMD_WITH_METIS
#include <metis.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#endif

namespace meshemd {

#ifdef MESHEMD_WITH_METIS
namespace {

// An undirected graph in METIS's compressed form (no self loops).
struct Graph {
  std::vector<idx_t> xadj{0}, adj;
  idx_t size() const { return static_cast<idx_t>(xadj.size()) - 1; }
};

struct MetisFailed {};

std::vector<idx_t> identity(idx_t n) {
  std::vector<idx_t> p(static_cast<size_t>(n));
  std::iota(p.begin(), p.end(), idx_t{0});
  return p;
}

std::vector<idx_t> node_nd(Graph& g) {
  idx_t n = g.size();
  if (n < 3 || g.adj.empty()) return identity(n);
  std::vector<idx_t> perm(static_cast<size_t>(n)), iperm(static_cast<size_t>(n));
  idx_t opt[METIS_NOPTIONS];
  METIS_SetDefaultOptions(opt);
  if (METIS_NodeND(&n, g.xadj.data(), g.adj.data(), nullptr, opt, perm.data(), iperm.data()) != METIS_OK)
    throw MetisFailed{};
  return perm;
}

// The subgraph induced by the vertices with part[v] == which; ids maps its vertices back.
Graph induced(const Graph& g, const std::vector<idx_t>& part, idx_t which, std::vector<idx_t>& ids) {
  const idx_t n = g.size();
  std::vector<idx_t> local(static_cast<size_t>(n), -1);
  ids.clear();
  for (idx_t v = 0; v < n; ++v)
    if (part[static_cast<size_t>(v)] == which) {
      local[static_cast<size_t>(v)] = static_cast<idx_t>(ids.size());
      ids.push_back(v);
    }
  Graph s;
  s.xadj.reserve(ids.size() + 1);
  for (const idx_t v : ids) {
    for (idx_t k = g.xadj[static_cast<size_t>(v)]; k < g.xadj[static_cast<size_t>(v) + 1]; ++k)
      if (const idx_t w = local[static_cast<size_t>(g.adj[static_cast<size_t>(k)])]; w >= 0) s.adj.push_back(w);
    s.xadj.push_back(static_cast<idx_t>(s.adj.size()));
  }
  return s;
}

// Orders g in a child process and returns true with its permutation in `out`, or false if
// the child could not be started or did not finish (the caller then orders g itself). METIS
// draws its random numbers from the C library's rand(), whose state is process-wide and
// reseeded at every METIS call: two orderings in two threads would interleave their draws
// and change from run to run, while a child process has a state of its own and gives
// exactly the permutation of an in-process call. The child only runs METIS (malloc, rand)
// on the parent's copy-on-write memory, writes into a shared mapping and leaves with _exit.
struct ChildOrdering {
  pid_t pid = -1;
  void* shared = MAP_FAILED;
  size_t bytes = 0;
};

std::vector<idx_t> order(Graph g, int depth, const NestedDissectionOptions& o);

ChildOrdering start_child(Graph& g, int depth, const NestedDissectionOptions& o) {
  ChildOrdering c;
  c.bytes = sizeof(idx_t) * (static_cast<size_t>(g.size()) + 1);
  c.shared = mmap(nullptr, c.bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (c.shared == MAP_FAILED) return c;
  auto* slot = static_cast<idx_t*>(c.shared);
  slot[0] = 0;  // set to 1 by a child that finished
  c.pid = fork();
  if (c.pid == 0) {
#if defined(__GLIBC__)
    // The parent's heap is shared copy-on-write: METIS's work memory comes from fresh
    // mappings instead of the retained heap (memory.h), so that no page of it is copied.
    mallopt(M_MMAP_MAX, 1 << 20);
    mallopt(M_MMAP_THRESHOLD, 256 * 1024);
#endif
    try {
      const std::vector<idx_t> p = order(std::move(g), depth, o);
      std::copy(p.begin(), p.end(), slot + 1);
      slot[0] = 1;
    } catch (...) {
    }
    _exit(0);
  }
  return c;
}

bool finish_child(ChildOrdering& c, std::vector<idx_t>& out, idx_t n) {
  bool ok = false;
  if (c.pid > 0) {
    int status = 0;
    pid_t r;
    do r = waitpid(c.pid, &status, 0);
    while (r < 0 && errno == EINTR);
    const auto* slot = static_cast<const idx_t*>(c.shared);
    ok = r == c.pid && WIFEXITED(status) && WEXITSTATUS(status) == 0 && slot[0] == 1;
    if (ok) out.assign(slot + 1, slot + 1 + n);
  }
  if (c.shared != MAP_FAILED) munmap(c.shared, c.bytes);
  return ok;
}

// Nested dissection of g with `depth` levels of parallel splits: a balanced vertex separator,
// the two halves ordered at the same time (each in a child process), the separator last.
std::vector<idx_t> order(Graph g, int depth, const NestedDissectionOptions& o) {
  if (depth <= 0 || g.size() < o.parallel_min_vertices || g.adj.empty()) return node_nd(g);
  idx_t n = g.size(), sepsize = 0;
  std::vector<idx_t> part(static_cast<size_t>(n));
  idx_t opt[METIS_NOPTIONS];
  METIS_SetDefaultOptions(opt);
  opt[METIS_OPTION_UFACTOR] = o.split_imbalance;
  if (METIS_ComputeVertexSeparator(&n, g.xadj.data(), g.adj.data(), nullptr, opt, &sepsize, part.data()) != METIS_OK)
    throw MetisFailed{};
  std::vector<idx_t> ids0, ids1;
  Graph g0 = induced(g, part, 0, ids0), g1 = induced(g, part, 1, ids1);
  g = Graph{};  // the halves hold what is still needed
  // Both halves in children, the parent only waits: a parent that ordered one half itself
  // would write to its heap while a child shares it, and pay a page copy per page written.
  std::vector<idx_t> p0, p1;
  ChildOrdering c0, c1;
  if (o.separate_processes) {
    c0 = start_child(g0, depth - 1, o);
    c1 = start_child(g1, depth - 1, o);
  }
  const bool second_running = c1.pid > 0;
  if (!second_running) {  // no child for it: order it here (and release its mapping)
    finish_child(c1, p1, 0);
    p1 = order(std::move(g1), depth - 1, o);
  }
  if (!finish_child(c0, p0, g0.size())) p0 = order(std::move(g0), depth - 1, o);
  if (second_running && !finish_child(c1, p1, g1.size())) p1 = order(std::move(g1), depth - 1, o);
  std::vector<idx_t> perm;
  perm.reserve(static_cast<size_t>(n));
  for (const idx_t v : p0) perm.push_back(ids0[static_cast<size_t>(v)]);
  for (const idx_t v : p1) perm.push_back(ids1[static_cast<size_t>(v)]);
  for (idx_t v = 0; v < n; ++v)
    if (part[static_cast<size_t>(v)] == 2) perm.push_back(v);
  return perm;
}

}  // namespace

bool nested_dissection_available() { return true; }

std::vector<int> nested_dissection(const Eigen::SparseMatrix<double>& A, const NestedDissectionOptions& o) {
  const Eigen::Index n = A.cols();
  if (A.rows() != n || n > std::numeric_limits<idx_t>::max() / 2) return {};
  // Symmetric adjacency of the lower triangle, as CHOLMOD reads it.
  std::vector<idx_t> degree(static_cast<size_t>(n) + 1, 0);
  for (Eigen::Index c = 0; c < n; ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      if (it.row() > c) {
        ++degree[static_cast<size_t>(c)];
        ++degree[static_cast<size_t>(it.row())];
      }
  Graph g;
  g.xadj.assign(static_cast<size_t>(n) + 1, 0);
  std::int64_t total = 0;
  for (Eigen::Index v = 0; v < n; ++v) {
    total += degree[static_cast<size_t>(v)];
    if (total > std::numeric_limits<idx_t>::max()) return {};
    g.xadj[static_cast<size_t>(v) + 1] = static_cast<idx_t>(total);
  }
  g.adj.resize(static_cast<size_t>(total));
  std::vector<idx_t> next(g.xadj.begin(), g.xadj.end() - 1);
  for (Eigen::Index c = 0; c < n; ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      if (it.row() > c) {
        g.adj[static_cast<size_t>(next[static_cast<size_t>(c)]++)] = static_cast<idx_t>(it.row());
        g.adj[static_cast<size_t>(next[static_cast<size_t>(it.row())]++)] = static_cast<idx_t>(c);
      }
  const int threads = o.threads > 0 ? o.threads : default_threads();
  int depth = 0;
  while ((1 << depth) < threads) ++depth;
  try {
    const std::vector<idx_t> p = order(std::move(g), depth, o);
    return {p.begin(), p.end()};
  } catch (const MetisFailed&) {
    return {};
  }
}

#else

bool nested_dissection_available() { return false; }

std::vector<int> nested_dissection(const Eigen::SparseMatrix<double>&, const NestedDissectionOptions&) { return {}; }

#endif

}  // namespace meshemd
