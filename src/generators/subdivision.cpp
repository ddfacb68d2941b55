#include <algorithm>
#include <cstdint>
#include <vector>

#include "meshemd/errors.h"
#include "meshemd/generators/generators.h"
#include "meshemd/operators/topology.h"

namespace meshemd {
namespace {

// The undirected edges of a mesh with, per face corner, the id of the edge opposite it... and
// for each edge its end points and the (up to two) opposite vertices.
struct EdgeTable {
  std::vector<int> a, b;         // end points
  std::vector<int> opp0, opp1;   // opposite vertices, -1 if missing
  std::vector<int> faces;        // incident face count
  std::vector<int> corner_edge;  // 3 per face: edge (F(f,k), F(f,k+1))
};

EdgeTable edge_table(const Mesh& m) {
  struct H {
    std::uint64_t key;
    int corner;
  };
  std::vector<H> hs;
  hs.reserve(static_cast<size_t>(m.num_faces()) * 3);
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t x = static_cast<std::uint32_t>(m.F(f, k)),
                          y = static_cast<std::uint32_t>(m.F(f, (k + 1) % 3));
      hs.push_back({(std::min(x, y) << 32) | std::max(x, y), 3 * f + k});
    }
  std::sort(hs.begin(), hs.end(), [](const H& p, const H& q) { return p.key < q.key; });
  EdgeTable t;
  t.corner_edge.assign(hs.size(), -1);
  for (size_t i = 0; i < hs.size();) {
    size_t j = i;
    while (j < hs.size() && hs[j].key == hs[i].key) ++j;
    const int e = static_cast<int>(t.a.size());
    t.a.push_back(static_cast<int>(hs[i].key >> 32));
    t.b.push_back(static_cast<int>(hs[i].key & 0xffffffffu));
    t.opp0.push_back(-1);
    t.opp1.push_back(-1);
    t.faces.push_back(static_cast<int>(j - i));
    for (size_t q = i; q < j; ++q) {
      const int f = hs[q].corner / 3, k = hs[q].corner % 3;
      t.corner_edge[static_cast<size_t>(hs[q].corner)] = e;
      const int o = m.F(f, (k + 2) % 3);
      if (q == i)
        t.opp0.back() = o;
      else if (q == i + 1)
        t.opp1.back() = o;
    }
    i = j;
  }
  return t;
}

// Same connectivity step for both schemes: vertex i stays i, edge e becomes nV + e.
Eigen::MatrixXi split_faces(const Mesh& m, const EdgeTable& t) {
  const int nv = m.num_vertices();
  Eigen::MatrixXi F(4 * m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f) {
    const int v0 = m.F(f, 0), v1 = m.F(f, 1), v2 = m.F(f, 2);
    const int e01 = nv + t.corner_edge[static_cast<size_t>(3 * f)],
              e12 = nv + t.corner_edge[static_cast<size_t>(3 * f + 1)],
              e20 = nv + t.corner_edge[static_cast<size_t>(3 * f + 2)];
    F.row(4 * f) << v0, e01, e20;
    F.row(4 * f + 1) << v1, e12, e01;
    F.row(4 * f + 2) << v2, e20, e12;
    F.row(4 * f + 3) << e01, e12, e20;
  }
  return F;
}

}  // namespace

Mesh midpoint_subdivide(const Mesh& mesh, int times) {
  if (times < 0) throw InvalidInput("subdivide: times must be >= 0");
  Mesh m = mesh;
  for (int it = 0; it < times; ++it) {
    const EdgeTable t = edge_table(m);
    Mesh out;
    out.V.resize(m.V.rows() + static_cast<Eigen::Index>(t.a.size()), 3);
    out.V.topRows(m.V.rows()) = m.V;
    for (size_t e = 0; e < t.a.size(); ++e)
      out.V.row(m.V.rows() + static_cast<Eigen::Index>(e)) = 0.5 * (m.V.row(t.a[e]) + m.V.row(t.b[e]));
    out.F = split_faces(m, t);
    m = std::move(out);
  }
  return m;
}

Mesh loop_subdivide(const Mesh& mesh, int times) {
  if (times < 0) throw InvalidInput("subdivide: times must be >= 0");
  Mesh m = mesh;
  for (int it = 0; it < times; ++it) {
    const EdgeTable t = edge_table(m);
    const MeshTopology topo = build_topology(m);
    const Eigen::Index nv = m.V.rows();
    Mesh out;
    out.V.resize(nv + static_cast<Eigen::Index>(t.a.size()), 3);
    // Old vertices.
    for (Eigen::Index i = 0; i < nv; ++i) {
      const int v = static_cast<int>(i);
      const auto nb = topo.neighbors(v);
      if (topo.is_boundary[static_cast<size_t>(i)]) {
        const int p = topo.boundary_prev[static_cast<size_t>(i)], q = topo.boundary_next[static_cast<size_t>(i)];
        if (p >= 0 && q >= 0)
          out.V.row(i) = 0.75 * m.V.row(i) + 0.125 * (m.V.row(p) + m.V.row(q));
        else
          out.V.row(i) = m.V.row(i);
      } else if (nb.empty()) {
        out.V.row(i) = m.V.row(i);
      } else {
        const double n = static_cast<double>(nb.size());
        const double beta = nb.size() > 3 ? 3.0 / (8.0 * n) : 3.0 / 16.0;
        Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
        for (int j : nb) sum += m.V.row(j);
        out.V.row(i) = (1 - n * beta) * m.V.row(i) + beta * sum;
      }
    }
    // Edge vertices.
    for (size_t e = 0; e < t.a.size(); ++e) {
      const Eigen::Index r = nv + static_cast<Eigen::Index>(e);
      if (t.faces[e] == 2)
        out.V.row(r) = 0.375 * (m.V.row(t.a[e]) + m.V.row(t.b[e])) + 0.125 * (m.V.row(t.opp0[e]) + m.V.row(t.opp1[e]));
      else
        out.V.row(r) = 0.5 * (m.V.row(t.a[e]) + m.V.row(t.b[e]));
    }
    out.F = split_faces(m, t);
    m = std::move(out);
  }
  return m;
}

}  // namespace meshemd
