#pragma once
/// \file signal.h
/// The surface signal of the paper (§3, Eq. 4): the measure of mean curvature.
#include <Eigen/Core>

#include "meshemd/operators/surface_operators.h"

namespace meshemd {

struct SignalOptions {
  /// Boundary rows of the Laplacian: by default the boundary vertex and its 1-ring are
  /// projected onto the normal plane of the boundary curve before Eq. 1 (paper §3; docs/method.md §2).
  BoundaryRows boundary_rows = BoundaryRows::NormalPlane;
};

/// s_i = Delta(v_i) . n_i with Delta the cotan Laplacian vector (Eq. 1-2, '+' sign) and n_i the
/// unit area-weighted vertex normal of `ops`; V must be the positions `ops` was built from (outward for
/// counter-clockwise faces). Sign convention: on a sphere of radius r with outward normals, s_i ≈ -4 A_i / r, i.e. s is
/// negative where the surface is convex and positive where it is concave. Units: length
/// (s scales with the mesh); rotation- and translation-invariant.
Eigen::VectorXd mean_curvature_signal(const SurfaceOperators& ops, const Eigen::MatrixXd& V,
                                      const SignalOptions& options = {});

}  // namespace meshemd
