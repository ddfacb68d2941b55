#include "util/spatial_order.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace meshemd {

namespace {

// The 21 low bits of x spread to every third bit.
std::uint64_t spread3(std::uint64_t x) {
  x &= 0x1fffffULL;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

}  // namespace

std::vector<int> morton_order(const Eigen::MatrixXd& P) {
  const auto n = static_cast<int>(P.rows());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (int i = 0; i < n; ++i)
    if (P.row(i).allFinite())
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], P(i, k));
        hi[k] = std::max(hi[k], P(i, k));
      }
  const double extent = n > 0 && lo.allFinite() ? (hi - lo).maxCoeff() : 0.0;
  const double scale = extent > 0 ? 2097151.0 / extent : 0.0;  // 2^21 - 1 cells per axis
  std::vector<std::pair<std::uint64_t, int>> key(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    std::uint64_t code = ~std::uint64_t{0};  // non-finite rows last
    if (P.row(i).allFinite()) {
      code = 0;
      for (int k = 0; k < 3; ++k) {
        const double q = std::clamp((P(i, k) - lo[k]) * scale, 0.0, 2097151.0);
        code |= spread3(static_cast<std::uint64_t>(q)) << k;
      }
    }
    key[static_cast<size_t>(i)] = {code, i};
  }
  std::sort(key.begin(), key.end());
  std::vector<int> order(static_cast<size_t>(n));
  for (int p = 0; p < n; ++p) order[static_cast<size_t>(p)] = key[static_cast<size_t>(p)].second;
  return order;
}

}  // namespace meshemd
