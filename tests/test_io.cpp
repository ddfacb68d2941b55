// Mesh I/O: exact round trips for every format and encoding, PLY fields, polygon handling,
// problem reports and clear errors.
#include <gtest/gtest.h>

#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "test_helpers.h"

using namespace meshemd;
using meshemd::test::tmp_path;

namespace {

Mesh sample_mesh() {
  // Irrational-looking doubles that need all 17 digits.
  return test::jitter(icosphere(2, 1.2345678901234567), 0.01, 11);
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

void expect_same(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.V.rows(), b.V.rows());
  ASSERT_EQ(a.F.rows(), b.F.rows());
  EXPECT_TRUE((a.V.array() == b.V.array()).all()) << "vertices differ";
  EXPECT_TRUE((a.F.array() == b.F.array()).all()) << "faces differ";
}

}  // namespace

TEST(IO, RoundTripOffObjPlyExact) {
  const Mesh m = sample_mesh();
  for (const char* ext : {"off", "obj", "ply"})
    for (bool binary : {false, true}) {
      if (std::string(ext) != "ply" && binary) continue;
      const std::string p = tmp_path(std::string("rt_") + (binary ? "bin." : "asc.") + ext);
      WriteOptions o;
      o.binary = binary;
      write_mesh(p, m, o);
      const MeshFile f = read_mesh(p);
      SCOPED_TRACE(p);
      expect_same(m, f.mesh);
      EXPECT_EQ(f.report.binary, binary);
      EXPECT_EQ(f.report.unreferenced_vertices, 0);
    }
}

TEST(IO, RoundTripStlExactForFloatData) {
  // STL stores 32-bit floats: round trips are exact for float-representable data. STL has no
  // shared vertices, so the reader welds them; corners are compared face by face.
  Mesh m = sample_mesh();
  m.V = m.V.cast<float>().cast<double>();
  for (bool binary : {false, true}) {
    const std::string p = tmp_path(binary ? "rt_bin.stl" : "rt_asc.stl");
    WriteOptions o;
    o.binary = binary;
    write_mesh(p, m, o);
    const MeshFile f = read_mesh(p);
    SCOPED_TRACE(p);
    EXPECT_EQ(f.report.binary, binary);
    ASSERT_EQ(f.mesh.num_vertices(), m.num_vertices());
    ASSERT_EQ(f.mesh.num_faces(), m.num_faces());
    EXPECT_EQ(f.report.welded_vertices, 3 * m.num_faces() - m.num_vertices());
    for (int t = 0; t < m.num_faces(); ++t)
      for (int k = 0; k < 3; ++k)
        ASSERT_TRUE((f.mesh.V.row(f.mesh.F(t, k)).array() == m.V.row(m.F(t, k)).array()).all())
            << "face " << t << " corner " << k;
  }
}

TEST(IO, PlyFieldsRoundTrip) {
  const Mesh m = sample_mesh();
  Eigen::VectorXd a = Eigen::VectorXd::Random(m.num_vertices()) * 1e-7;
  Eigen::VectorXd b = Eigen::VectorXd::Random(m.num_vertices()) * 1e9;
  a[0] = -0.0;
  a[1] = 1e-300;
  for (bool binary : {false, true}) {
    const std::string p = tmp_path(binary ? "fields_bin.ply" : "fields_asc.ply");
    WriteOptions o;
    o.binary = binary;
    o.fields = {{"signal", a}, {"imf1", b}};
    o.color_field = "signal";
    write_mesh(p, m, o);
    const MeshFile f = read_mesh(p);
    expect_same(m, f.mesh);
    ASSERT_EQ(f.fields.size(), 2u);  // colours are not fields
    EXPECT_TRUE((f.field("signal").values.array() == a.array()).all());
    EXPECT_TRUE((f.field("imf1").values.array() == b.array()).all());
    EXPECT_THROW(f.field("nope"), InvalidInput);
  }
}

TEST(IO, ReadsBigEndianPlyWithFloatAndExtraElements) {
  std::string s =
      "ply\nformat binary_big_endian 1.0\ncomment test\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\nproperty short temperature\n"
      "element face 1\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  auto be32 = [&](const void* p) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (int i = 3; i >= 0; --i) s.push_back(static_cast<char>(c[i]));
  };
  const float xyz[3][3] = {{0.5f, 1, 2}, {3, -4.25f, 5}, {6, 7, 8}};
  const short temps[3] = {-2, 300, 7};
  for (int v = 0; v < 3; ++v) {
    for (float x : xyz[v]) be32(&x);
    s.push_back(static_cast<char>((temps[v] >> 8) & 0xff));
    s.push_back(static_cast<char>(temps[v] & 0xff));
  }
  s.push_back(3);
  for (int i : {0, 1, 2}) be32(&i);
  s.push_back(9);
  for (int i : {0, 1}) be32(&i);
  const std::string p = tmp_path("be.ply");
  write_text(p, s);
  const MeshFile f = read_mesh(p);
  ASSERT_EQ(f.mesh.num_vertices(), 3);
  ASSERT_EQ(f.mesh.num_faces(), 1);
  EXPECT_EQ(f.mesh.V(1, 1), -4.25);
  EXPECT_EQ(f.field("temperature").values[1], 300);
  EXPECT_EQ(f.field("temperature").values[0], -2);
}

TEST(IO, ObjPolygonsNegativeIndicesAndSlashes) {
  const std::string p = tmp_path("quad.obj");
  write_text(p,
             "# quad and triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 2 2\nvt 0 0\n"
             "vn 0 0 1\nf 1/1/1 2/1/1 3/1/1 4/1/1\nf -5//1 -4//1 -2//1\n");
  const MeshFile f = read_mesh(p);
  EXPECT_EQ(f.mesh.num_faces(), 3);
  EXPECT_EQ(f.report.polygons_triangulated, 1);
  EXPECT_EQ(f.report.unreferenced_vertices, 1);  // vertex 5 (2,2,2)
  EXPECT_EQ(f.mesh.F(2, 2), 3);
}

TEST(IO, DuplicateAndDegenerateFacesAreRemovedAndReported) {
  const std::string p = tmp_path("dups.off");
  write_text(p, "OFF\n# comment\n4 5 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 2 1\n3 0 1 3\n3 1 1 2\n4 0 1 3 0\n");
  const MeshFile f = read_mesh(p);
  EXPECT_EQ(f.report.duplicate_faces_removed, 2);  // 0 2 1, and the fan triangle 0 1 3 of the quad
  EXPECT_GE(f.report.degenerate_faces_removed, 2);
  EXPECT_EQ(f.mesh.num_faces(), 2);
}

TEST(IO, ReadsCgalFandisk) {
  const MeshFile f = read_mesh(test::data_path("fandisk.off"));
  EXPECT_EQ(f.mesh.num_vertices(), 6475);
  EXPECT_EQ(f.mesh.num_faces(), 12946);
}

TEST(IO, ErrorsNameTheFileAndTheProblem) {
  auto message_of = [](const std::string& p) -> std::string {
    try {
      read_mesh(p);
    } catch (const IOError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string missing = tmp_path("missing.off");
  std::filesystem::remove(missing);
  EXPECT_NE(message_of(missing).find("missing.off"), std::string::npos);

  const std::string bad_index = tmp_path("bad_index.off");
  write_text(bad_index, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  const std::string m1 = message_of(bad_index);
  EXPECT_NE(m1.find("bad_index.off"), std::string::npos);
  EXPECT_NE(m1.find("vertex 7"), std::string::npos);

  const std::string huge = tmp_path("huge_counts.off");
  write_text(huge, "OFF\n2000000000 1 0\n0 0 0\n");
  EXPECT_NE(message_of(huge).find("exceed"), std::string::npos);

  // Truncated binary PLY.
  const Mesh m = sample_mesh();
  const std::string full = tmp_path("full.ply");
  write_mesh(full, m);
  std::string bytes;
  {
    std::ifstream in(full, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string cut = tmp_path("truncated.ply");
  write_text(cut, bytes.substr(0, bytes.size() - 7));
  const std::string m2 = message_of(cut);
  EXPECT_NE(m2.find("truncated.ply"), std::string::npos);
  EXPECT_NE(m2.find("ends early"), std::string::npos);

  const std::string garbage = tmp_path("garbage.ply");
  write_text(garbage, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n");
  EXPECT_NE(message_of(garbage).find("lacks x, y or z"), std::string::npos);

  EXPECT_THROW(read_mesh(tmp_path("x.unknown")), IOError);
}

TEST(IO, FailedWriteLeavesNothingBehind) {
  const Mesh m = sample_mesh();
  const std::string dir = tmp_path("no_such_dir/out.off");
  EXPECT_THROW(write_mesh(dir, m), IOError);
  const std::string p = tmp_path("bad_field.ply");
  std::filesystem::remove(p);
  WriteOptions o;
  o.fields = {{"short", Eigen::VectorXd::Zero(3)}};
  EXPECT_THROW(write_mesh(p, m, o), InvalidInput);
  EXPECT_FALSE(std::filesystem::exists(p));
  for (const auto& e : std::filesystem::directory_iterator(MESHEMD_TMP_DIR))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

namespace {
std::string read_error(const std::string& path) {
  try {
    read_mesh(path);
  } catch (const IOError& e) {
    return e.what();
  }
  return "no error";
}

std::string ascii_stl(const std::vector<std::string>& facets, bool end = true) {
  std::string s = "solid t\n";
  for (const std::string& f : facets) s += "facet normal 0 0 1\nouter loop\n" + f + "endloop\nendfacet\n";
  return end ? s + "endsolid t\n" : s;
}
}  // namespace

TEST(IO, AsciiStlIsStrictAndWeldsCorners) {
  const std::string tri = "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n",
                    tri2 = "vertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\n";
  const std::string ok = tmp_path("ok_ascii.stl");
  write_text(ok, ascii_stl({tri, tri2}));
  const MeshFile f = read_mesh(ok);
  EXPECT_EQ(f.mesh.num_vertices(), 4);  // 6 corners, 2 shared
  EXPECT_EQ(f.mesh.num_faces(), 2);
  EXPECT_EQ(f.report.welded_vertices, 2);
  // Upper-case keywords are the same file.
  std::string upper = ascii_stl({tri, tri2});
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  write_text(tmp_path("upper.stl"), upper);
  EXPECT_EQ(read_mesh(tmp_path("upper.stl")).mesh.num_faces(), 2);

  const std::pair<std::string, std::string> bad[] = {
      {ascii_stl({"vertex 0 0 0\nvertex 1 0 nan\nvertex 0 1 0\n"}), ":5: bad vertex value 'nan'"},
      {ascii_stl({"vertex 0 0 0\nvertex 1 0 x\nvertex 0 1 0\n"}), ":5: bad vertex value 'x'"},
      {ascii_stl({"vertex 0 0 0\nvertex 1 0 1e400\nvertex 0 1 0\n"}), ":5: bad vertex value"},
      {ascii_stl({tri + "vertex 1 1 0\n"}), "more than 3 vertices"},
      {ascii_stl({"vertex 0 0 0\nvertex 1 0 0\n"}), ":6: expected 'vertex'"},
      {ascii_stl({tri}, false), "without 'endsolid'"},
  };
  for (const auto& [text, expected] : bad) {
    const std::string p = tmp_path("bad_ascii.stl");
    write_text(p, text);
    const std::string m = read_error(p);
    EXPECT_NE(m.find("bad_ascii.stl"), std::string::npos) << m;
    EXPECT_NE(m.find(expected), std::string::npos) << m << " / expected " << expected;
  }
}

TEST(IO, BinaryStlWithANonFiniteCornerIsRefused) {
  // The last facet's corner NaN: OpenMesh's welding alone would merge it onto another vertex.
  const std::string p = tmp_path("nan_bin.stl");
  write_mesh(p, icosphere(1));
  std::string bytes;
  {
    std::ifstream in(p, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(bytes.data() + bytes.size() - 2 - 4, &nan, 4);
  write_text(p, bytes);
  EXPECT_NE(read_error(p).find("non-finite"), std::string::npos);
}

TEST(IO, OffWithMoreFacesThanItsHeaderIsRefused) {
  const std::string p = tmp_path("more_faces.off");
  write_text(p, "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n");
  const std::string m = read_error(p);
  EXPECT_NE(m.find("more_faces.off:8:"), std::string::npos) << m;
  EXPECT_NE(m.find("header's counts are wrong"), std::string::npos) << m;
  write_text(p, "OFF\n3 1 0\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n");
  EXPECT_NE(read_error(p).find(":4: bad vertex coordinate 'inf'"), std::string::npos);
}

TEST(IO, PlyHeaderEndsAtItsOwnLineAndFaceListsAreFoundOrRefused) {
  const std::string head = "ply\nformat ascii 1.0\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n";
  const std::string verts = "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n";
  const std::string p = tmp_path("struct.ply");
  // 'end_header' inside a comment is no end of the header.
  write_text(p, head + "comment the end_header line follows\n" + verts +
                    "element face 2\nproperty list uchar int vertex_indices\nend_header\n" + body);
  EXPECT_EQ(read_mesh(p).mesh.num_faces(), 2);
  // One integer list under another name: read, with a warning.
  write_text(p, head + verts + "element face 2\nproperty list uchar int vertex_ids\nend_header\n" + body);
  const MeshFile f = read_mesh(p);
  EXPECT_EQ(f.mesh.num_faces(), 2);
  ASSERT_EQ(f.report.warnings.size(), 1u);
  EXPECT_NE(f.report.warnings[0].find("vertex_ids"), std::string::npos);
  // No list at all: no faces can be read, which is an error and no point cloud.
  write_text(p, head + verts + "element face 2\nproperty int a\nend_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n5\n6\n");
  EXPECT_NE(read_error(p).find("no 'vertex_indices' list"), std::string::npos);
  // ASCII records are lines: a value missing from a line, or one too many, is an error.
  write_text(p, head + verts + "element face 2\nproperty list uchar int vertex_indices\nend_header\n" +
                    "0 0\n0 1 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n");
  EXPECT_NE(read_error(p).find("too few values on the line"), std::string::npos) << read_error(p);
  write_text(p, head + verts + "element face 2\nproperty list uchar int vertex_indices\nend_header\n" +
                    "0 0 0 7\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n");
  EXPECT_NE(read_error(p).find("more values on the line"), std::string::npos);
  // Face indices and list lengths beyond long long's range (their conversion would be undefined).
  write_text(p, head + verts + "element face 1\nproperty list uchar double vertex_indices\nend_header\n" +
                    "0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1e300 2\n");
  EXPECT_NE(read_error(p).find("face index out of range"), std::string::npos) << read_error(p);
  write_text(p, head + verts + "element face 1\nproperty list double int vertex_indices\nend_header\n" +
                    "0 0 0\n1 0 0\n0 1 0\n1 1 0\n1e300 0 1 2\n");
  EXPECT_NE(read_error(p).find("bad list length"), std::string::npos) << read_error(p);
  // Data after the last element: the header's counts are wrong.
  write_text(p, head + verts + "element face 1\nproperty list uchar int vertex_indices\nend_header\n" + body);
  EXPECT_NE(read_error(p).find("after the last element"), std::string::npos);
  // A small file whose header declares 4000 properties x 400,000 records is refused before
  // anything is allocated for them.
  std::string bomb =
      "ply\nformat binary_little_endian 1.0\nelement vertex 400000\nproperty float x\nproperty float y\n"
      "property float z\n";
  for (int k = 0; k < 4000; ++k) bomb += "property uchar p" + std::to_string(k) + "\n";
  write_text(p, bomb + "end_header\n" + std::string(400000, '\0'));
  EXPECT_NE(read_error(p).find("more than the file can hold"), std::string::npos);
}
