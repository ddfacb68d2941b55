// The render's colour maps: the project's coolwarm (util/colormap.h) and viridis.
#include <algorithm>
#include <cmath>

#include "meshemd/errors.h"
#include "meshemd/render/render.h"
#include "meshemd/util/colormap.h"

namespace meshemd {

namespace {
// Viridis (van der Walt and Smith, matplotlib; CC0) as the degree-6 polynomial fit of its
// 256-entry table (Matt Zucker's fit, CC0), within about 1/255 of the table. Horner form.
std::array<std::uint8_t, 3> viridis(double t) {
  static const double c[7][3] = {{0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
                                 {0.1050930431085774, 1.404613529898575, 1.384590162594685},
                                 {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
                                 {-4.634230498983486, -5.799100973351585, -19.33244095627987},
                                 {6.228269936347081, 14.17993336680509, 56.69055260068105},
                                 {4.776384997670288, -13.74514537774601, -65.35303263337234},
                                 {-5.435455855934631, 4.645852612178535, 26.3124352495832}};
  std::array<std::uint8_t, 3> out{};
  for (int k = 0; k < 3; ++k) {
    double v = c[6][k];
    for (int i = 5; i >= 0; --i) v = c[i][k] + t * v;
    out[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
  }
  return out;
}
}  // namespace

std::array<std::uint8_t, 3> colormap_color(const std::string& name, double u) {
  if (!std::isfinite(u)) u = 0.5;
  u = std::clamp(u, 0.0, 1.0);
  if (name == "coolwarm") return coolwarm(2.0 * u - 1.0);
  if (name == "viridis") return viridis(u);
  throw InvalidInput("colormap '" + name + "' is unknown (coolwarm or viridis)");
}

}  // namespace meshemd
