#pragma once
// What DecompositionContext holds (meshemd/decompose/decomposition.h).
#include <memory>

#include "linalg/sparse_cholesky.h"
#include "meshemd/decompose/decomposition.h"

namespace meshemd {

struct DecompositionContext::Impl {
  std::shared_ptr<const SharedAnalysis> analysis;  ///< of the envelopes' 2-ring pattern, or null
};

namespace detail {
struct ContextAccess {
  static DecompositionContext::Impl& of(DecompositionContext& c) { return *c.impl_; }
  static const DecompositionContext::Impl& of(const DecompositionContext& c) { return *c.impl_; }
};
}  // namespace detail

}  // namespace meshemd
