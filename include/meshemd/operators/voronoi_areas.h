#pragma once
/// \file voronoi_areas.h
/// Mixed Voronoi areas (Meyer, Desbrun, Schröder, Barr 2003, Fig. 4).
#include <Eigen/Core>

#include "meshemd/mesh.h"
#include "meshemd/operators/cotan_laplacian.h"

namespace meshemd {

/// #V vector A: for a non-obtuse triangle each corner gets its Voronoi share
/// (|e|^2 cot)/8 of the two adjacent edges; for an obtuse triangle the obtuse corner gets half
/// the area and the others a quarter. Degenerate triangles (CotanOptions) contribute nothing,
/// so the areas sum to the total area of the non-degenerate faces.
Eigen::VectorXd voronoi_areas(const Mesh& mesh, const CotanOptions& options = {});

}  // namespace meshemd
