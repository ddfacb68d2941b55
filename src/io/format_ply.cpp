// PLY (Stanford polygon format), ASCII and binary (little and big endian), read and written
// here because OpenMesh 9 reads custom vertex properties only from ASCII PLY (docs/method.md §11).
// Reading: vertex x,y,z plus every other scalar vertex property as a named double field
// (except red/green/blue/alpha, which are colours); the face list property 'vertex_indices'
// (or 'vertex_index'); all other elements and properties are parsed and skipped.
// Writing: x,y,z and the fields as doubles, optional uchar colours, faces as uchar/int lists.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "formats.h"
#include "meshemd/errors.h"
#include "meshemd/util/colormap.h"

namespace meshemd::io_detail {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool type_from_name(std::string_view s, Type& t) {
  if (s == "char" || s == "int8")
    t = Type::Int8;
  else if (s == "uchar" || s == "uint8")
    t = Type::UInt8;
  else if (s == "short" || s == "int16")
    t = Type::Int16;
  else if (s == "ushort" || s == "uint16")
    t = Type::UInt16;
  else if (s == "int" || s == "int32")
    t = Type::Int32;
  else if (s == "uint" || s == "uint32")
    t = Type::UInt32;
  else if (s == "float" || s == "float32")
    t = Type::Float32;
  else if (s == "double" || s == "float64")
    t = Type::Float64;
  else
    return false;
  return true;
}

size_t type_size(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8:
      return 1;
    case Type::Int16:
    case Type::UInt16:
      return 2;
    case Type::Int32:
    case Type::UInt32:
    case Type::Float32:
      return 4;
    case Type::Float64:
      return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type = Type::UInt8;
  Type type = Type::Float32;
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> props;
};

enum class Encoding { Ascii, BinaryLE, BinaryBE };

// Reads values of the body, binary or ASCII, with bounds checks.
class BodyReader {
 public:
  BodyReader(const std::string& data, size_t pos, Encoding enc, const std::string& path)
      : data_(data), pos_(pos), enc_(enc), path_(path) {}

  double read(Type t) {
    if (enc_ == Encoding::Ascii) return read_ascii();
    const size_t sz = type_size(t);
    if (pos_ + sz > data_.size()) truncated();
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, sz);
    pos_ += sz;
    if (enc_ == Encoding::BinaryBE)
      for (size_t i = 0; i < sz / 2; ++i) std::swap(b[i], b[sz - 1 - i]);
    switch (t) {
      case Type::Int8: {
        std::int8_t v;
        std::memcpy(&v, b, 1);
        return v;
      }
      case Type::UInt8: {
        std::uint8_t v;
        std::memcpy(&v, b, 1);
        return v;
      }
      case Type::Int16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::UInt16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::Int32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::UInt32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::Float32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::Float64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0;
  }
  size_t remaining() const { return data_.size() - pos_; }
  // ASCII: a record starts on a new line (blank lines skipped) and ends with its line.
  void begin_record() {
    if (enc_ != Encoding::Ascii) return;
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
  }
  void end_record() {
    if (enc_ != Encoding::Ascii) return;
    while (pos_ < data_.size() && is_blank(data_[pos_])) ++pos_;
    if (pos_ < data_.size() && data_[pos_] != '\n') fail("more values on the line than the element's properties");
  }
  // After the last element only white space may follow (binary: nothing but a line end or so):
  // more data means the header's counts are wrong.
  void expect_end() const {
    for (size_t p = pos_; p < data_.size(); ++p)
      if (!std::isspace(static_cast<unsigned char>(data_[p])))
        throw IOError(path_ + ": " + std::to_string(data_.size() - pos_) +
                      " bytes of data after the last element (the header's counts are wrong?)");
  }
  void set_context(const std::string& element, long long record) {
    element_ = element;
    record_ = record;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw IOError(path_ + ": " + what + " in element '" + element_ + "' record " + std::to_string(record_));
  }

 private:
  // ASCII values of one record are on one line: blanks between them, no line end.
  double read_ascii() {
    while (pos_ < data_.size() && is_blank(data_[pos_])) ++pos_;
    if (pos_ >= data_.size()) truncated();
    if (data_[pos_] == '\n') fail("too few values on the line");
    size_t end = pos_;
    while (end < data_.size() && !std::isspace(static_cast<unsigned char>(data_[end]))) ++end;
    double v = 0;
    if (!parse_double(std::string_view(data_).substr(pos_, end - pos_), v))
      fail("bad number '" + data_.substr(pos_, std::min<size_t>(end - pos_, 32)) + "'");
    pos_ = end;
    return v;
  }
  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
  [[noreturn]] void truncated() const { fail("file ends early"); }

  const std::string& data_;
  size_t pos_;
  Encoding enc_;
  const std::string& path_;
  std::string element_;
  long long record_ = 0;
};

bool is_colour(const std::string& n) { return n == "red" || n == "green" || n == "blue" || n == "alpha"; }

}  // namespace

PolygonSoup read_ply(const std::string& path) {
  const std::string data = read_whole_file(path);
  // ---- header: line by line up to the line that is 'end_header' (the word may also appear
  // inside a comment, which is no end of the header).
  if (data.rfind("ply", 0) != 0 || data.find("end_header") == std::string::npos)
    throw IOError(path + ": not a PLY file (missing 'ply' magic or 'end_header')");
  size_t body = std::string::npos;
  Encoding enc = Encoding::Ascii;
  bool have_format = false;
  std::vector<Element> elements;
  {
    TextScanner sc(data, path);
    std::string_view line;
    sc.next_line(line, false);  // "ply"
    if (next_token(line) != "ply" || !line.empty()) sc.fail("the first line must be 'ply'");
    while (sc.next_line(line, false)) {
      std::string_view kw = next_token(line);
      if (kw == "end_header") {
        body = sc.position();
        break;
      }
      if (kw == "comment" || kw == "obj_info") continue;
      if (kw == "format") {
        std::string_view f = next_token(line);
        if (f == "ascii")
          enc = Encoding::Ascii;
        else if (f == "binary_little_endian")
          enc = Encoding::BinaryLE;
        else if (f == "binary_big_endian")
          enc = Encoding::BinaryBE;
        else
          sc.fail("unknown PLY format '" + std::string(f) + "'");
        have_format = true;
      } else if (kw == "element") {
        Element e;
        e.name = std::string(next_token(line));
        if (!parse_int(next_token(line), e.count) || e.count < 0) sc.fail("bad element count");
        elements.push_back(e);
      } else if (kw == "property") {
        if (elements.empty()) sc.fail("property before any element");
        Property p;
        std::string_view t = next_token(line);
        if (t == "list") {
          p.is_list = true;
          if (!type_from_name(next_token(line), p.count_type)) sc.fail("bad list count type");
          t = next_token(line);
        }
        if (!type_from_name(t, p.type)) sc.fail("unknown property type '" + std::string(t) + "'");
        p.name = std::string(next_token(line));
        for (const Property& q : elements.back().props)
          if (q.name == p.name)
            sc.fail("element '" + elements.back().name + "' has two properties named '" + p.name + "'");
        elements.back().props.push_back(p);
      } else {
        sc.fail("unknown header keyword '" + std::string(kw.substr(0, 32)) + "'");
      }
    }
    if (body == std::string::npos) sc.fail("the header has no 'end_header' line");
  }
  if (!have_format) throw IOError(path + ": PLY header has no 'format' line");

  PolygonSoup soup;
  soup.binary = enc != Encoding::Ascii;
  BodyReader rd(data, body, enc, path);
  bool seen_vertex = false;
  for (const Element& e : elements) {
    // Every record takes at least its properties' bytes (binary: their sizes, a list's count
    // included; ASCII: one character each), and at least one: a count beyond what the rest of
    // the file can hold is a corrupt header, refused before anything is allocated for it.
    unsigned long long record_bytes = 0;
    for (const Property& p : e.props)
      record_bytes += enc == Encoding::Ascii ? 1 : type_size(p.is_list ? p.count_type : p.type);
    record_bytes = std::max<unsigned long long>(record_bytes, 1);
    if (static_cast<unsigned long long>(e.count) > (rd.remaining() + 1) / record_bytes)
      throw IOError(path + ": element '" + e.name + "' claims " + std::to_string(e.count) + " records of " +
                    std::to_string(e.props.size()) + " properties, more than the file can hold");
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    int ix = -1, iy = -1, iz = -1, iface = -1;
    std::vector<int> field_of(e.props.size(), -1);
    if (is_vertex) {
      if (seen_vertex) throw IOError(path + ": more than one 'vertex' element");
      seen_vertex = true;
      for (size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        if (p.is_list) continue;
        if (p.name == "x")
          ix = static_cast<int>(k);
        else if (p.name == "y")
          iy = static_cast<int>(k);
        else if (p.name == "z")
          iz = static_cast<int>(k);
        else if (!is_colour(p.name)) {
          field_of[k] = static_cast<int>(soup.fields.size());
          soup.fields.push_back({p.name, Eigen::VectorXd(e.count)});
        }
      }
      if (ix < 0 || iy < 0 || iz < 0) throw IOError(path + ": vertex element lacks x, y or z");
      soup.xyz.reserve(static_cast<size_t>(3 * e.count));
    }
    if (is_face) {
      std::vector<int> integer_lists;
      for (size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) iface = static_cast<int>(k);
        if (p.is_list && p.type != Type::Float32 && p.type != Type::Float64)
          integer_lists.push_back(static_cast<int>(k));
      }
      // Another name for the one integer list (some exporters write 'vertex_ids' or
      // 'indices'): taken as the vertex indices, with a warning. Without a list there are no
      // faces to read, which is an error rather than a point cloud.
      if (iface < 0 && integer_lists.size() == 1) {
        iface = integer_lists.front();
        soup.warnings.push_back("face list property '" + e.props[static_cast<size_t>(iface)].name +
                                "' read as the vertex indices (the standard name is 'vertex_indices')");
      }
      if (iface < 0 && e.count > 0) {
        std::string lists;
        for (const Property& p : e.props)
          if (p.is_list) lists += (lists.empty() ? "" : ", ") + p.name;
        throw IOError(path + ": the face element has no 'vertex_indices' list" +
                      (lists.empty() ? std::string(" (no list property at all)")
                                     : " (its lists: " + lists + "; which one holds the indices is unclear)"));
      }
    }
    double xyz[3] = {0, 0, 0};
    for (long long r = 0; r < e.count; ++r) {
      rd.set_context(e.name, r);
      rd.begin_record();
      for (size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        if (p.is_list) {
          const double c = rd.read(p.count_type);
          // (Range first: converting a double beyond long long's range is undefined.)
          if (!(c >= 0) || c > static_cast<double>(rd.remaining()) + 1 || c != std::floor(c))
            rd.fail("bad list length");
          const long long cnt = static_cast<long long>(c);
          for (long long j = 0; j < cnt; ++j) {
            const double v = rd.read(p.type);
            if (static_cast<int>(k) == iface) {
              if (!(std::abs(v) <= 4e18)) rd.fail("face index out of range");
              if (v != std::floor(v)) rd.fail("non-integer face index");
              soup.face_indices.push_back(static_cast<long long>(v));
            }
          }
          if (static_cast<int>(k) == iface) soup.end_face();
        } else {
          const double v = rd.read(p.type);
          if (is_vertex) {
            if (static_cast<int>(k) == ix)
              xyz[0] = v;
            else if (static_cast<int>(k) == iy)
              xyz[1] = v;
            else if (static_cast<int>(k) == iz)
              xyz[2] = v;
            else if (field_of[k] >= 0)
              soup.fields[static_cast<size_t>(field_of[k])].values[r] = v;
          }
        }
      }
      rd.end_record();
      if (is_vertex) soup.add_vertex(xyz[0], xyz[1], xyz[2]);
    }
  }
  rd.expect_end();
  if (!seen_vertex) throw IOError(path + ": PLY file has no 'vertex' element");
  return soup;
}

void write_ply(std::ostream& out, const Mesh& mesh, const WriteOptions& options) {
  const Eigen::Index n = mesh.V.rows();
  std::vector<std::array<unsigned char, 3>> colours;
  if (!options.color_field.empty()) {
    const ScalarField* f = nullptr;
    for (const auto& c : options.fields)
      if (c.name == options.color_field) f = &c;
    if (!f) throw InvalidInput("colour field '" + options.color_field + "' is not among the fields");
    colours = coolwarm_colors(f->values);
  }
  const ScalarField* quality = nullptr;  // also written as float 'quality', MeshLab's per-vertex scalar
  if (!options.quality_field.empty()) {
    for (const auto& c : options.fields)
      if (c.name == options.quality_field) quality = &c;
    if (!quality) throw InvalidInput("quality field '" + options.quality_field + "' is not among the fields");
  }
  std::string buf = "ply\nformat ";
  buf += options.binary ? "binary_little_endian 1.0\n" : "ascii 1.0\n";
  buf += "comment written by meshemd\n";
  if (!colours.empty())
    buf += "comment colours: coolwarm of '" + options.color_field +
           "', symmetric around 0, saturated at the 98th percentile of |value|\n";
  buf += "element vertex " + std::to_string(n) + "\n";
  buf += "property double x\nproperty double y\nproperty double z\n";
  // Every property name once: a field may not take a name the file's own properties have
  // (x, y, z, the colours, the quality copy), nor another field's, in any case (readers differ).
  std::vector<std::string> taken{"x", "y", "z", "red", "green", "blue", "alpha", "vertex_indices"};
  if (quality) taken.push_back("quality");
  auto lower = [](std::string t) {
    for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return t;
  };
  for (const auto& f : options.fields) {
    if (f.name.empty() || f.name.find_first_of(" \t\r\n") != std::string::npos ||
        f.name.find('\0') != std::string::npos)
      throw InvalidInput("field name '" + f.name + "' is not a valid PLY property name");
    for (const std::string& t : taken)
      if (lower(f.name) == lower(t))
        throw InvalidInput("field name '" + f.name + "' is taken: a PLY vertex has '" + t +
                           "' already (x, y, z, colours, quality and every field once, in any case)");
    taken.push_back(f.name);
  }
  for (const auto& f : options.fields) buf += "property double " + f.name + "\n";
  // The float copy holds what a float can: values beyond its range are clamped to it (said in
  // the header), so that the file reads back (an Inf would not).
  auto as_float = [](double v) {
    constexpr double top = std::numeric_limits<float>::max();
    return static_cast<float>(std::clamp(v, -top, top));
  };
  bool clamped = false;
  if (quality)
    for (Eigen::Index i = 0; i < quality->values.size(); ++i)
      clamped = clamped || std::abs(quality->values[i]) > std::numeric_limits<float>::max();
  if (quality) {
    buf += "comment quality: '" + options.quality_field + "' as float (MeshLab's vertex quality)" +
           (clamped ? ", clamped to the float range" : "") + "\n";
    buf += "property float quality\n";
  }
  if (!colours.empty()) buf += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  buf += "element face " + std::to_string(mesh.F.rows()) + "\n";
  buf += "property list uchar int vertex_indices\nend_header\n";
  auto put_raw = [&buf](const void* p, size_t sz) { buf.append(static_cast<const char*>(p), sz); };
  for (Eigen::Index i = 0; i < n; ++i) {
    if (options.binary) {
      for (int k = 0; k < 3; ++k) {
        const double v = mesh.V(i, k);
        put_raw(&v, 8);
      }
      for (const auto& f : options.fields) {
        const double v = f.values[i];
        put_raw(&v, 8);
      }
      if (quality) {
        const float q = as_float(quality->values[i]);
        put_raw(&q, 4);
      }
      if (!colours.empty()) put_raw(colours[static_cast<size_t>(i)].data(), 3);
    } else {
      for (int k = 0; k < 3; ++k) {
        if (k) buf += ' ';
        put_double(buf, mesh.V(i, k));
      }
      for (const auto& f : options.fields) buf += ' ', put_double(buf, f.values[i]);
      if (quality) buf += ' ', put_double(buf, static_cast<double>(as_float(quality->values[i])));
      if (!colours.empty())
        for (int k = 0; k < 3; ++k) buf += ' ' + std::to_string(colours[static_cast<size_t>(i)][k]);
      buf += '\n';
    }
    flush_if_large(out, buf);
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (options.binary) {
      const unsigned char three = 3;
      put_raw(&three, 1);
      for (int k = 0; k < 3; ++k) {
        const std::int32_t v = mesh.F(f, k);
        put_raw(&v, 4);
      }
    } else {
      buf += "3 " + std::to_string(mesh.F(f, 0)) + " " + std::to_string(mesh.F(f, 1)) + " " +
             std::to_string(mesh.F(f, 2)) + "\n";
    }
    flush_if_large(out, buf);
  }
  flush_if_large(out, buf, 0);
}

}  // namespace meshemd::io_detail
