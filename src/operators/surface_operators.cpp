#include "meshemd/operators/surface_operators.h"

#include "meshemd/errors.h"
#include "meshemd/operators/vertex_normals.h"
#include "meshemd/operators/voronoi_areas.h"

namespace meshemd {

SurfaceOperators build_surface_operators(const Mesh& mesh, const CotanOptions& options) {
  validate_mesh(mesh);
  SurfaceOperators ops;
  ops.topology = build_topology(mesh);
  {
    Eigen::SparseMatrix<double> L = cotan_laplacian(mesh, ops.topology, options);
    ops.L.swap(L);  // (Eigen 3.4's SparseMatrix assignment copies, even from a temporary)
  }
  ops.areas = voronoi_areas(mesh, options);
  ops.normals = vertex_normals(mesh);
  ops.mean_edge_length = meshemd::mean_edge_length(mesh, ops.topology);
  ops.degenerate_triangles = count_degenerate_triangles(mesh, options);

  const MeshTopology& t = ops.topology;
  ops.boundary_slot.assign(static_cast<size_t>(mesh.num_vertices()), -1);
  for (const auto& loop : t.boundary_loops)
    for (int v : loop)
      if (ops.boundary_slot[static_cast<size_t>(v)] < 0) {
        ops.boundary_slot[static_cast<size_t>(v)] = static_cast<int>(ops.boundary_vertices.size());
        ops.boundary_vertices.push_back(v);
      }
  ops.boundary_tangents.resize(static_cast<Eigen::Index>(ops.boundary_vertices.size()), 3);
  for (size_t b = 0; b < ops.boundary_vertices.size(); ++b) {
    const int v = ops.boundary_vertices[b];
    const int prev = t.boundary_prev[static_cast<size_t>(v)], next = t.boundary_next[static_cast<size_t>(v)];
    Eigen::RowVector3d tan = Eigen::RowVector3d::Zero();
    if (prev >= 0 && next >= 0) tan = mesh.V.row(next) - mesh.V.row(prev);
    const double len = tan.norm();
    ops.boundary_tangents.row(static_cast<Eigen::Index>(b)) =
        len > 0 ? Eigen::RowVector3d(tan / len) : Eigen::RowVector3d::Zero();
  }
  return ops;
}

BoundaryRows parse_boundary_rows(const std::string& name) {
  if (name == "plain") return BoundaryRows::Plain;
  if (name == "normal-plane") return BoundaryRows::NormalPlane;
  if (name == "normal-line") return BoundaryRows::NormalLine;
  throw InvalidInput("unknown boundary rows '" + name + "' (use plain, normal-plane or normal-line)");
}

const char* boundary_rows_name(BoundaryRows rows) {
  switch (rows) {
    case BoundaryRows::Plain:
      return "plain";
    case BoundaryRows::NormalPlane:
      return "normal-plane";
    case BoundaryRows::NormalLine:
      return "normal-line";
  }
  return "?";
}

std::vector<Eigen::Matrix3d> boundary_projectors(const SurfaceOperators& ops, BoundaryRows mode) {
  std::vector<Eigen::Matrix3d> P(ops.boundary_vertices.size(), Eigen::Matrix3d::Identity());
  for (size_t b = 0; b < P.size(); ++b) {
    if (mode == BoundaryRows::NormalPlane) {
      const Eigen::Vector3d t = ops.boundary_tangents.row(static_cast<Eigen::Index>(b)).transpose();
      P[b] -= t * t.transpose();
    } else if (mode == BoundaryRows::NormalLine) {
      const Eigen::Vector3d n = ops.normals.row(ops.boundary_vertices[b]).transpose();
      P[b] = n * n.transpose();
    }
  }
  return P;
}

void project_boundary_rows(const SurfaceOperators& ops, BoundaryRows mode, Eigen::MatrixXd& rows) {
  if (mode == BoundaryRows::Plain) return;
  const std::vector<Eigen::Matrix3d> P = boundary_projectors(ops, mode);
  for (size_t b = 0; b < P.size(); ++b) {
    const int v = ops.boundary_vertices[b];
    rows.row(v) = rows.row(v) * P[b];  // P symmetric
  }
}

Eigen::MatrixXd laplacian_vectors(const SurfaceOperators& ops, const Eigen::MatrixXd& V, BoundaryRows mode) {
  Eigen::MatrixXd D = ops.L * V;
  project_boundary_rows(ops, mode, D);
  return D;
}

}  // namespace meshemd
