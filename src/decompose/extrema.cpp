#include "meshemd/decompose/extrema.h"

#include <algorithm>
#include <cmath>

#include "util/parallel.h"

namespace meshemd {

Extrema extrema_from_flags(const std::vector<char>& flags) {
  Extrema e;
  for (size_t i = 0; i < flags.size(); ++i) {
    if (flags[i] & 1) e.maxima.push_back(static_cast<int>(i));
    if (flags[i] & 2) e.minima.push_back(static_cast<int>(i));
  }
  return e;
}

Extrema find_extrema(const MeshTopology& t, const Eigen::VectorXd& g, double tol) {
  // Vertices are independent: flags on both cores, lists in order.
  const int n = t.num_vertices;
  std::vector<char> flag(static_cast<size_t>(n), 0);  // bit 0: maximum, bit 1: minimum
  parallel_chunks(
      n,
      [&](std::int64_t i0, std::int64_t i1) {
        for (auto i = static_cast<int>(i0); i < static_cast<int>(i1); ++i) {
          const auto nb = t.neighbors(i);
          if (nb.empty()) continue;
          bool is_max = true, is_min = true;
          for (int j : nb) {
            if (g[j] > g[i] + tol) is_max = false;
            if (g[j] < g[i] - tol) is_min = false;
            if (!is_max && !is_min) break;
          }
          flag[static_cast<size_t>(i)] = static_cast<char>((is_max ? 1 : 0) | (is_min ? 2 : 0));
        }
      },
      0, 16384);
  return extrema_from_flags(flag);
}

Extrema find_strict_extrema(const MeshTopology& t, const Eigen::VectorXd& g, double tol) {
  Extrema e = find_extrema(t, g, tol);
  auto not_plateau = [&](int v) {
    for (int w : t.neighbors(v))
      if (std::abs(g[w] - g[v]) > tol) return true;
    return false;
  };
  for (auto* list : {&e.maxima, &e.minima})
    list->erase(std::remove_if(list->begin(), list->end(), [&](int v) { return !not_plateau(v); }), list->end());
  return e;
}

int count_interior_extrema(const MeshTopology& t, const Extrema& e) {
  std::vector<int> maxc(static_cast<size_t>(t.num_components), 0), minc(static_cast<size_t>(t.num_components), 0);
  for (int v : e.maxima) ++maxc[static_cast<size_t>(t.component[static_cast<size_t>(v)])];
  for (int v : e.minima) ++minc[static_cast<size_t>(t.component[static_cast<size_t>(v)])];
  int extra = 0;
  for (size_t c = 0; c < maxc.size(); ++c) extra += std::max(0, maxc[c] - 1) + std::max(0, minc[c] - 1);
  return extra;
}

}  // namespace meshemd
