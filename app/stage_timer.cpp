#include "stage_timer.h"

#include <unistd.h>

#include <cstdio>

namespace meshemd {

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

StageTimer::StageTimer(bool show_progress) : show_(show_progress) {}

void StageTimer::start(const std::string& name) {
  stop();
  current_ = name;
  if (on_start_) on_start_(name);
  t0_ = std::chrono::steady_clock::now();
  if (show_) std::fprintf(stderr, "meshemd: %s ...\n", name.c_str());
}

void StageTimer::stop() {
  if (current_.empty()) return;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  stages_.emplace_back(current_, s);
  if (show_) std::fprintf(stderr, "meshemd: %s done in %.3f s\n", current_.c_str(), s);
  current_.clear();
}

double StageTimer::total() const {
  double t = 0;
  for (const auto& s : stages_) t += s.second;
  return t;
}

void StageTimer::note(const std::string& message) const {
  if (show_) std::fprintf(stderr, "meshemd: %s\n", message.c_str());
}

}  // namespace meshemd
