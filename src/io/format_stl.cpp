// STL (ASCII and binary). Binary files go through OpenMesh's STL reader, which welds the
// triangle soup into shared vertices; we receive its raw vertex and face calls through a
// minimal importer, so non-manifold input is not rejected. STL holds 32-bit floats, so nothing
// is lost by OpenMesh's float interface there. ASCII files are parsed here, strictly (OpenMesh's
// ASCII reader takes 'nan' or a non-number as a value, a facet of 4 vertices, and a file cut
// off before 'endsolid'): every error names the line; corners are welded by exact position.
#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string_view>
#include <unordered_map>

#include "formats.h"
#include "meshemd/errors.h"

namespace meshemd::io_detail {
namespace {

using namespace OpenMesh;

// Collects vertices and faces; every other importer call is ignored.
class SoupImporter final : public IO::BaseImporter {
 public:
  explicit SoupImporter(PolygonSoup& soup) : soup_(soup) {}
  VertexHandle add_vertex(const Vec3f& p) override { return add_vertex(Vec3d(p)); }
  VertexHandle add_vertex(const Vec3d& p) override {
    soup_.add_vertex(p[0], p[1], p[2]);
    return VertexHandle(static_cast<int>(soup_.num_vertices()) - 1);
  }
  VertexHandle add_vertex() override { return add_vertex(Vec3d(0, 0, 0)); }
  FaceHandle add_face(const VHandles& v) override {
    for (auto h : v) soup_.face_indices.push_back(h.idx());
    soup_.end_face();
    ++corners_;
    return FaceHandle(static_cast<int>(soup_.face_offsets.size()) - 2);
  }
  void set_point(VertexHandle v, const Vec3f& p) override {
    for (int k = 0; k < 3; ++k) soup_.xyz[static_cast<size_t>(3 * v.idx() + k)] = p[k];
  }
  size_t n_vertices() const override { return soup_.num_vertices(); }
  size_t n_faces() const override { return soup_.face_offsets.size() - 1; }
  size_t n_edges() const override { return 0; }
  long long faces_added() const { return corners_; }

  // Ignored attributes.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const Vec3f&) override {}
  void set_normal(VertexHandle, const Vec3d&) override {}
  void set_color(VertexHandle, const Vec3uc&) override {}
  void set_color(VertexHandle, const Vec4uc&) override {}
  void set_color(VertexHandle, const Vec3f&) override {}
  void set_color(VertexHandle, const Vec4f&) override {}
  void set_texcoord(VertexHandle, const Vec2f&) override {}
  void set_status(VertexHandle, const Attributes::StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const Vec2f&) override {}
  void set_texcoord(VertexHandle, const Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const Vec3f&) override {}
  void set_status(HalfedgeHandle, const Attributes::StatusInfo&) override {}
  void set_color(EdgeHandle, const Vec3uc&) override {}
  void set_color(EdgeHandle, const Vec4uc&) override {}
  void set_color(EdgeHandle, const Vec3f&) override {}
  void set_color(EdgeHandle, const Vec4f&) override {}
  void set_status(EdgeHandle, const Attributes::StatusInfo&) override {}
  void set_normal(FaceHandle, const Vec3f&) override {}
  void set_normal(FaceHandle, const Vec3d&) override {}
  void set_color(FaceHandle, const Vec3uc&) override {}
  void set_color(FaceHandle, const Vec4uc&) override {}
  void set_color(FaceHandle, const Vec3f&) override {}
  void set_color(FaceHandle, const Vec4f&) override {}
  void set_status(FaceHandle, const Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  PolygonSoup& soup_;
  long long corners_ = 0;
};

void put_float(std::string& buf, float v) {
  char b[4];
  std::memcpy(b, &v, 4);
  buf.append(b, 4);
}

// Keywords compare case-insensitively (some exporters write FACET NORMAL).
bool keyword(std::string_view token, std::string_view word) {
  if (token.size() != word.size()) return false;
  for (size_t i = 0; i < word.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(token[i])) != word[i]) return false;
  return true;
}

struct PositionHash {
  size_t operator()(const std::array<double, 3>& p) const {
    size_t h = 0;
    for (double x : p) h = h * 1000003u ^ std::hash<double>()(x == 0.0 ? 0.0 : x);  // -0 welds with +0
    return h;
  }
};

// solid NAME / { facet normal n n n / outer loop / vertex x y z (3x) / endloop / endfacet }* /
// endsolid [NAME], one or more solids.
PolygonSoup read_ascii_stl(const std::string& path) {
  const std::string text = read_whole_file(path);
  TextScanner sc(text, path);
  PolygonSoup soup;
  std::unordered_map<std::array<double, 3>, int, PositionHash> index;
  std::string_view line;
  auto expect = [&](std::string_view a, std::string_view b, const char* what) {
    if (!sc.next_line(line, false)) sc.fail(std::string("file ends where '") + what + "' was expected (truncated?)");
    std::string_view l = line;
    if (!keyword(next_token(l), a) || (!b.empty() && !keyword(next_token(l), b)))
      sc.fail(std::string("expected '") + what + "', found '" + std::string(line.substr(0, 40)) + "'");
    return l;
  };
  auto finite_values = [&](std::string_view l, double* v, const char* what) {
    for (int k = 0; k < 3; ++k) {
      const std::string_view tok = next_token(l);
      if (!parse_double(tok, v[k]) || !std::isfinite(v[k]))
        sc.fail(std::string("bad ") + what + " value '" + std::string(tok.substr(0, 32)) + "'");
    }
    if (!next_token(l).empty()) sc.fail(std::string("more than three ") + what + " values");
  };
  if (!sc.next_line(line, false) || !keyword(next_token(line), "solid")) sc.fail("expected 'solid'");
  while (true) {
    // Inside a solid: a facet or its end.
    if (!sc.next_line(line, false)) sc.fail("file ends without 'endsolid' (truncated?)");
    std::string_view l = line;
    const std::string_view kw = next_token(l);
    if (keyword(kw, "endsolid")) {
      if (!sc.next_line(line, false)) break;  // end of file
      l = line;
      if (!keyword(next_token(l), "solid")) sc.fail("expected 'solid' or the end of the file after 'endsolid'");
      continue;
    }
    if (!keyword(kw, "facet") || !keyword(next_token(l), "normal"))
      sc.fail("expected 'facet normal' or 'endsolid', found '" + std::string(line.substr(0, 40)) + "'");
    double n[3];
    finite_values(l, n, "normal");
    expect("outer", "loop", "outer loop");
    for (int c = 0; c < 3; ++c) {
      double p[3];
      finite_values(expect("vertex", "", "vertex"), p, "vertex");
      const std::array<double, 3> key{p[0], p[1], p[2]};
      auto [it, added] = index.try_emplace(key, static_cast<int>(soup.num_vertices()));
      if (added) soup.add_vertex(p[0], p[1], p[2]);
      soup.face_indices.push_back(it->second);
    }
    if (!sc.next_line(line, false)) sc.fail("file ends where 'endloop' was expected (truncated?)");
    l = line;
    const std::string_view after = next_token(l);
    if (keyword(after, "vertex")) sc.fail("a facet with more than 3 vertices (STL facets are triangles)");
    if (!keyword(after, "endloop")) sc.fail("expected 'endloop', found '" + std::string(line.substr(0, 40)) + "'");
    expect("endfacet", "", "endfacet");
    soup.end_face();
  }
  if (soup.face_offsets.size() <= 1) throw IOError(path + ": STL file without triangles");
  soup.welded_vertices = static_cast<int>(3 * (soup.face_offsets.size() - 1) - soup.num_vertices());
  return soup;
}

}  // namespace

PolygonSoup read_stl(const std::string& path) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw IOError(path + ": cannot open file for reading");
  }
  PolygonSoup soup;
  std::string head;
  {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const auto size = static_cast<long long>(in.tellg());
    in.seekg(0);
    head.resize(84);
    in.read(head.data(), 84);
    std::uint32_t count = 0;
    if (size >= 84) std::memcpy(&count, head.data() + 80, 4);
    soup.binary = size >= 84 && size == 84 + 50LL * count;
    size_t start = 0;  // ASCII STL: "solid", in any case, after optional white space
    while (start < head.size() && std::isspace(static_cast<unsigned char>(head[start]))) ++start;
    if (!soup.binary && !keyword(std::string_view(head).substr(start, 5), "solid"))
      throw IOError(path + ": not an STL file (neither 'solid' header nor binary size)");
  }
  if (!soup.binary) return read_ascii_stl(path);
  {
    // OpenMesh welds corners through an ordered map, where a NaN coordinate matches an
    // arbitrary vertex: non-finite coordinates are refused here first.
    const std::string data = read_whole_file(path);
    for (size_t f = 0; 84 + 50 * (f + 1) <= data.size(); ++f)
      for (int k = 3; k < 12; ++k) {
        float x;
        std::memcpy(&x, data.data() + 84 + 50 * f + 4 * static_cast<size_t>(k), 4);
        if (!std::isfinite(x))
          throw IOError(path + ": facet " + std::to_string(f) + " has a non-finite vertex coordinate");
      }
  }
  omerr().disable();
  omlog().disable();
  SoupImporter importer(soup);
  IO::Options opt;
  const bool ok = IO::IOManager().read(path, importer, opt);
  omerr().enable();
  if (!ok) throw IOError(path + ": OpenMesh could not parse this STL file");
  if (soup.face_offsets.size() <= 1) throw IOError(path + ": STL file without triangles");
  soup.welded_vertices = static_cast<int>(3 * (soup.face_offsets.size() - 1) - soup.num_vertices());
  return soup;
}

void write_stl(std::ostream& out, const Mesh& mesh, bool binary) {
  std::string buf;
  auto face_normal = [&](Eigen::Index f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    return len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
  };
  if (binary) {
    buf.assign(80, '\0');
    std::memcpy(buf.data(), "meshemd binary STL", 18);
    const std::uint32_t count = static_cast<std::uint32_t>(mesh.F.rows());
    buf.append(reinterpret_cast<const char*>(&count), 4);
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      const Eigen::Vector3d n = face_normal(f);
      for (int k = 0; k < 3; ++k) put_float(buf, static_cast<float>(n[k]));
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k) put_float(buf, static_cast<float>(mesh.V(mesh.F(f, c), k)));
      buf.append(2, '\0');
      flush_if_large(out, buf);
    }
  } else {
    buf = "solid meshemd\n";
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      const Eigen::Vector3d n = face_normal(f);
      buf += "facet normal";
      for (int k = 0; k < 3; ++k) buf += ' ', put_double(buf, static_cast<float>(n[k]));
      buf += "\nouter loop\n";
      for (int c = 0; c < 3; ++c) {
        buf += "vertex";
        for (int k = 0; k < 3; ++k)
          buf += ' ', put_double(buf, static_cast<double>(static_cast<float>(mesh.V(mesh.F(f, c), k))));
        buf += '\n';
      }
      buf += "endloop\nendfacet\n";
      flush_if_large(out, buf);
    }
    buf += "endsolid meshemd\n";
  }
  flush_if_large(out, buf, 0);
}

}  // namespace meshemd::io_detail
