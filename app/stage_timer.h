#pragma once
// The command-line tool's progress and stage timing (not the library's: it prints nothing).
// Progress lines go to stderr only when it is a terminal and the user did not ask for quiet;
// timings are collected for the --json report either way.
#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace meshemd {

class StageTimer {
 public:
  explicit StageTimer(bool show_progress);
  /// Starts a named stage (ends the previous one) and prints "meshemd: <name> ..." if shown.
  void start(const std::string& name);
  /// Ends the current stage.
  void stop();
  /// (stage, seconds) in order.
  const std::vector<std::pair<std::string, double>>& stages() const { return stages_; }
  double total() const;
  bool showing() const { return show_; }
  /// Prints a free-form progress message if shown.
  void note(const std::string& message) const;
  /// Called with each stage's name as it starts (e.g. to name the step an error arose in).
  void on_start(std::function<void(const std::string&)> callback) { on_start_ = std::move(callback); }

 private:
  bool show_;
  std::string current_;
  std::chrono::steady_clock::time_point t0_;
  std::vector<std::pair<std::string, double>> stages_;
  std::function<void(const std::string&)> on_start_;
};

/// True if stderr is a terminal.
bool stderr_is_terminal();

}  // namespace meshemd
