#pragma once
/// \file colormap.h
/// Colours for scalar fields, so that a viewer such as MeshLab shows a field at once.
#include <Eigen/Core>
#include <array>
#include <vector>

namespace meshemd {

/// Diverging blue-white-red (Moreland's "cool to warm") colours, symmetric around 0: 0 is
/// light grey, ±range saturate, with range the 98th percentile of |values| (robust to spikes).
std::vector<std::array<unsigned char, 3>> coolwarm_colors(const Eigen::VectorXd& values);
/// The range coolwarm_colors() saturates at: the 98th percentile of |values| (0 for none).
double coolwarm_range(const Eigen::VectorXd& values);

/// The colour of one value t in [-1, 1].
std::array<unsigned char, 3> coolwarm(double t);

}  // namespace meshemd
