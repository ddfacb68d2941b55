#pragma once
/// \file vertex_update.h
/// Vertex positions fitted to target face normals (the vertex-updating stage of two-stage
/// denoising; Sun, Rosin, Martin, Langbein 2007): an addition to the paper's pipeline.
#include <Eigen/Core>

#include "meshemd/mesh.h"
#include "meshemd/operators/topology.h"

namespace meshemd {

/// `iterations` gradient steps on E(V) = sum_f sum_{(i,j) in f} (n_f . (v_j - v_i))^2, in
/// the form of Sun et al.: v_i += 1/|F(i)| sum_{f in F(i)} n_f (n_f . (c_f - v_i)), with c_f
/// the current centroid of face f and n_f the row f of `target_normals` (unit). Boundary
/// vertices move too. Each step moves a vertex only along the target normals of its faces.
void fit_vertices_to_normals(Mesh& mesh, const MeshTopology& topology, const Eigen::MatrixXd& target_normals,
                             int iterations);

}  // namespace meshemd
