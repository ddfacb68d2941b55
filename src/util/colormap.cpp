#include "meshemd/util/colormap.h"

#include <algorithm>
#include <cmath>

namespace meshemd {

std::array<unsigned char, 3> coolwarm(double t) {
  // Anchor colours of Moreland's diverging map (sRGB): blue, grey, red; linear in between.
  static const double blue[3] = {59, 76, 192}, mid[3] = {221, 221, 221}, red[3] = {180, 4, 38};
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, -1.0, 1.0);
  const double* a = mid;
  const double* b = t < 0 ? blue : red;
  const double u = std::abs(t);
  std::array<unsigned char, 3> c{};
  for (int k = 0; k < 3; ++k) c[k] = static_cast<unsigned char>(std::lround((1 - u) * a[k] + u * b[k]));
  return c;
}

double coolwarm_range(const Eigen::VectorXd& values) {
  std::vector<double> mags(static_cast<size_t>(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i)
    mags[static_cast<size_t>(i)] = std::isfinite(values[i]) ? std::abs(values[i]) : 0.0;
  double range = 0;
  if (!mags.empty()) {
    const size_t k = std::min(mags.size() - 1, static_cast<size_t>(0.98 * static_cast<double>(mags.size())));
    std::nth_element(mags.begin(), mags.begin() + static_cast<long>(k), mags.end());
    range = mags[k];
  }
  return range;
}

std::vector<std::array<unsigned char, 3>> coolwarm_colors(const Eigen::VectorXd& values) {
  const double range = coolwarm_range(values);
  std::vector<std::array<unsigned char, 3>> out(static_cast<size_t>(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i)
    out[static_cast<size_t>(i)] = coolwarm(range > 0 ? values[i] / range : 0.0);
  return out;
}

}  // namespace meshemd
