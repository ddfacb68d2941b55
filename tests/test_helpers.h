#pragma once
#include <string>

#include "meshemd/meshemd.h"

namespace meshemd::test {

/// Path of a mesh of CGAL's data set (installed by scripts/setup.sh into data/cgal/meshes).
/// Fails the test (throws) if the data set is missing: tests never skip silently.
std::string data_path(const std::string& name);
Mesh load(const std::string& name);
/// A fresh path in the test build's temporary folder.
std::string tmp_path(const std::string& name);
/// Random proper rotation (seeded).
Eigen::Matrix3d random_rotation(unsigned seed);
/// Two meshes in one (b's indices shifted), b translated by `offset` in x, y and z.
Mesh disjoint_union(const Mesh& a, const Mesh& b, double offset);
/// Moves every vertex by a uniform random offset of at most `amount` in each coordinate.
Mesh jitter(const Mesh& m, double amount, unsigned seed, bool keep_z = false);

}  // namespace meshemd::test
