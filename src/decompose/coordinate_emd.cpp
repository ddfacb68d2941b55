#include "meshemd/decompose/coordinate_emd.h"

#include <algorithm>

namespace meshemd {

int CoordinateDecomposition::levels() const {
  return static_cast<int>(std::min({axis[0].imfs.size(), axis[1].imfs.size(), axis[2].imfs.size()}));
}

CoordinateDecomposition emd_coordinates(const SurfaceOperators& ops, const Eigen::MatrixXd& V,
                                        const EmdOptions& options, const EmdProgress& progress) {
  CoordinateDecomposition d;
  for (int c = 0; c < 3; ++c) d.axis[static_cast<size_t>(c)] = emd(ops, V.col(c), options, progress);
  return d;
}

Eigen::MatrixXd coordinate_residue(const CoordinateDecomposition& d, int k) {
  Eigen::MatrixXd V(d.axis[0].input.size(), 3);
  for (int c = 0; c < 3; ++c) {
    const Decomposition& a = d.axis[static_cast<size_t>(c)];
    Eigen::VectorXd r = a.input;
    for (int i = 0; i < std::min<int>(k, static_cast<int>(a.imfs.size())); ++i) r -= a.imfs[static_cast<size_t>(i)];
    V.col(c) = r;
  }
  return V;
}

}  // namespace meshemd
