#include "decompose/context.h"

namespace meshemd {

DecompositionContext::DecompositionContext() : impl_(std::make_shared<Impl>()) {}
DecompositionContext::~DecompositionContext() = default;
DecompositionContext::DecompositionContext(const DecompositionContext&) = default;
DecompositionContext& DecompositionContext::operator=(const DecompositionContext&) = default;
bool DecompositionContext::has_analysis() const { return impl_->analysis != nullptr; }

}  // namespace meshemd
