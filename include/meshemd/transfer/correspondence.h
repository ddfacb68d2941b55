#pragma once
/// \file correspondence.h
/// A surface correspondence between two aligned meshes of any connectivity (docs/transfer.md):
/// each target vertex is mapped to its closest point on the source surface, given as a source
/// face and barycentric weights, so that per-vertex source values can be carried to the target
/// by barycentric interpolation. How well the two surfaces fit is measured on the way.
#include <Eigen/Core>
#include <string>

#include "meshemd/mesh.h"
#include "meshemd/metrics/compare.h"

namespace meshemd {

/// For each query point (a target vertex): the closest point on the source surface.
struct SurfaceCorrespondence {
  Eigen::VectorXi faces;      ///< #P: the source face the closest point lies on
  Eigen::MatrixXi corners;    ///< #P by 3: that face's source vertices
  Eigen::MatrixXd weights;    ///< #P by 3 barycentric weights of the closest point (>= 0, sum 1)
  Eigen::VectorXd distances;  ///< #P: distance from the point to the source surface
};

/// Closest points of `points` on `source`, through `tree` (a SurfaceDistance of `source`, built
/// once for any number of queries).
SurfaceCorrespondence surface_correspondence(const Mesh& source, const SurfaceDistance& tree,
                                             const Eigen::MatrixXd& points);
/// The same with a tree built for this one query. \throw InvalidInput if `source` is not a
/// valid mesh or has no non-degenerate triangle.
SurfaceCorrespondence surface_correspondence(const Mesh& source, const Eigen::MatrixXd& points);

/// Per-vertex source values (#V_source) at the corresponded points:
/// value(p) = sum_c w_c value(corner_c). A point on a source vertex gets that vertex's value
/// (its weight is 1 to round-off). \throw InvalidInput if `values` has too few entries.
Eigen::VectorXd interpolate(const SurfaceCorrespondence& c, const Eigen::VectorXd& values);
/// The same for each column of #V_source by k values (positions, several fields).
Eigen::MatrixXd interpolate_columns(const SurfaceCorrespondence& c, const Eigen::MatrixXd& values);

/// When two meshes are taken as aligned (docs/transfer.md, "The misfit check"). Distances are
/// relative to the reference's bounding-box diagonal.
struct MisfitOptions {
  /// Largest distance allowed for the `quantile` of the target vertices (the rest may be
  /// farther: a few stray vertices do not refuse a transfer, a misplaced part does).
  double max_distance = 0.02;
  double quantile = 0.99;  ///< in (0, 1]; 1: the largest distance
  /// A target vertex whose normal is more than `opposed_degrees` from the normal of the
  /// reference face at its closest point is "opposed" (it faces the other way: inverted
  /// orientation, or the closest point is on the other side of a thin part).
  double opposed_degrees = 90;
  double max_opposed_share = 0.05;  ///< largest share of opposed target vertices allowed
  /// Empty if valid, else what is wrong.
  std::string validate() const;
};

/// How well a target fits a reference surface. Distances relative to the reference's diagonal.
struct MisfitReport {
  double diagonal = 0;             ///< the reference's bounding-box diagonal (absolute)
  double mean_distance = 0;        ///< mean target vertex distance to the reference surface
  double max_distance = 0;         ///< largest
  double quantile_distance = 0;    ///< the MisfitOptions::quantile of the distances: the misfit
  double quantile = 0;             ///< which quantile that is
  double opposed_share = 0;        ///< share of opposed target vertices (MisfitOptions::opposed_degrees)
  double mean_normal_degrees = 0;  ///< mean angle between target vertex normals and the reference faces'
  bool aligned = true;             ///< within both thresholds
  std::string problem;             ///< if not aligned: the measure and the threshold it exceeds
};

/// The misfit from per-vertex measurements: the distances of the target's vertices to a
/// reference surface, the target's vertex normals, and the reference's normals at the closest
/// points (a zero row: no direction, not compared); distances are divided by `diagonal`.
/// `reference_name` names the reference in `problem`.
/// \throw InvalidInput for invalid options, sizes that differ, or a diagonal <= 0.
MisfitReport measure_misfit(const Eigen::VectorXd& distances, const Eigen::MatrixXd& target_normals,
                            const Eigen::MatrixXd& reference_normals, double diagonal,
                            const MisfitOptions& options = {},
                            const std::string& reference_name = "the reference surface");
/// The misfit of `target` against `reference`, to which `c` corresponds the target's vertices:
/// the distances c.distances, the target's vertex normals against those of the faces c.faces,
/// the reference's diagonal.
MisfitReport measure_misfit(const SurfaceCorrespondence& c, const Mesh& reference, const Mesh& target,
                            const MisfitOptions& options = {},
                            const std::string& reference_name = "the reference surface");

}  // namespace meshemd
