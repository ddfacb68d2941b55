// Wavefront OBJ: "v x y z [w]" and "f a b c ..." with a, a/t, a//n, a/t/n and negative
// (relative) indices. Everything else (vt, vn, g, o, s, usemtl, mtllib, l) is ignored.
#include <cmath>

#include "formats.h"
#include "meshemd/errors.h"

namespace meshemd::io_detail {

PolygonSoup read_obj(const std::string& path) {
  const std::string text = read_whole_file(path);
  TextScanner sc(text, path);
  PolygonSoup soup;
  std::string_view line;
  while (sc.next_line(line)) {
    std::string_view tag = next_token(line);
    if (tag == "v") {
      double p[3];
      for (double& c : p)
        if (const std::string_view t = next_token(line); !parse_double(t, c) || !std::isfinite(c))
          sc.fail("bad vertex coordinate '" + std::string(t.substr(0, 32)) + "'");
      soup.add_vertex(p[0], p[1], p[2]);
    } else if (tag == "f") {
      const long long nv = static_cast<long long>(soup.num_vertices());
      int count = 0;
      for (std::string_view tok = next_token(line); !tok.empty(); tok = next_token(line)) {
        const size_t slash = tok.find('/');
        long long v = 0;
        if (!parse_int(tok.substr(0, slash), v) || v == 0) sc.fail("bad face index '" + std::string(tok) + "'");
        soup.face_indices.push_back(v > 0 ? v - 1 : nv + v);
        ++count;
      }
      if (count == 0) sc.fail("face without indices");
      soup.end_face();
    }
  }
  return soup;
}

void write_obj(std::ostream& out, const Mesh& mesh) {
  std::string buf = "# written by meshemd\n";
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    buf += "v";
    for (int k = 0; k < 3; ++k) {
      buf += ' ';
      put_double(buf, mesh.V(i, k));
    }
    buf += '\n';
    flush_if_large(out, buf);
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    buf += "f " + std::to_string(mesh.F(f, 0) + 1) + " " + std::to_string(mesh.F(f, 1) + 1) + " " +
           std::to_string(mesh.F(f, 2) + 1) + "\n";
    flush_if_large(out, buf);
  }
  flush_if_large(out, buf, 0);
}

}  // namespace meshemd::io_detail
