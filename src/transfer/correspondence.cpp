// Closest-point correspondence (the AABB tree of metrics/compare.cpp), barycentric
// interpolation, and the misfit of two surfaces (docs/transfer.md).
#include "meshemd/transfer/correspondence.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "meshemd/errors.h"
#include "meshemd/operators/vertex_normals.h"

namespace meshemd {
namespace {

// Barycentric weights of q (a point of the triangle abc, up to round-off), clamped to the
// triangle and summing to 1.
Eigen::RowVector3d barycentric(const Eigen::RowVector3d& a, const Eigen::RowVector3d& b, const Eigen::RowVector3d& c,
                               const Eigen::RowVector3d& q) {
  const Eigen::RowVector3d e0 = b - a, e1 = c - a, e2 = q - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = e2.dot(e0), d21 = e2.dot(e1);
  const double denominator = d00 * d11 - d01 * d01;
  if (!(denominator > 0)) return {1, 0, 0};  // degenerate faces are not in the tree; a guard
  Eigen::RowVector3d w;
  w[1] = (d11 * d20 - d01 * d21) / denominator;
  w[2] = (d00 * d21 - d01 * d20) / denominator;
  w[0] = 1 - w[1] - w[2];
  w = w.cwiseMax(0.0);
  return w / w.sum();
}

std::string percent(double share) {
  std::ostringstream s;
  s << std::setprecision(3) << 100 * share << "%";
  return s.str();
}

std::string number(double x) {
  std::ostringstream s;
  s << std::setprecision(3) << x;
  return s.str();
}

// "the largest", "the median", "the 99th percentile", "the 99.9th percentile", "the 1st ..."
std::string quantile_name(double q) {
  if (q == 1) return "the largest";
  if (q == 0.5) return "the median";
  const std::string p = number(100 * q);
  const bool teen = p.size() >= 2 && p[p.size() - 2] == '1';
  const char* suffix = teen || p.find('.') != std::string::npos ? "th"
                       : p.back() == '1'                        ? "st"
                       : p.back() == '2'                        ? "nd"
                       : p.back() == '3'                        ? "rd"
                                                                : "th";
  return "the " + p + suffix + " percentile";
}

}  // namespace

SurfaceCorrespondence surface_correspondence(const Mesh& source, const SurfaceDistance& tree,
                                             const Eigen::MatrixXd& points) {
  const ClosestPoints closest = tree.closest_points(points);
  SurfaceCorrespondence c;
  c.faces = closest.faces;
  c.distances = closest.distances;
  c.corners.resize(points.rows(), 3);
  c.weights.resize(points.rows(), 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::RowVector3i f = source.F.row(c.faces[i]);
    c.corners.row(i) = f;
    c.weights.row(i) = barycentric(source.V.row(f[0]), source.V.row(f[1]), source.V.row(f[2]), closest.points.row(i));
  }
  return c;
}

SurfaceCorrespondence surface_correspondence(const Mesh& source, const Eigen::MatrixXd& points) {
  validate_mesh(source);
  const SurfaceDistance tree(source);
  return surface_correspondence(source, tree, points);
}

Eigen::MatrixXd interpolate_columns(const SurfaceCorrespondence& c, const Eigen::MatrixXd& values) {
  if (c.corners.size() > 0 && c.corners.maxCoeff() >= values.rows())
    throw InvalidInput("interpolate: " + std::to_string(values.rows()) + " values for a source with vertex " +
                       std::to_string(c.corners.maxCoeff()));
  Eigen::MatrixXd out(c.corners.rows(), values.cols());
  for (Eigen::Index i = 0; i < c.corners.rows(); ++i)
    out.row(i) = c.weights(i, 0) * values.row(c.corners(i, 0)) + c.weights(i, 1) * values.row(c.corners(i, 1)) +
                 c.weights(i, 2) * values.row(c.corners(i, 2));
  return out;
}

Eigen::VectorXd interpolate(const SurfaceCorrespondence& c, const Eigen::VectorXd& values) {
  return interpolate_columns(c, values).col(0);
}

std::string MisfitOptions::validate() const {
  if (!(max_distance >= 0) || !std::isfinite(max_distance)) return "max_distance must be a finite number >= 0";
  if (!(quantile > 0 && quantile <= 1)) return "quantile must be in (0, 1]";
  if (!(opposed_degrees >= 0 && opposed_degrees <= 180)) return "opposed_degrees must be from 0 to 180";
  if (!(max_opposed_share >= 0 && max_opposed_share <= 1)) return "max_opposed_share must be from 0 to 1";
  return {};
}

MisfitReport measure_misfit(const Eigen::VectorXd& distances, const Eigen::MatrixXd& target_normals,
                            const Eigen::MatrixXd& reference_normals, double diagonal, const MisfitOptions& options,
                            const std::string& reference_name) {
  if (const std::string why = options.validate(); !why.empty()) throw InvalidInput(why);
  const Eigen::Index n = distances.size();
  if (target_normals.rows() != n || reference_normals.rows() != n || target_normals.cols() != 3 ||
      reference_normals.cols() != 3)
    throw InvalidInput("measure_misfit: " + std::to_string(n) + " distances but " +
                       std::to_string(target_normals.rows()) + " and " + std::to_string(reference_normals.rows()) +
                       " normals (n by 3 each)");
  if (!(diagonal > 0)) throw InvalidInput("measure_misfit: the diagonal must be > 0");
  MisfitReport r;
  r.quantile = options.quantile;
  r.diagonal = diagonal;
  if (n == 0) return r;
  const Eigen::VectorXd d = distances / diagonal;
  r.mean_distance = d.mean();
  r.max_distance = d.maxCoeff();
  std::vector<double> sorted(d.data(), d.data() + n);
  const auto k = std::clamp<std::ptrdiff_t>(
      static_cast<std::ptrdiff_t>(std::ceil(options.quantile * static_cast<double>(n))) - 1, 0, n - 1);
  std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
  r.quantile_distance = sorted[static_cast<size_t>(k)];

  const double opposed_cos = std::cos(options.opposed_degrees * std::numbers::pi / 180);
  Eigen::Index opposed = 0, compared = 0;
  double angles = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double nt = target_normals.row(i).norm(), nr = reference_normals.row(i).norm();
    if (nt == 0 || nr == 0) continue;  // a vertex without faces, a zero-area face: no direction
    const double cosine = std::clamp(target_normals.row(i).dot(reference_normals.row(i)) / (nt * nr), -1.0, 1.0);
    angles += std::acos(cosine) * 180 / std::numbers::pi;
    ++compared;
    if (cosine < opposed_cos) ++opposed;
  }
  r.opposed_share = static_cast<double>(opposed) / static_cast<double>(n);
  r.mean_normal_degrees = compared ? angles / static_cast<double>(compared) : 0.0;

  if (r.quantile_distance > options.max_distance) {
    r.aligned = false;
    r.problem = "misfit " + number(r.quantile_distance) + " diagonals above the threshold " +
                number(options.max_distance) + " (" + quantile_name(options.quantile) +
                " of the target vertices' distances to " + reference_name + ", relative to the bounding-box diagonal " +
                number(diagonal) + "; mean " + number(r.mean_distance) + ", max " + number(r.max_distance) + ")";
  } else if (r.opposed_share > options.max_opposed_share) {
    r.aligned = false;
    r.problem = "opposed normals at " + percent(r.opposed_share) + " of the target vertices, above the threshold " +
                percent(options.max_opposed_share) + " (normals more than " + number(options.opposed_degrees) +
                " degrees from those of " + reference_name + " at their closest points)";
  }
  return r;
}

MisfitReport measure_misfit(const SurfaceCorrespondence& c, const Mesh& reference, const Mesh& target,
                            const MisfitOptions& options, const std::string& reference_name) {
  if (c.distances.size() != target.V.rows())
    throw InvalidInput("measure_misfit: a correspondence of " + std::to_string(c.distances.size()) +
                       " points for a target of " + std::to_string(target.V.rows()) + " vertices");
  const Eigen::MatrixXd faces = face_normals(reference);
  Eigen::MatrixXd at_closest(c.faces.size(), 3);
  for (Eigen::Index i = 0; i < c.faces.size(); ++i) at_closest.row(i) = faces.row(c.faces[i]);
  return measure_misfit(c.distances, vertex_normals(target), at_closest, bounding_box_diagonal(reference.V), options,
                        reference_name);
}

}  // namespace meshemd
