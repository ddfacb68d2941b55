// OFF (Object File Format): "OFF" (or COFF/NOFF/CNOFF/STOFF...), counts, vertex lines, face
// lines "k i1 ... ik [colour]". Comments start with '#'. Extra per-vertex columns are ignored.
#include <cmath>

#include "formats.h"
#include "meshemd/errors.h"

namespace meshemd::io_detail {

PolygonSoup read_off(const std::string& path) {
  const std::string text = read_whole_file(path);
  TextScanner sc(text, path);
  std::string_view line;
  if (!sc.next_line(line)) sc.fail("empty file, expected an OFF header");
  std::string_view tok = next_token(line);
  if (tok.size() < 3 || tok.substr(tok.size() - 3) != "OFF" || tok.find('4') != tok.npos || tok.find('n') != tok.npos)
    sc.fail("not an OFF file (header '" + std::string(tok) + "')");
  if (line.find_first_not_of(" \t\r") == std::string_view::npos) {
    if (!sc.next_line(line)) sc.fail("missing vertex/face counts");
  }
  long long nv = 0, nf = 0, ne = 0;
  if (!parse_int(next_token(line), nv) || !parse_int(next_token(line), nf))
    sc.fail("expected 'vertices faces edges' counts");
  (void)parse_int(next_token(line), ne);
  if (nv < 0 || nf < 0) sc.fail("negative counts");
  // A record needs at least 6 bytes: bound the reservation by the file size.
  if (static_cast<unsigned long long>(nv + nf) > text.size())
    sc.fail("counts (" + std::to_string(nv) + " vertices, " + std::to_string(nf) +
            " faces) exceed what the file can hold");
  PolygonSoup soup;
  soup.xyz.reserve(static_cast<size_t>(3 * nv));
  for (long long i = 0; i < nv; ++i) {
    if (!sc.next_line(line))
      sc.fail("file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    double p[3];
    for (double& c : p)
      if (const std::string_view t = next_token(line); !parse_double(t, c) || !std::isfinite(c))
        sc.fail("bad vertex coordinate '" + std::string(t.substr(0, 32)) + "'");
    soup.add_vertex(p[0], p[1], p[2]);
  }
  for (long long f = 0; f < nf; ++f) {
    if (!sc.next_line(line)) sc.fail("file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    long long k = 0;
    if (!parse_int(next_token(line), k) || k < 0 || k > 1000000) sc.fail("bad face size");
    for (long long j = 0; j < k; ++j) {
      long long v = 0;
      if (!parse_int(next_token(line), v)) sc.fail("bad or missing face index");
      soup.face_indices.push_back(v);
    }
    soup.end_face();
  }
  // More records than the header counts: the counts are wrong, and which lines are faces is
  // unknown.
  if (sc.next_line(line))
    sc.fail("more lines than the header's " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
            " faces (the header's counts are wrong)");
  return soup;
}

void write_off(std::ostream& out, const Mesh& mesh) {
  std::string buf = "OFF\n" + std::to_string(mesh.V.rows()) + " " + std::to_string(mesh.F.rows()) + " 0\n";
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (k) buf += ' ';
      put_double(buf, mesh.V(i, k));
    }
    buf += '\n';
    flush_if_large(out, buf);
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    buf += "3 " + std::to_string(mesh.F(f, 0)) + " " + std::to_string(mesh.F(f, 1)) + " " +
           std::to_string(mesh.F(f, 2)) + "\n";
    flush_if_large(out, buf);
  }
  flush_if_large(out, buf, 0);
}

}  // namespace meshemd::io_detail
