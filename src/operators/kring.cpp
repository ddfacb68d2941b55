#include "meshemd/operators/kring.h"

#include <algorithm>

namespace meshemd {

KRingCollector::KRingCollector(const MeshTopology& topology)
    : topo_(topology), stamp_(static_cast<size_t>(topology.num_vertices), 0) {}

const std::vector<int>& KRingCollector::collect(int vertex, int k) {
  if (++current_ == 0) {  // wrapped around: reset the stamps
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    current_ = 1;
  }
  ring_.clear();
  stamp_[static_cast<size_t>(vertex)] = current_;
  if (k < 1) return ring_;
  for (int w : topo_.neighbors(vertex))
    if (stamp_[static_cast<size_t>(w)] != current_) {
      stamp_[static_cast<size_t>(w)] = current_;
      ring_.push_back(w);
    }
  size_t begin = 0;
  for (int level = 1; level < k && begin < ring_.size(); ++level) {
    const size_t end = ring_.size();
    for (size_t q = begin; q < end; ++q)
      for (int w : topo_.neighbors(ring_[q]))
        if (stamp_[static_cast<size_t>(w)] != current_) {
          stamp_[static_cast<size_t>(w)] = current_;
          ring_.push_back(w);
        }
    begin = end;
  }
  return ring_;
}

}  // namespace meshemd
