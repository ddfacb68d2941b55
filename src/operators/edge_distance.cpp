#include "meshemd/operators/edge_distance.h"

#include <limits>
#include <queue>

namespace meshemd {
namespace {

void dijkstra(const Mesh& mesh, const MeshTopology& t, const std::vector<int>& sources, double max_distance,
              Eigen::VectorXd& dist, std::vector<int>* nearest) {
  dist = Eigen::VectorXd::Constant(t.num_vertices, std::numeric_limits<double>::infinity());
  if (nearest) nearest->assign(static_cast<size_t>(t.num_vertices), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  for (int s : sources) {
    dist[s] = 0;
    if (nearest) (*nearest)[static_cast<size_t>(s)] = s;
    pq.push({0.0, s});
  }
  while (!pq.empty()) {
    const auto [d, v] = pq.top();
    pq.pop();
    if (d > dist[v]) continue;
    for (int w : t.neighbors(v)) {
      const double nd = d + (mesh.V.row(v) - mesh.V.row(w)).norm();
      if (nd < dist[w] && nd <= max_distance) {
        dist[w] = nd;
        if (nearest) (*nearest)[static_cast<size_t>(w)] = (*nearest)[static_cast<size_t>(v)];
        pq.push({nd, w});
      }
    }
  }
}

}  // namespace

void edge_voronoi(const Mesh& mesh, const MeshTopology& t, const std::vector<int>& sources, Eigen::VectorXd& distance,
                  std::vector<int>& nearest_source) {
  dijkstra(mesh, t, sources, std::numeric_limits<double>::infinity(), distance, &nearest_source);
}

Eigen::VectorXd edge_distance(const Mesh& mesh, const MeshTopology& t, const std::vector<int>& sources,
                              double max_distance) {
  Eigen::VectorXd dist;
  dijkstra(mesh, t, sources, max_distance, dist, nullptr);
  return dist;
}

}  // namespace meshemd
