#include "meshemd/io/vertex_list.h"

#include <fstream>
#include <sstream>

#include "meshemd/errors.h"
#include "meshemd/io/atomic_file.h"
#include "meshemd/io/mesh_io.h"

namespace meshemd {

std::vector<int> read_vertex_list(const std::string& path) {
  require_regular_file(path);
  std::ifstream in(path);
  if (!in) throw IOError(path + ": cannot open vertex list");
  std::vector<int> v;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (const size_t h = line.find('#'); h != std::string::npos) line.resize(h);
    std::istringstream ss(line);
    std::string tok;
    while (ss >> tok) {
      size_t used = 0;
      long long x = -1;
      try {
        x = std::stoll(tok, &used);
      } catch (...) {
        used = 0;
      }
      if (used != tok.size() || x < 0 || x > 2147483647LL)
        throw IOError(path + ":" + std::to_string(lineno) + ": '" + tok + "' is not a vertex index");
      v.push_back(static_cast<int>(x));
    }
  }
  return v;
}

void write_vertex_list(const std::string& path, const std::vector<int>& vertices) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# feature vertices (0-based), one per line\n";
    for (int v : vertices) out << v << '\n';
  });
}

}  // namespace meshemd
