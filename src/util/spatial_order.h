#pragma once
/// \file spatial_order.h
/// An order of points along a space-filling (Morton, Z-order) curve, so that elements close in
/// space are close in memory. Loops that gather from neighbours (faces sharing a vertex,
/// 1-rings) run over elements in this order: a mesh's own order may scatter neighbours
/// across memory (a subdivided mesh lists its new edge vertices after the old ones, a scan
/// its points in acquisition order), and each gather then misses the caches.
#include <Eigen/Core>
#include <vector>

namespace meshemd {

/// Morton order of the rows of P (n x 3): order[p] is the row at position p. Coordinates are
/// quantised to 21 bits per axis over P's bounding cube; ties keep the rows' order. Rows
/// with a non-finite coordinate go last, in their order.
std::vector<int> morton_order(const Eigen::MatrixXd& P);

}  // namespace meshemd
