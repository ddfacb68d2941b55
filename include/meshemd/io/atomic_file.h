#pragma once
/// \file atomic_file.h
/// Writes a file through a temporary in the same folder and a rename, so that a failed or
/// interrupted write never leaves a half-written file under the final name.
#include <functional>
#include <ostream>
#include <string>

namespace meshemd {

/// Calls `writer` on a binary stream for a temporary file next to `path`, then renames it to
/// `path`. \throw IOError if the file cannot be created, written or renamed (the temporary is
/// removed); exceptions from `writer` are passed on after the temporary is removed.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& writer);

}  // namespace meshemd
