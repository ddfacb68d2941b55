#pragma once
/// \file kring.h
/// k-ring neighbourhoods, one vertex at a time, in O(#V) memory whatever k is (the k-rings of
/// all vertices are never stored together). One collector per thread.
#include <vector>

#include "meshemd/operators/topology.h"

namespace meshemd {

class KRingCollector {
 public:
  explicit KRingCollector(const MeshTopology& topology);

  /// The vertices at graph distance 1..k from `vertex` (the vertex itself excluded), in BFS
  /// order. The reference stays valid until the next call.
  const std::vector<int>& collect(int vertex, int k);

 private:
  const MeshTopology& topo_;
  std::vector<unsigned> stamp_;
  unsigned current_ = 0;
  std::vector<int> ring_;
};

}  // namespace meshemd
