#pragma once
/// \file cotan_laplacian.h
/// The cotangent Laplacian of docs/method.md §2 / paper Eq. 1-2 (with the '+' of the corrected Eq. 2).
#include <Eigen/Sparse>

#include "meshemd/mesh.h"
#include "meshemd/operators/topology.h"

namespace meshemd {

/// Guards for degenerate triangles (docs/method.md §2: never NaN/Inf).
struct CotanOptions {
  /// A triangle whose doubled area is below `degenerate_area * (longest edge)^2` contributes
  /// nothing (its angles are undefined).
  double degenerate_area = 1e-12;
  /// Each cotangent is clamped to [-max_cot, max_cot] (angles below ~0.006 degrees).
  double max_cot = 1e4;
};

/// #V by #V sparse L with L_ij = w_ij = cot(alpha_ij) + cot(beta_ij) for edges (i,j) and
/// L_ii = -sum_j w_ij, so that (L V)_i = sum_j w_ij (v_j - v_i) = Delta(v_i) (Eq. 1).
/// Symmetric and negative semidefinite on Delaunay meshes; L * 1 = 0 (to round-off).
/// On a sphere of radius r, (L V)_i ≈ -4 A_i / r n_i with n_i the outward normal (Eq. 3).
Eigen::SparseMatrix<double> cotan_laplacian(const Mesh& mesh, const CotanOptions& options = {});

/// The same matrix, bit for bit (pattern, values, explicit zeros), written column by column
/// from the vertex-face incidence on the machine's cores instead of through triplets: each
/// entry sums the same terms in the same order (faces ascending, then corners).
Eigen::SparseMatrix<double> cotan_laplacian(const Mesh& mesh, const MeshTopology& topology,
                                            const CotanOptions& options = {});

/// Number of triangles that the degenerate-area guard skips.
int count_degenerate_triangles(const Mesh& mesh, const CotanOptions& options = {});

}  // namespace meshemd
