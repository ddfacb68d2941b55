#include "meshemd/operators/topology.h"

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <numeric>
#include <utility>

#include "util/parallel.h"

namespace meshemd {
namespace {

// The half-edges at vertex i, as (other vertex, 2 p + d) with p the face's place in
// faces_of(i) and d = 1 if the face runs i -> other, else 0, sorted by the other vertex: one
// group per undirected edge {i, other}.
void half_edges_at(const Mesh& mesh, const MeshTopology& t, int i, std::vector<std::pair<int, int>>& out) {
  out.clear();
  const std::span<const int> faces = t.faces_of(i);
  for (size_t p = 0; p < faces.size(); ++p)
    for (int k = 0; k < 3; ++k)
      if (const int f = faces[p]; mesh.F(f, k) == i) {
        out.emplace_back(mesh.F(f, (k + 1) % 3), static_cast<int>(2 * p + 1));  // i -> next
        out.emplace_back(mesh.F(f, (k + 2) % 3), static_cast<int>(2 * p));      // prev -> i
      }
  std::sort(out.begin(), out.end());
}

}  // namespace

double mean_edge_length(const Mesh& mesh, const MeshTopology& t) {
  double sum = 0.0;
  std::int64_t count = 0;
  for (int i = 0; i < t.num_vertices; ++i)
    for (int j : t.neighbors(i))
      if (j > i) {
        sum += (mesh.V.row(i) - mesh.V.row(j)).norm();
        ++count;
      }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

MeshTopology build_topology(const Mesh& mesh) {
  MeshTopology t;
  const int n = mesh.num_vertices(), nf = mesh.num_faces();
  t.num_vertices = n;
  t.num_faces = nf;

  // Vertex-face incidence.
  t.vf_offsets.assign(static_cast<size_t>(n) + 1, 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) ++t.vf_offsets[static_cast<size_t>(mesh.F(f, k)) + 1];
  std::partial_sum(t.vf_offsets.begin(), t.vf_offsets.end(), t.vf_offsets.begin());
  t.vf.resize(static_cast<size_t>(3) * static_cast<size_t>(nf));
  {
    std::vector<int> fill(t.vf_offsets.begin(), t.vf_offsets.end() - 1);
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) t.vf[static_cast<size_t>(fill[static_cast<size_t>(mesh.F(f, k))]++)] = f;
  }

  // Edges from the half-edges around each vertex (both cores): the 1-ring, and each edge
  // {i, j} classified once, at i < j, by its number of faces and their directions.
  t.is_boundary.assign(static_cast<size_t>(n), 0);
  t.boundary_prev.assign(static_cast<size_t>(n), -1);
  t.boundary_next.assign(static_cast<size_t>(n), -1);
  t.vv_offsets.assign(static_cast<size_t>(n) + 1, 0);
  parallel_chunks(n, [&](std::int64_t i0, std::int64_t i1) {
    std::vector<std::pair<int, int>> h;
    for (auto i = static_cast<int>(i0); i < static_cast<int>(i1); ++i) {
      half_edges_at(mesh, t, i, h);
      int valence = 0;
      for (size_t a = 0; a < h.size(); ++a)
        if (a == 0 || h[a].first != h[a - 1].first) ++valence;
      t.vv_offsets[static_cast<size_t>(i) + 1] = valence;
    }
  });
  std::partial_sum(t.vv_offsets.begin(), t.vv_offsets.end(), t.vv_offsets.begin());
  t.vv.resize(static_cast<size_t>(t.vv_offsets.back()));
  std::vector<std::pair<int, int>> boundary_he;  // directed as in its face
  std::mutex merge;
  parallel_chunks(n, [&](std::int64_t i0, std::int64_t i1) {
    std::vector<std::pair<int, int>> h, boundary;
    std::vector<int> parent;  // union-find over the faces at i: the fans they form
    int edges = 0, on_boundary = 0, inconsistent = 0, nonmanifold = 0, pinched = 0;
    for (auto i = static_cast<int>(i0); i < static_cast<int>(i1); ++i) {
      half_edges_at(mesh, t, i, h);
      int* ring = t.vv.data() + t.vv_offsets[static_cast<size_t>(i)];
      int fans = static_cast<int>(t.faces_of(i).size());
      parent.resize(static_cast<size_t>(fans));
      std::iota(parent.begin(), parent.end(), 0);
      auto root = [&parent](int p) {
        while (parent[static_cast<size_t>(p)] != p)
          p = parent[static_cast<size_t>(p)] = parent[static_cast<size_t>(parent[static_cast<size_t>(p)])];
        return p;
      };
      for (size_t a = 0; a < h.size();) {
        size_t b = a;
        int out = 0;
        for (; b < h.size() && h[b].first == h[a].first; ++b) {
          out += h[b].second & 1;
          // The faces on the edge {i, j} belong to one fan.
          if (b > a)
            if (const int x = root(h[b].second >> 1), y = root(h[a].second >> 1); x != y)
              parent[static_cast<size_t>(x)] = y, --fans;
        }
        const int j = h[a].first;
        const auto m = b - a;  // faces on the edge {i, j}
        *ring++ = j;
        if (m == 1) t.is_boundary[static_cast<size_t>(i)] = 1;
        if (j > i) {
          ++edges;
          if (m == 1) {
            ++on_boundary;
            boundary.push_back(out == 1 ? std::make_pair(i, j) : std::make_pair(j, i));
          } else if (m == 2) {
            if (out != 1) ++inconsistent;  // both faces run the same way
          } else {
            ++nonmanifold;
          }
        }
        a = b;
      }
      if (fans > 1) ++pinched;
    }
    const std::lock_guard<std::mutex> lock(merge);
    t.num_edges += edges;
    t.num_boundary_edges += on_boundary;
    t.num_inconsistent_edges += inconsistent;
    t.num_nonmanifold_edges += nonmanifold;
    t.num_nonmanifold_vertices += pinched;
    boundary_he.insert(boundary_he.end(), boundary.begin(), boundary.end());
  });
  for (int i = 0; i < n; ++i)
    if (t.vf_offsets[static_cast<size_t>(i) + 1] == t.vf_offsets[static_cast<size_t>(i)]) ++t.num_isolated_vertices;

  // Boundary loops: follow boundary half-edges from -> to. At a vertex where several loops
  // touch (non-manifold boundary vertex) any unused outgoing boundary half-edge is taken. Where
  // none is left but an unused incoming one is (the boundary of a non-orientable surface, such
  // as a Moebius strip's single boundary curve, reverses its direction), that one is walked
  // backwards, so that one curve is one loop.
  {
    std::sort(boundary_he.begin(), boundary_he.end());
    std::vector<char> used(boundary_he.size(), 0);
    std::vector<std::pair<int, size_t>> by_to(boundary_he.size());  // (to, index), sorted
    for (size_t k = 0; k < boundary_he.size(); ++k) by_to[k] = {boundary_he[k].second, k};
    std::sort(by_to.begin(), by_to.end());
    // An unused boundary half-edge at v and the vertex it leads to from v, or -1.
    auto next_edge = [&](int v, int& w) -> long {
      for (auto k =
               std::lower_bound(boundary_he.begin(), boundary_he.end(), std::make_pair(v, -1)) - boundary_he.begin();
           k < static_cast<long>(boundary_he.size()) && boundary_he[static_cast<size_t>(k)].first == v; ++k)
        if (!used[static_cast<size_t>(k)]) {
          w = boundary_he[static_cast<size_t>(k)].second;
          return k;
        }
      for (auto k = std::lower_bound(by_to.begin(), by_to.end(), std::make_pair(v, size_t{0})) - by_to.begin();
           k < static_cast<long>(by_to.size()) && by_to[static_cast<size_t>(k)].first == v; ++k)
        if (const size_t e = by_to[static_cast<size_t>(k)].second; !used[e]) {
          w = boundary_he[e].first;
          return static_cast<long>(e);
        }
      return -1;
    };
    for (size_t s = 0; s < boundary_he.size(); ++s) {
      if (used[s]) continue;
      std::vector<int> loop;
      used[s] = 1;
      int from = boundary_he[s].first, to = boundary_he[s].second;
      while (true) {
        loop.push_back(from);
        if (t.boundary_next[static_cast<size_t>(from)] < 0) t.boundary_next[static_cast<size_t>(from)] = to;
        if (t.boundary_prev[static_cast<size_t>(to)] < 0) t.boundary_prev[static_cast<size_t>(to)] = from;
        int w = -1;
        const long nxt = next_edge(to, w);
        if (nxt < 0) break;
        used[static_cast<size_t>(nxt)] = 1;
        from = to;
        to = w;
      }
      t.boundary_loops.push_back(std::move(loop));
    }
  }

  // Connected components (BFS over vv).
  t.component.assign(static_cast<size_t>(n), -1);
  std::vector<int> stack;
  for (int s = 0; s < n; ++s) {
    if (t.component[static_cast<size_t>(s)] >= 0) continue;
    const int c = t.num_components++;
    t.component[static_cast<size_t>(s)] = c;
    stack.push_back(s);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int w : t.neighbors(v))
        if (t.component[static_cast<size_t>(w)] < 0) {
          t.component[static_cast<size_t>(w)] = c;
          stack.push_back(w);
        }
    }
  }
  return t;
}

int genus(const MeshTopology& t) {
  const int nc = t.num_components;
  std::vector<long long> V(static_cast<size_t>(nc), 0), E(static_cast<size_t>(nc), 0), F(static_cast<size_t>(nc), 0),
      B(static_cast<size_t>(nc), 0);
  for (int i = 0; i < t.num_vertices; ++i) {
    const auto c = static_cast<size_t>(t.component[static_cast<size_t>(i)]);
    ++V[c];
    for (int j : t.neighbors(i))
      if (j > i) ++E[c];
    F[c] += static_cast<long long>(t.faces_of(i).size());  // each face counted 3 times
  }
  for (const auto& loop : t.boundary_loops)
    if (!loop.empty()) ++B[static_cast<size_t>(t.component[static_cast<size_t>(loop.front())])];
  long long g = 0;
  for (size_t c = 0; c < static_cast<size_t>(nc); ++c) {
    if (F[c] == 0) continue;
    const long long chi = V[c] - E[c] + F[c] / 3;
    g += (2 - chi - B[c]) / 2;
  }
  return static_cast<int>(g);
}

}  // namespace meshemd
