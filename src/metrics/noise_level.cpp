#include "meshemd/metrics/noise_level.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "meshemd/errors.h"
#include "meshemd/operators/kring.h"
#include "meshemd/operators/topology.h"
#include "util/parallel.h"

namespace meshemd {

std::string NoiseLevelOptions::validate() const {
  if (fit_rings < 1 || fit_rings > 4) return "noise level fit_rings must be from 1 to 4";
  if (patch_rings < 0 || patch_rings > 4) return "noise level patch_rings must be from 0 to 4";
  if (!(quantile > 0 && quantile < 1)) return "noise level quantile must be in (0, 1)";
  if (!(calibration > 0) || !std::isfinite(calibration)) return "noise level calibration must be a finite number > 0";
  return {};
}

namespace {

// The least-squares fit of z over the rows a(x, y) (K coefficients, the constant last), from its
// normal equations with the columns scaled to unit norm (so that the conditioning test reflects
// the geometry): the prediction at the origin and its leverage, or false if the fit is singular.
template <int K>
bool fit_at_origin(const std::vector<Eigen::Vector3d>& P, const Eigen::Vector3d& t1, const Eigen::Vector3d& t2,
                   const Eigen::Vector3d& n, double& prediction, double& leverage) {
  using Vec = Eigen::Matrix<double, K, 1>;
  using Mat = Eigen::Matrix<double, K, K>;
  Mat G = Mat::Zero();
  Vec b = Vec::Zero();
  for (const auto& p : P) {
    const double x = p.dot(t1), y = p.dot(t2), z = p.dot(n);
    Vec a;
    if constexpr (K == 6)
      a << x * x, x * y, y * y, x, y, 1.0;
    else
      a << x, y, 1.0;
    G.noalias() += a * a.transpose();
    b += z * a;
  }
  const Vec d = G.diagonal().cwiseSqrt();
  if (!(d.minCoeff() > 0)) return false;
  const Vec di = d.cwiseInverse();
  const Mat Gs = di.asDiagonal() * G * di.asDiagonal();
  const Eigen::LDLT<Mat> ldlt(Gs);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-10 * ldlt.vectorD().maxCoeff())) return false;
  const Vec coef = di.asDiagonal() * ldlt.solve(di.asDiagonal() * b);
  Vec e = Vec::Zero();
  e[K - 1] = 1.0;
  prediction = coef[K - 1];
  leverage = ldlt.solve(e)[K - 1] * di[K - 1] * di[K - 1];
  return std::isfinite(prediction) && leverage >= 0;
}

// Leave-one-out prediction error of v_i from its neighbours P (relative to v_i), scaled to unit
// variance under noise: NaN when the neighbours cannot carry a fit. A quadric height field
// z = a x^2 + b xy + c y^2 + d x + e y + f over the neighbours' principal plane with 9 or more
// neighbours, a plane below.
double prediction_error(const std::vector<Eigen::Vector3d>& P) {
  const auto m = static_cast<int>(P.size());
  if (m < 6) return std::nan("");
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : P) c += p;
  c /= m;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : P) C.noalias() += (p - c) * (p - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  const Eigen::Vector3d n = es.eigenvectors().col(0), t1 = es.eigenvectors().col(1), t2 = es.eigenvectors().col(2);
  double f = 0, h = 0;
  const bool ok = m >= 9 ? fit_at_origin<6>(P, t1, t2, n, f, h) : fit_at_origin<3>(P, t1, t2, n, f, h);
  if (!ok) return std::nan("");
  return f / std::sqrt(1.0 + h);
}

}  // namespace

NoiseLevel estimate_noise_level(const Mesh& mesh, const NoiseLevelOptions& o) {
  if (const std::string why = o.validate(); !why.empty()) throw InvalidInput(why);
  validate_mesh(mesh);
  return estimate_noise_level(mesh, build_topology(mesh), o);
}

NoiseLevel estimate_noise_level(const Mesh& mesh, const MeshTopology& topo, const NoiseLevelOptions& o) {
  if (const std::string why = o.validate(); !why.empty()) throw InvalidInput(why);
  if (topo.num_vertices != mesh.num_vertices())
    throw InvalidInput("estimate_noise_level: the topology is of another mesh");
  const int n = mesh.num_vertices();
  NoiseLevel out;
  out.mean_edge = mean_edge_length(mesh, topo);
  if (n == 0 || !(out.mean_edge > 0)) return out;
  std::vector<double> r(static_cast<size_t>(n));
  parallel_chunks(
      n,
      [&](std::int64_t i0, std::int64_t i1) {
        KRingCollector rings(topo);
        std::vector<Eigen::Vector3d> P;
        for (auto i = static_cast<int>(i0); i < static_cast<int>(i1); ++i) {
          P.clear();
          const Eigen::Vector3d vi = mesh.V.row(i).transpose();
          for (int j : rings.collect(i, o.fit_rings)) P.emplace_back((mesh.V.row(j).transpose() - vi) / out.mean_edge);
          r[static_cast<size_t>(i)] = prediction_error(P);
        }
      },
      0, 512);
  std::vector<double> level(static_cast<size_t>(n), std::nan(""));
  parallel_chunks(
      n,
      [&](std::int64_t i0, std::int64_t i1) {
        KRingCollector rings(topo);
        for (auto i = static_cast<int>(i0); i < static_cast<int>(i1); ++i) {
          if (std::isnan(r[static_cast<size_t>(i)])) continue;
          double sum = r[static_cast<size_t>(i)] * r[static_cast<size_t>(i)];
          int count = 1;
          if (o.patch_rings > 0)
            for (int j : rings.collect(i, o.patch_rings))
              if (!std::isnan(r[static_cast<size_t>(j)])) {
                sum += r[static_cast<size_t>(j)] * r[static_cast<size_t>(j)];
                ++count;
              }
          level[static_cast<size_t>(i)] = std::sqrt(sum / count);
        }
      },
      0, 512);
  std::erase_if(level, [](double x) { return std::isnan(x); });
  out.measured = static_cast<int>(level.size());
  if (level.empty()) return out;
  auto at = [&](double q) {
    const auto k = static_cast<size_t>(std::floor(q * static_cast<double>(level.size() - 1)));
    std::nth_element(level.begin(), level.begin() + static_cast<std::ptrdiff_t>(k), level.end());
    return level[k];
  };
  out.median_level = at(0.5);
  out.sigma = at(o.quantile) / o.calibration;
  return out;
}

}  // namespace meshemd
