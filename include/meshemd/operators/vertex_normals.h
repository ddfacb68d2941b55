#pragma once
/// \file vertex_normals.h
#include <Eigen/Core>

#include "meshemd/mesh.h"

namespace meshemd {

/// #V by 3 unit vertex normals, area-weighted: the normalised sum of the (unnormalised) face
/// normals (b - a) x (c - a) of the incident faces, so they follow the face winding
/// (counter-clockwise = outward). A vertex with no faces, or whose sum vanishes, gets 0.
Eigen::MatrixXd vertex_normals(const Mesh& mesh);

/// #F by 3 unit face normals (0 for zero-area faces).
Eigen::MatrixXd face_normals(const Mesh& mesh);

}  // namespace meshemd
