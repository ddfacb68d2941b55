#pragma once
/// \file errors.h
/// The exceptions thrown by the library. The CLI catches them, prints one line and exits non-zero.
#include <stdexcept>
#include <string>

namespace meshemd {

/// Input data that the algorithm cannot accept (bad indices, wrong sizes, bad options).
class InvalidInput : public std::invalid_argument {
 public:
  explicit InvalidInput(const std::string& what) : std::invalid_argument(what) {}
};

/// A bad argument: which parameter, and what is wrong with it ("must be a number > 0, not
/// 'abc'"). what() is "name: problem"; front ends put their own spelling of the name first.
class InvalidArgument : public InvalidInput {
 public:
  InvalidArgument(std::string parameter, std::string problem)
      : InvalidInput(parameter + ": " + problem), parameter_(std::move(parameter)), problem_(std::move(problem)) {}
  const std::string& parameter() const { return parameter_; }
  const std::string& problem() const { return problem_; }
  /// The message with the parameter spelled as a front end spells it ("--noise-factor must be
  /// a number > 0, not 'x'").
  std::string spelled(const std::string& spelling) const {
    const bool sentence = problem_.rfind("must", 0) == 0 || problem_.rfind("is ", 0) == 0;
    return spelling + (sentence ? " " : ": ") + problem_;
  }

 private:
  std::string parameter_, problem_;
};

/// A file could not be read or written. The message names the file and the problem.
class IOError : public std::runtime_error {
 public:
  explicit IOError(const std::string& what) : std::runtime_error(what) {}
};

/// A linear solver failed (factorisation not positive definite, non-finite result, ...).
class SolverError : public std::runtime_error {
 public:
  explicit SolverError(const std::string& what) : std::runtime_error(what) {}
};

/// A computation would need more memory than the execution policy allows
/// (ExecutionPolicy::max_factor_bytes); refused before the memory is allocated.
class ResourceError : public std::runtime_error {
 public:
  explicit ResourceError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace meshemd
