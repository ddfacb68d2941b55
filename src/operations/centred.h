#pragma once
// The operations work on the mesh moved to its bounding box's centre and move their results
// back: every method sees differences of coordinates, which far from the origin (an offset of
// 1e12 on a mesh of unit size) keep only the digits left over by the offset. Centred, results
// are translation-invariant to the input's own precision. A mesh further from the origin than
// 1e13 times its size keeps fewer than 3 digits of its shape in its coordinates: refused.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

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

/// The most neighbours a vertex may have for the methods that solve over k-rings (the
/// envelopes, the reconstruction): their rows at a vertex are as dense as its 2-ring, so one
/// vertex of valence v costs v^2 in the factor (valence 5,000: 0.5 GB and 4 s for a
/// decomposition; 10,000: 2 GB and 12 s; measured on a cone, docs/robustness.md). 4,096 is the
/// largest valence `generate` makes (a pole of --segments 4096).
constexpr int kMaxValence = 4096;

/// \throw InvalidInput naming the first vertex with more than kMaxValence neighbours. Linear:
/// a vertex has at most twice as many neighbours as faces, so only the vertices of more than
/// kMaxValence / 2 faces have their neighbours counted, in one pass over the faces.
inline void require_bounded_valence(const Mesh& mesh) {
  const Eigen::Index n = mesh.V.rows();
  std::vector<int> slot(static_cast<size_t>(n), 0);  // faces per vertex, then -1 or a list's index
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++slot[static_cast<size_t>(mesh.F(f, k))];
  std::vector<Eigen::Index> many;  // the vertices whose neighbours are counted
  for (Eigen::Index i = 0; i < n; ++i) {
    int& s = slot[static_cast<size_t>(i)];
    s = 2 * s > kMaxValence ? static_cast<int>(many.size()) : -1;
    if (s >= 0) many.push_back(i);
  }
  if (many.empty()) return;
  std::vector<std::vector<int>> around(many.size());  // one pass over the faces for all of them
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (const int s = slot[static_cast<size_t>(mesh.F(f, k))]; s >= 0) {
        around[static_cast<size_t>(s)].push_back(mesh.F(f, (k + 1) % 3));
        around[static_cast<size_t>(s)].push_back(mesh.F(f, (k + 2) % 3));
      }
  for (size_t s = 0; s < many.size(); ++s) {
    std::vector<int>& a = around[s];
    std::sort(a.begin(), a.end());
    const auto valence = std::unique(a.begin(), a.end()) - a.begin();
    if (valence > kMaxValence)
      throw InvalidInput("vertex " + std::to_string(many[s]) + " has " + std::to_string(valence) +
                         " neighbours, more than the " + std::to_string(kMaxValence) +
                         " the k-ring systems take (each row is as dense as its vertex's 2-ring): remesh around it");
  }
}

}  // namespace meshemd::detail
