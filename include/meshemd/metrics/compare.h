#pragma once
/// \file compare.h
/// Quality of a result against a ground truth (docs/method.md §9).
#include <Eigen/Core>
#include <vector>

#include "meshemd/mesh.h"

namespace meshemd {

/// The closest point of a surface to each of a set of points.
struct ClosestPoints {
  Eigen::VectorXi faces;      ///< the face of the reference the closest point lies on (row of its F)
  Eigen::MatrixXd points;     ///< #P by 3 closest points
  Eigen::VectorXd distances;  ///< #P distances to them
};

/// Distances from points to a triangle surface, through an AABB tree (CGAL) built once.
/// Degenerate triangles (CGAL's is_degenerate) are left out of the tree.
class SurfaceDistance {
 public:
  /// \throw InvalidInput if the reference has no non-degenerate triangle.
  explicit SurfaceDistance(const Mesh& reference);
  ~SurfaceDistance();
  SurfaceDistance(const SurfaceDistance&) = delete;
  SurfaceDistance& operator=(const SurfaceDistance&) = delete;
  /// Unsigned distance of each row of P to the reference surface.
  Eigen::VectorXd distances(const Eigen::MatrixXd& P) const;
  /// The closest point on the reference surface of each row of P, with its face.
  ClosestPoints closest_points(const Eigen::MatrixXd& P) const;

 private:
  struct Impl;
  Impl* impl_;
};

struct QualityMetrics {
  /// Ea: mean angle between corresponding face normals, over the faces whose reference normal
  /// is defined (not of zero area).
  double ea_degrees = 0;
  /// Ev: mean distance of the result's surface vertices (those of a face whose reference has a
  /// normal) to the reference surface, over its bounding-box diagonal.
  double ev = 0;
  double max_distance = 0;   ///< the largest of those distances / diag
  double flipped_faces = 0;  ///< share of faces whose normal turned by more than 90 degrees
  double diagonal = 0;       ///< bounding-box diagonal of the reference
};

/// \pre result and reference have the same faces (checked: InvalidInput otherwise).
QualityMetrics compare_meshes(const Mesh& result, const Mesh& reference);

/// How well a result keeps the reference's sharp edges and corners. A sharp edge is an interior
/// edge of the reference whose two face normals differ by more than `degrees`; a corner a
/// vertex on at least three sharp edges. The turn of an edge is the angle between its two face
/// normals (the exterior dihedral angle: 70.53 degrees at an octahedron's edges).
struct SharpFeatureFidelity {
  int edges = 0;                ///< sharp edges of the reference
  double reference_turn = 0;    ///< mean turn at them on the reference (degrees)
  double result_turn = 0;       ///< mean turn at the same edges on the result (degrees)
  double turn_error = 0;        ///< mean |result - reference turn| over them (degrees)
  int corners = 0;              ///< corners of the reference
  double corner_distance = 0;   ///< mean distance of the result's corners to the reference's / mean edge length
  double reference_defect = 0;  ///< mean angle defect 2 pi - sum of angles at the corners (degrees)
  double result_defect = 0;     ///< the same on the result
};
/// \pre result and reference have the same faces (checked: InvalidInput otherwise).
SharpFeatureFidelity compare_sharp_features(const Mesh& result, const Mesh& reference, double degrees = 30.0);

struct FeatureScores {
  double precision = 0, recall = 0;
  int true_positives = 0, detected = 0, reference = 0;
};
FeatureScores compare_features(const std::vector<int>& detected, const std::vector<int>& reference);

}  // namespace meshemd
