#pragma once
/// \file diagnostics.h
/// Where the library notes the numerical fallbacks it took (a factorisation that was not
/// positive definite and was regularised, ...): the library never prints, so a caller that
/// wants to hear of them points ExecutionPolicy::diagnostics at one of these.
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace meshemd {

/// A thread-safe list of warnings (the library's worker threads add to their caller's). A
/// message given several times is kept once, with its count.
class Diagnostics {
 public:
  void warn(const std::string& message);
  /// In the order first given; a repeated one ends in " (N times)".
  std::vector<std::string> warnings() const;

 private:
  mutable std::mutex mutex_;
  std::vector<std::pair<std::string, int>> warnings_;
};

}  // namespace meshemd
