#pragma once
/// \file noise.h
/// Synthetic noise for evaluation (docs/method.md §9).
#include <cstdint>

#include "meshemd/mesh.h"

namespace meshemd {

struct NoiseOptions {
  double sigma = 0.1;         ///< K: standard deviation in units of the mean edge length
  std::uint64_t seed = 1;     ///< generator seed (std::mt19937_64)
  bool along_normal = false;  ///< displace along the vertex normal instead of isotropically
};

/// Zero-mean Gaussian noise: each vertex moves by N(0, (K h)^2) in each coordinate (or along
/// its normal), h the mean edge length. Deterministic for a given seed.
Mesh add_gaussian_noise(const Mesh& mesh, const NoiseOptions& options);

}  // namespace meshemd
