// CGAL's AABB tree gives exact point-to-triangle distances; this is the only unit that
// includes CGAL (it is heavy to compile).
#include "meshemd/metrics/compare.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "meshemd/errors.h"
#include "meshemd/operators/vertex_normals.h"

namespace meshemd {
namespace {
using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
}  // namespace

struct SurfaceDistance::Impl {
  std::vector<Triangle> triangles;
  std::vector<int> faces;  // the reference's face of each triangle
  Tree tree;
};

SurfaceDistance::SurfaceDistance(const Mesh& ref) : impl_(new Impl) {
  impl_->triangles.reserve(static_cast<size_t>(ref.num_faces()));
  auto P = [&](int v) { return K::Point_3(ref.V(v, 0), ref.V(v, 1), ref.V(v, 2)); };
  for (int f = 0; f < ref.num_faces(); ++f) {
    Triangle t(P(ref.F(f, 0)), P(ref.F(f, 1)), P(ref.F(f, 2)));
    if (t.is_degenerate()) continue;
    impl_->triangles.push_back(t);
    impl_->faces.push_back(f);
  }
  if (impl_->triangles.empty()) {
    delete impl_;
    throw InvalidInput("reference mesh has no non-degenerate triangle");
  }
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  impl_->tree.accelerate_distance_queries();
}

SurfaceDistance::~SurfaceDistance() { delete impl_; }

Eigen::VectorXd SurfaceDistance::distances(const Eigen::MatrixXd& P) const {
  Eigen::VectorXd d(P.rows());
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    d[i] = std::sqrt(impl_->tree.squared_distance(K::Point_3(P(i, 0), P(i, 1), P(i, 2))));
  return d;
}

ClosestPoints SurfaceDistance::closest_points(const Eigen::MatrixXd& P) const {
  ClosestPoints c;
  c.faces.resize(P.rows());
  c.points.resize(P.rows(), 3);
  c.distances.resize(P.rows());
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const K::Point_3 p(P(i, 0), P(i, 1), P(i, 2));
    const auto [q, id] = impl_->tree.closest_point_and_primitive(p);
    c.faces[i] = impl_->faces[static_cast<size_t>(id - impl_->triangles.begin())];
    c.points.row(i) << q.x(), q.y(), q.z();
    c.distances[i] = std::sqrt(CGAL::squared_distance(p, q));
  }
  return c;
}

QualityMetrics compare_meshes(const Mesh& result, const Mesh& reference) {
  validate_mesh(result);
  validate_mesh(reference);
  if (result.F.rows() != reference.F.rows() || result.F != reference.F)
    throw InvalidInput("result and reference must have the same faces (same connectivity)");
  QualityMetrics q;
  q.diagonal = bounding_box_diagonal(reference.V);
  const Eigen::MatrixXd Na = face_normals(result), Nb = face_normals(reference);
  double sum = 0;
  int flipped = 0;
  for (Eigen::Index f = 0; f < Na.rows(); ++f) {
    const double c = std::clamp(Na.row(f).dot(Nb.row(f)), -1.0, 1.0);
    sum += std::acos(c) * 180.0 / std::numbers::pi;
    if (c < 0) ++flipped;
  }
  q.ea_degrees = Na.rows() ? sum / static_cast<double>(Na.rows()) : 0.0;
  q.flipped_faces = Na.rows() ? static_cast<double>(flipped) / static_cast<double>(Na.rows()) : 0.0;
  const Eigen::VectorXd d = SurfaceDistance(reference).distances(result.V);
  q.ev = d.mean() / q.diagonal;
  q.max_distance = d.maxCoeff() / q.diagonal;
  return q;
}

FeatureScores compare_features(const std::vector<int>& detected, const std::vector<int>& reference) {
  std::vector<int> a = detected, b = reference;
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  std::vector<int> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  FeatureScores s;
  s.true_positives = static_cast<int>(common.size());
  s.detected = static_cast<int>(a.size());
  s.reference = static_cast<int>(b.size());
  s.precision =
      a.empty() ? (b.empty() ? 1.0 : 0.0) : static_cast<double>(common.size()) / static_cast<double>(a.size());
  s.recall = b.empty() ? 1.0 : static_cast<double>(common.size()) / static_cast<double>(b.size());
  return s;
}

}  // namespace meshemd
