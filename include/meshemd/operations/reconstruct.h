#pragma once
/// \file operations/reconstruct.h
/// Reconstruction from a signal as one call (the front door: `meshemd reconstruct`, Python
/// `reconstruct`): the positions whose signal is a given one (paper §5, Eq. 16-18;
/// reconstruct/reconstruct.h), with the reconstruction's parameters declared once
/// (reconstruction_parameters(), shared with decompose, filter and transfer).
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "meshemd/mesh.h"
#include "meshemd/operations/parameters.h"
#include "meshemd/reconstruct/reconstruct.h"

namespace meshemd {

/// laplacian_target, mu, nu, boundary_rows.
const std::vector<Parameter>& reconstruction_parameters();

struct ReconstructOutcome {
  Mesh mesh;  ///< the input's faces, the rebuilt positions
  ReconstructionStats stats;
  DisplacementStats displacement;  ///< of the rebuilt positions from the input's, absolute
  double mean_edge_length = 0;     ///< of the input
  /// The value of every parameter as it ran, by the names of reconstruction_parameters().
  std::vector<std::pair<std::string, std::string>> settings;
};

/// The surface of `mesh` rebuilt so that its signal is `signal` (one value per vertex).
/// \throw InvalidArgument naming the parameter for a bad argument, InvalidInput for a bad mesh
/// or signal.
ReconstructOutcome reconstruct(const Mesh& mesh, const Eigen::VectorXd& signal, const Arguments& arguments);

}  // namespace meshemd
