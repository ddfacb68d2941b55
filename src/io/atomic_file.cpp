#include "meshemd/io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "meshemd/errors.h"

namespace meshemd {

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  if (path.find('\0') != std::string::npos) throw InvalidInput("a file name contains a NUL byte");
  static std::atomic<int> counter{0};
  // A short name in the same folder (so that the rename stays on one file system and a legal
  // output name never makes an overlong temporary one): .meshemd-PID-N.tmp.
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string tmp =
      (parent / (".meshemd-" + std::to_string(::getpid()) + "-t" + std::to_string(counter++) + ".tmp")).string();
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IOError(path + ": cannot create file (" + std::strerror(errno) + ")");
    try {
      writer(out);
      out.flush();
      if (!out) throw IOError(path + ": write failed (disk full or I/O error)");
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
  }
  // An existing file keeps its permissions (the new one is created with the umask's).
  std::error_code ec;
  const auto old = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::is_regular_file(old))
    std::filesystem::permissions(tmp, old.permissions(), std::filesystem::perm_options::replace, ec);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw IOError(path + ": cannot rename temporary file into place (" + why + ")");
  }
}

}  // namespace meshemd
