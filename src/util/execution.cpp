#include "util/execution.h"

#include "meshemd/errors.h"
#include "meshemd/util/diagnostics.h"

namespace meshemd::detail {

namespace {
const ExecutionPolicy kDefault{};
thread_local const ExecutionPolicy* current_policy = nullptr;  // the installed policy, or null
}  // namespace

const ExecutionPolicy& execution() { return current_policy ? *current_policy : kDefault; }

void warn(const std::string& message) {
  if (Diagnostics* d = execution().diagnostics) d->warn(message);
}

ExecutionScope::ExecutionScope(const ExecutionPolicy& policy, bool inherit) : previous_(current_policy) {
  if (current_policy && !inherit) return;
  if (const std::string why = policy.validate(); !why.empty()) throw InvalidInput(why);
  policy_ = policy;
  current_policy = &policy_;
  installed_ = true;
}

ExecutionScope::~ExecutionScope() {
  if (installed_) current_policy = previous_;
}

}  // namespace meshemd::detail

namespace meshemd {
void Diagnostics::warn(const std::string& message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [m, count] : warnings_)
    if (m == message) {
      ++count;
      return;
    }
  warnings_.emplace_back(message, 1);
}

std::vector<std::string> Diagnostics::warnings() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [m, count] : warnings_) out.push_back(count > 1 ? m + " (" + std::to_string(count) + " times)" : m);
  return out;
}

ScopedExecutionPolicy::ScopedExecutionPolicy(const ExecutionPolicy& policy)
    : previous_(detail::current_policy), policy_(policy) {
  if (const std::string why = policy.validate(); !why.empty()) throw InvalidInput(why);
  detail::current_policy = &policy_;
}

std::string ExecutionPolicy::validate() const {
  if (threads < 0 || threads > 1024)
    return "execution.threads must be from 0 (the hardware's) to 1024, not " + std::to_string(threads);
  return {};
}
ScopedExecutionPolicy::~ScopedExecutionPolicy() { detail::current_policy = previous_; }
}  // namespace meshemd
