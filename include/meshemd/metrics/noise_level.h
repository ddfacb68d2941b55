#pragma once
/// \file noise_level.h
/// How much noise a mesh carries, measured on the mesh alone (docs/denoise.md, "The noise bound").
#include <string>

#include "meshemd/mesh.h"
#include "meshemd/operators/topology.h"

namespace meshemd {

/// Each vertex is predicted from its `fit_rings`-ring (itself left out) by a least-squares
/// quadric height field over the neighbours' principal plane; the prediction error along that
/// plane's normal, divided by sqrt(1 + h) with h the prediction's leverage, has the noise's
/// standard deviation where the surface is smooth at that scale. Its root mean square over each
/// vertex's `patch_rings`-ring is a local noise level; detail and sharp features only raise it.
/// Noise spreads over the whole surface, detail does not: the estimate is the `quantile` of the
/// local levels, the smoothest patches', over the value that quantile takes under pure Gaussian
/// noise on a plane (`calibration`).
struct NoiseLevelOptions {
  int fit_rings = 2;
  int patch_rings = 2;
  double quantile = 0.1;
  /// The `quantile` of the local levels divided by σ, measured on a noisy plane (test
  /// NoiseLevel.GaussianNoiseOnAPlaneIsMeasured).
  double calibration = 0.74;
  std::string validate() const;
};

struct NoiseLevel {
  /// The estimate, in units of the mesh's mean edge length. Noise lengthens edges (by about
  /// 2K^2 of their length for isotropic noise of K edge lengths), so on a noisy mesh this is a
  /// little below K measured against the clean mesh's edges.
  double sigma = 0;
  double median_level = 0;  ///< median local level / mean edge length (noise and detail)
  double mean_edge = 0;     ///< the mean edge length
  int measured = 0;         ///< vertices with enough neighbours for a fit
};

/// \pre validate_mesh(mesh) passes (checked). Vertices with fewer than 6 neighbours in their
/// fit rings are not measured; a mesh without one measured vertex gets sigma 0.
NoiseLevel estimate_noise_level(const Mesh& mesh, const NoiseLevelOptions& options = {});
/// The same with the mesh's topology already built (build_topology(mesh), or that of a mesh with
/// the same faces).
NoiseLevel estimate_noise_level(const Mesh& mesh, const MeshTopology& topology, const NoiseLevelOptions& options = {});

}  // namespace meshemd
