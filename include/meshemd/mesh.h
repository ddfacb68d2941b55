#pragma once
/// \file mesh.h
/// The working currency of the library: a triangle mesh as plain V,F matrices.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace meshemd {

/// A triangle mesh. Faces are counter-clockwise seen from outside, so that the vertex normals
/// built from the face winding point outwards.
struct Mesh {
  Eigen::MatrixXd V;  ///< #V by 3 vertex positions
  Eigen::MatrixXi F;  ///< #F by 3 vertex indices (0-based)

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
};

/// The scales accepted: |coordinates| at most kMaxCoordinate and a bounding-box diagonal of at
/// least kMinDiagonal, so that squared lengths, areas and their products (cotangent weights, Gram
/// products, squared distances) neither overflow nor underflow. Every physical unit fits.
constexpr double kMaxCoordinate = 1e50;
constexpr double kMinDiagonal = 1e-50;

/// Checks shapes, index ranges, finiteness and the scale (kMaxCoordinate, kMinDiagonal).
/// \throw InvalidInput with a message that names the first problem found.
void validate_mesh(const Mesh& mesh);

/// Mean length of the mesh's edges (each undirected edge counted once).
double mean_edge_length(const Mesh& mesh);

/// Length of the diagonal of the axis-aligned bounding box.
double bounding_box_diagonal(const Eigen::MatrixXd& V);

}  // namespace meshemd
