#pragma once
/// \file surface_operators.h
/// Everything the signal, the reconstruction and the decompositions need from a mesh,
/// computed once: topology, cotan Laplacian, mixed areas, normals and boundary tangents.
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <string>
#include <vector>

#include "meshemd/mesh.h"
#include "meshemd/operators/cotan_laplacian.h"
#include "meshemd/operators/topology.h"

namespace meshemd {

struct SurfaceOperators {
  MeshTopology topology;
  Eigen::SparseMatrix<double> L;  ///< cotan Laplacian, (L V)_i = sum_j w_ij (v_j - v_i)
  Eigen::VectorXd areas;          ///< mixed Voronoi areas A_i
  Eigen::MatrixXd normals;        ///< #V by 3 unit area-weighted vertex normals n_i
  double mean_edge_length = 0;
  int degenerate_triangles = 0;  ///< faces skipped by the cotan guard

  /// Boundary vertices (in loop order) and, per boundary vertex, the unit tangent
  /// t_i = normalize(v_next - v_prev) of its boundary loop (docs/method.md §2).
  std::vector<int> boundary_vertices;
  Eigen::MatrixXd boundary_tangents;  ///< #B by 3
  std::vector<int> boundary_slot;     ///< per vertex: row in boundary_tangents, or -1
};

/// \throw InvalidInput if the mesh fails validate_mesh.
SurfaceOperators build_surface_operators(const Mesh& mesh, const CotanOptions& options = {});

/// How the Laplacian rows of boundary vertices are formed (paper §3, last paragraph).
enum class BoundaryRows {
  /// Plain cotan rows (the missing outer faces leave a large tangential component).
  Plain,
  /// docs/method.md §2 (default): the boundary vertex and its 1-ring are projected onto the normal plane
  /// of the boundary curve, the plane through v_i orthogonal to t_i. On the Laplacian vector
  /// this is P_i = I - t_i t_i^T: sum_j w_ij (P v_j - P v_i) = P sum_j w_ij (v_j - v_i), the
  /// plane passing through v_i so that the affine offset cancels. Removes the component along
  /// the boundary; the inward (conormal) component stays.
  NormalPlane,
  /// Keeps only the component along the vertex normal, P_i = n_i n_i^T: the reading of the
  /// paper's remark that the projected vector "is parallel to the normal". An alternative,
  /// measured in docs/reconstruction.md.
  NormalLine,
};

/// "plain", "normal-plane", "normal-line". \throw InvalidInput for other names.
BoundaryRows parse_boundary_rows(const std::string& name);
const char* boundary_rows_name(BoundaryRows rows);

/// The 3x3 projector P_i of each boundary vertex (order of ops.boundary_vertices).
std::vector<Eigen::Matrix3d> boundary_projectors(const SurfaceOperators& ops, BoundaryRows mode);

/// rows_i <- P_i rows_i for each boundary vertex i of the #V by 3 matrix `rows`.
void project_boundary_rows(const SurfaceOperators& ops, BoundaryRows mode, Eigen::MatrixXd& rows);

/// #V by 3 Laplacian vectors Delta(v_i) = P_i (L V)_i of positions V.
Eigen::MatrixXd laplacian_vectors(const SurfaceOperators& ops, const Eigen::MatrixXd& V,
                                  BoundaryRows mode = BoundaryRows::NormalPlane);

}  // namespace meshemd
