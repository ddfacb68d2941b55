#pragma once
// Internal: the per-format readers produce a polygon soup; mesh_io.cpp turns it into a Mesh.
#include <algorithm>
#include <charconv>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "meshemd/io/mesh_io.h"

namespace meshemd::io_detail {

struct PolygonSoup {
  std::vector<double> xyz;           // 3 per vertex
  std::vector<int> face_offsets{0};  // CSR offsets into face_indices
  std::vector<long long> face_indices;
  std::vector<ScalarField> fields;
  bool binary = false;
  int welded_vertices = 0;
  std::vector<std::string> warnings;  // repairs the reader made

  size_t num_vertices() const { return xyz.size() / 3; }
  void add_vertex(double x, double y, double z) {
    xyz.push_back(x);
    xyz.push_back(y);
    xyz.push_back(z);
  }
  void end_face() { face_offsets.push_back(static_cast<int>(face_indices.size())); }
};

std::string read_whole_file(const std::string& path);

PolygonSoup read_off(const std::string& path);
PolygonSoup read_obj(const std::string& path);
PolygonSoup read_ply(const std::string& path);
PolygonSoup read_stl(const std::string& path);

void write_off(std::ostream& out, const Mesh& mesh);
void write_obj(std::ostream& out, const Mesh& mesh);
void write_ply(std::ostream& out, const Mesh& mesh, const WriteOptions& options);
void write_stl(std::ostream& out, const Mesh& mesh, bool binary);

// Shortest decimal form that reads back to the same double.
inline void put_double(std::string& buf, double v) {
  char tmp[32];
  auto r = std::to_chars(tmp, tmp + sizeof(tmp), v);
  buf.append(tmp, r.ptr);
}

// Writes `buf` out once it holds more than `threshold` bytes (0: always) and clears it.
inline void flush_if_large(std::ostream& out, std::string& buf, size_t threshold = 1 << 20) {
  if (buf.size() <= threshold && threshold != 0) return;
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  buf.clear();
}

// Line-oriented text scanning with line numbers, for error messages.
class TextScanner {
 public:
  TextScanner(std::string_view text, std::string path) : text_(text), path_(std::move(path)) {}
  // Next line with comments ('#' to end of line) removed; false at end of file.
  bool next_line(std::string_view& line, bool strip_comments = true);
  int line_number() const { return line_; }
  // Offset just past the last line returned.
  size_t position() const { return std::min(pos_, text_.size()); }
  [[noreturn]] void fail(const std::string& what) const;
  const std::string& path() const { return path_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 0;
  std::string path_;
};

// Splits off the next whitespace-separated token of `line`; empty at the end.
std::string_view next_token(std::string_view& line);
bool parse_double(std::string_view token, double& value);
bool parse_int(std::string_view token, long long& value);

}  // namespace meshemd::io_detail
