#pragma once
// The operations work on the mesh moved to its bounding box's centre and move their results
// back: every method sees differences of coordinates, which far from the origin (an offset of
// 1e12 on a mesh of unit size) keep only the digits left over by the offset. Centred, results
// are translation-invariant to the input's own precision. A mesh further from the origin than
// 1e13 times its size keeps fewer than 3 digits of its shape in its coordinates: refused.
#include <Eigen/Core>
#include <cmath>
#include <sstream>

#include "meshemd/errors.h"
#include "meshemd/mesh.h"

namespace meshemd::detail {

constexpr double kMaxOffsetRatio = 1e13;

/// Positions of the centred mesh moved back by `offset` to where `input` (the positions as
/// given) lies; a coordinate the operation left as it was is the input's own, bit for bit
/// ((x - c) + c need not be x).
inline Eigen::MatrixXd moved_back(Eigen::MatrixXd V, const Eigen::MatrixXd& input, const Eigen::RowVector3d& offset) {
  const bool same_size = V.rows() == input.rows() && V.cols() == input.cols();
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (Eigen::Index k = 0; k < V.cols(); ++k)
      V(i, k) = same_size && V(i, k) == input(i, k) - offset[k] ? input(i, k) : V(i, k) + offset[k];
  return V;
}

struct Centred {
  Mesh mesh;                    ///< the input, its bounding box centred at the origin
  Eigen::RowVector3d offset{};  ///< what was subtracted (added back to the results)
};

inline Centred centred(const Mesh& mesh) {
  Centred c;
  c.mesh = mesh;
  if (mesh.V.rows() > 0) {
    c.offset = 0.5 * (mesh.V.colwise().minCoeff() + mesh.V.colwise().maxCoeff());
    if (!c.offset.allFinite()) c.offset.setZero();  // (refused by validate_mesh)
    const double size = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
    if (const double far = c.offset.norm(); size > 0 && far > kMaxOffsetRatio * size) {
      std::ostringstream o;
      o.precision(3);
      o << "the mesh lies " << far / size << " times its size from the origin: its coordinates keep fewer "
        << "than 3 significant digits of its shape (move it nearer the origin)";
      throw InvalidInput(o.str());
    }
    c.mesh.V.rowwise() -= c.offset;
  }
  return c;
}

}  // namespace meshemd::detail
