// render_panels: the camera fitted to all panels, the colour range, each panel drawn by OSMesa
// with supersampling and averaged down, then titles, captions and the colour bar by FreeType.
#include "meshemd/render/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>

#include "gl_renderer.h"
#include "meshemd/errors.h"
#include "text.h"

namespace meshemd {

using render_detail::GlMesh;
using render_detail::GlRenderer;
using render_detail::GlStyle;
using render_detail::TextRenderer;

std::string RenderOptions::validate() const {
  if (width < kMinSize || width > kMaxSize || height < kMinSize || height > kMaxSize)
    return "width and height must be from " + std::to_string(kMinSize) + " to " + std::to_string(kMaxSize) +
           " pixels (not " + std::to_string(width) + " x " + std::to_string(height) + ")";
  if (!std::isfinite(azimuth)) return "azimuth must be a finite number of degrees";
  if (!(elevation >= -90 && elevation <= 90)) return "elevation must be from -90 to 90 degrees";
  if (!(zoom > 0 && zoom <= 1000)) return "zoom must be a number > 0 and at most 1000";
  if (!(feature_angle >= 0 && feature_angle <= 180)) return "feature_angle must be from 0 to 180 degrees";
  if (colormap != "coolwarm" && colormap != "viridis")
    return "colormap must be coolwarm or viridis (not '" + colormap + "')";
  if (range && !(std::isfinite((*range)[0]) && std::isfinite((*range)[1]) && (*range)[0] < (*range)[1]))
    return "range must be two finite numbers, the first below the second";
  if (!(robust_percentile >= 50 && robust_percentile <= 100)) return "robust_percentile must be from 50 to 100";
  if (antialias < 1 || antialias > 4) return "antialias must be from 1 to 4";
  if (font_size != 0 && (font_size < 6 || font_size > 200))
    return "font_size must be 0 (automatic) or from 6 to 200 pixels";
  return {};
}

Eigen::Vector2d RenderInfo::project(int panel, const Eigen::Vector3d& p) const {
  const Viewport& v = viewports.at(static_cast<std::size_t>(panel));
  const Eigen::Vector3d q = rotation * (p - target);
  return {v.x + 0.5 * v.width + q.x() * pixels_per_unit, v.y + 0.5 * v.height - q.y() * pixels_per_unit};
}

namespace {

constexpr double kMargin = 1.05;  // the fitted view's half size over the meshes' half extent
// The most pixels one supersampled panel may have (4096 x 4096): keeps OSMesa's buffers within
// a few hundred MB; larger images get a lower supersampling factor.
constexpr double kMaxDrawnPixels = 4096.0 * 4096.0;
constexpr std::array<std::uint8_t, 3> kTextColor{25, 25, 25}, kCaptionColor{60, 60, 60}, kFrameColor{110, 110, 110};

// World to camera: rows right, up, towards the camera (docs/render.md, "Camera").
Eigen::Matrix3d camera_rotation(const RenderOptions& o) {
  const double deg = std::numbers::pi / 180.0;
  const double az = std::fmod(o.azimuth, 360.0) * deg, el = o.elevation * deg;
  const Eigen::Vector3d towards(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
  const Eigen::Vector3d right(std::cos(az), 0.0, -std::sin(az));
  const Eigen::Vector3d up = towards.cross(right);
  Eigen::Matrix3d r;
  r.row(0) = right;
  r.row(1) = up;
  r.row(2) = towards;
  if (o.up == UpAxis::Z) {
    Eigen::Matrix3d z_up;  // world (x, y, z) to the y-up frame (x, z, -y)
    z_up << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    r = r * z_up;
  }
  return r;
}

std::vector<char> referenced_vertices(const Mesh& m) {
  std::vector<char> used(static_cast<std::size_t>(m.num_vertices()), 0);
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) used[static_cast<std::size_t>(m.F(f, k))] = 1;
  return used;
}

struct Range {
  double lo = 0, hi = 1;
  bool below = false, above = false;  // values beyond the ends (the colour bar's arrows)
};

Range field_range(const std::vector<Panel>& panels, const RenderOptions& o) {
  std::vector<double> values;
  for (const Panel& p : panels)
    if (p.field)
      for (Eigen::Index i = 0; i < p.field->size(); ++i)
        if (std::isfinite((*p.field)[i])) values.push_back((*p.field)[i]);
  Range r;
  if (o.range) {
    r.lo = (*o.range)[0];
    r.hi = (*o.range)[1];
  } else if (values.empty()) {
    r.lo = -1;
    r.hi = 1;
  } else {
    const auto [mn, mx] = std::minmax_element(values.begin(), values.end());
    r.lo = *mn;
    r.hi = *mx;
    if (o.symmetric && r.lo < 0 && r.hi > 0) {
      std::vector<double> mags(values.size());
      std::transform(values.begin(), values.end(), mags.begin(), [](double v) { return std::abs(v); });
      const std::size_t k = std::min(
          mags.size() - 1, static_cast<std::size_t>(o.robust_percentile / 100.0 * static_cast<double>(mags.size())));
      std::nth_element(mags.begin(), mags.begin() + static_cast<long>(k), mags.end());
      double m = mags[k];
      if (!(m > 0)) m = std::max(-r.lo, r.hi);
      r.lo = -m;
      r.hi = m;
    }
    if (!(r.hi > r.lo)) {  // a constant field
      const double d = r.lo != 0 ? 0.5 * std::abs(r.lo) : 1.0;
      r.lo -= d;
      r.hi += d;
    }
  }
  for (double v : values) {
    r.below = r.below || v < r.lo;
    r.above = r.above || v > r.hi;
  }
  return r;
}

// The colour map's texture coordinate of a value: the centres of the first and last of the
// 256 texels at the range's ends.
float texture_coordinate(double v, const Range& r) {
  const double u = std::clamp((0.5 * v - 0.5 * r.lo) / (0.5 * r.hi - 0.5 * r.lo), 0.0, 1.0);
  return static_cast<float>((u * 255.0 + 0.5) / 256.0);
}

// The camera fitted to the union of the panels' meshes: the target at the centre of their
// extent across the view, the view's half height such that every vertex fits with kMargin.
struct Camera {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d target;
  double half_height = 1;  // world units from the viewport's centre to its top edge
  double depth = 1;        // largest |z| of a vertex, in units of half_height
  double extent_y = 0;     // half the meshes' extent along the view's up axis, world units
};

Camera fit_camera(const std::vector<Panel>& panels, const RenderOptions& o, double aspect) {
  Camera c;
  c.rotation = camera_rotation(o);
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(inf), hi = Eigen::Vector3d::Constant(-inf);
  for (const Panel& p : panels) {
    const std::vector<char> used = referenced_vertices(*p.mesh);
    for (int i = 0; i < p.mesh->num_vertices(); ++i)
      if (used[static_cast<std::size_t>(i)]) {
        lo = lo.cwiseMin(p.mesh->V.row(i).transpose());
        hi = hi.cwiseMax(p.mesh->V.row(i).transpose());
      }
  }
  const Eigen::Vector3d centre = 0.5 * lo + 0.5 * hi;
  Eigen::Vector3d qlo = Eigen::Vector3d::Constant(inf), qhi = Eigen::Vector3d::Constant(-inf);
  for (const Panel& p : panels) {
    const std::vector<char> used = referenced_vertices(*p.mesh);
    for (int i = 0; i < p.mesh->num_vertices(); ++i)
      if (used[static_cast<std::size_t>(i)]) {
        const Eigen::Vector3d q = c.rotation * (p.mesh->V.row(i).transpose() - centre);
        qlo = qlo.cwiseMin(q);
        qhi = qhi.cwiseMax(q);
      }
  }
  const Eigen::Vector3d mid = 0.5 * qlo + 0.5 * qhi, half = 0.5 * qhi - 0.5 * qlo;
  c.target = centre + c.rotation.transpose() * mid;
  double h = std::max(half.y(), half.x() / aspect);
  if (!(h > 0)) h = std::max(half.z(), 0.5 * (hi - lo).norm());  // seen exactly edge-on
  c.half_height = h * kMargin / o.zoom;
  c.depth = std::max(half.z() / c.half_height, 1e-6);
  c.extent_y = half.y();
  return c;
}

// The panel's mesh for OpenGL. Smooth shading uses area-weighted vertex normals; with feature
// edges (options.feature_angle > 0) it averages at each corner only the faces around the vertex
// within the feature angle of the corner's face, so that creases stay sharp (each face then has
// its own three vertices).
GlMesh gl_mesh(const Panel& p, const Camera& c, const Range& range, const RenderOptions& o) {
  const Mesh& m = *p.mesh;
  const int n = m.num_vertices(), nf = m.num_faces();
  const double cos_feature = std::cos(o.feature_angle * std::numbers::pi / 180.0);
  // Camera coordinates in units of the half height: O(1) numbers whatever the mesh's scale.
  Eigen::MatrixXd P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) = (c.rotation * (m.V.row(i).transpose() - c.target) / c.half_height).transpose();
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n, 3), W(nf, 3), FN(nf, 3);
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = P.row(m.F(f, 0)), b = P.row(m.F(f, 1)), d = P.row(m.F(f, 2));
    const Eigen::Vector3d w = (b - a).cross(d - a);  // twice the area times the unit normal
    W.row(f) = w.transpose();
    for (int k = 0; k < 3; ++k) N.row(m.F(f, k)) += w.transpose();
    const double len = w.norm();
    FN.row(f) = len > 0 ? Eigen::RowVector3d((w / len).transpose()) : Eigen::RowVector3d::Zero();
  }
  const bool corners = o.shading == Shading::Smooth && o.feature_angle > 0;
  GlMesh g;
  auto put = [&](std::size_t slot, int i, const Eigen::RowVector3d& normal) {
    float* v = &g.vertices[slot * GlMesh::kFloatsPerVertex];
    const double len = normal.norm();
    for (int k = 0; k < 3; ++k) {
      v[k] = static_cast<float>(P(i, k));
      v[3 + k] = len > 0 ? static_cast<float>(normal[k] / len) : 0.0f;
    }
    const double value = p.field ? (*p.field)[i] : 0.0;
    v[6] = p.field ? texture_coordinate(value, range) : 0.0f;
    v[7] = std::isfinite(value) ? 1.0f : 0.0f;
  };
  g.triangles.resize(static_cast<std::size_t>(nf) * 3);
  if (!corners) {
    g.vertices.resize(static_cast<std::size_t>(n) * GlMesh::kFloatsPerVertex);
    for (int i = 0; i < n; ++i) put(static_cast<std::size_t>(i), i, N.row(i));
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k)
        g.triangles[static_cast<std::size_t>(f) * 3 + k] = static_cast<std::uint32_t>(m.F(f, k));
  } else {
    // The faces around each vertex (compressed rows).
    std::vector<int> start(static_cast<std::size_t>(n) + 1, 0), faces(static_cast<std::size_t>(nf) * 3);
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) ++start[static_cast<std::size_t>(m.F(f, k)) + 1];
    for (int i = 0; i < n; ++i) start[static_cast<std::size_t>(i) + 1] += start[static_cast<std::size_t>(i)];
    std::vector<int> next(start.begin(), start.end() - 1);
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) faces[static_cast<std::size_t>(next[static_cast<std::size_t>(m.F(f, k))]++)] = f;
    g.vertices.resize(static_cast<std::size_t>(nf) * 3 * GlMesh::kFloatsPerVertex);
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const int i = m.F(f, k);
        Eigen::RowVector3d normal = W.row(f);
        for (int at = start[static_cast<std::size_t>(i)]; at < start[static_cast<std::size_t>(i) + 1]; ++at) {
          const int h = faces[static_cast<std::size_t>(at)];
          if (h != f && FN.row(h).dot(FN.row(f)) >= cos_feature) normal += W.row(h);
        }
        if (!(normal.squaredNorm() > 0)) normal = N.row(i);  // a degenerate face: the vertex normal
        const std::size_t slot = static_cast<std::size_t>(f) * 3 + static_cast<std::size_t>(k);
        put(slot, i, normal);
        g.triangles[slot] = static_cast<std::uint32_t>(slot);
      }
  }
  if (!o.wireframe && !(o.feature_angle > 0)) return g;
  // Undirected edges with their face and the edge's first corner in it, sorted by (smaller,
  // larger vertex).
  struct Edge {
    std::uint64_t key;
    int face, corner;
    bool operator<(const Edge& e) const { return key != e.key ? key < e.key : face < e.face; }
  };
  std::vector<Edge> edges;
  edges.reserve(static_cast<std::size_t>(nf) * 3);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      std::uint64_t a = static_cast<std::uint32_t>(m.F(f, k)), b = static_cast<std::uint32_t>(m.F(f, (k + 1) % 3));
      if (a > b) std::swap(a, b);
      edges.push_back({(a << 32) | b, f, k});
    }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    const Edge& e = edges[i];
    // The two vertices to draw between: mesh vertices, or the corners of the edge's first face.
    const std::uint32_t a =
        corners ? static_cast<std::uint32_t>(e.face * 3 + e.corner) : static_cast<std::uint32_t>(m.F(e.face, e.corner));
    const std::uint32_t b = corners ? static_cast<std::uint32_t>(e.face * 3 + (e.corner + 1) % 3)
                                    : static_cast<std::uint32_t>(m.F(e.face, (e.corner + 1) % 3));
    if (o.wireframe) g.wire_edges.insert(g.wire_edges.end(), {a, b});
    if (o.feature_angle > 0) {
      bool feature = j - i != 2;  // a boundary edge, or one of more than two faces
      if (!feature) {
        const Eigen::RowVector3d n1 = FN.row(e.face), n2 = FN.row(edges[i + 1].face);
        feature = n1.squaredNorm() > 0 && n2.squaredNorm() > 0 && n1.dot(n2) < cos_feature;
      }
      if (feature) g.feature_edges.insert(g.feature_edges.end(), {a, b});
    }
    i = j;
  }
  return g;
}

std::string format_value(double v, double scale) {
  if (std::abs(v) <= 1e-12 * scale) return "0";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  std::string s = buf;
  if (!s.empty() && s[0] == '-') s = "\u2212" + s.substr(1);  // a minus sign, as wide as the digits
  return s;
}

void fill(Image& img, int x0, int y0, int x1, int y1, std::array<std::uint8_t, 3> c) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, img.width), y1 = std::min(y1, img.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      std::copy(
          c.begin(), c.end(),
          &img.rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) *
                   3]);
}

// A triangle pointing left (direction -1) or right (+1) from the base at column `base`
// spanning rows [y0, y1), antialiased by 4 x 4 samples per pixel.
void arrow(Image& img, int base, int y0, int y1, int length, int direction, std::array<std::uint8_t, 3> c) {
  const double ym = 0.5 * (y0 + y1), hh = 0.5 * (y1 - y0);
  const int xa = direction < 0 ? base - length : base, xb = direction < 0 ? base : base + length;
  for (int y = std::max(y0, 0); y < std::min(y1, img.height); ++y)
    for (int x = std::max(xa, 0); x < std::min(xb, img.width); ++x) {
      int inside = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
          const double px = x + (sx + 0.5) / 4, py = y + (sy + 0.5) / 4;
          const double along = direction < 0 ? base - px : px - base;  // 0 at the base, length at the tip
          inside += std::abs(py - ym) <= hh * (1.0 - along / length) ? 1 : 0;
        }
      std::uint8_t* p =
          &img.rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) *
                   3];
      for (int k = 0; k < 3; ++k)
        p[k] = static_cast<std::uint8_t>((p[k] * (16 - inside) + c[static_cast<std::size_t>(k)] * inside + 8) / 16);
    }
}

// The colour bar in the strip [top, top + strip) under the panels: the map with a frame,
// arrows at the ends the values pass, the range's ends and middle under it, the field's name
// on its left.
void draw_colorbar(Image& img, TextRenderer& text, int top, int font, const Range& r, const RenderOptions& o,
                   const std::string& name) {
  const int bar_h = std::max(4, static_cast<int>(std::lround(0.8 * font)));
  const int y0 = top + static_cast<int>(std::lround(0.5 * font)), y1 = y0 + bar_h;
  const int length =
      std::clamp(static_cast<int>(std::lround(std::min(0.5 * img.width, 30.0 * font))), 8, std::max(8, img.width - 8));
  const int x0 = (img.width - length) / 2, x1 = x0 + length;
  fill(img, x0 - 1, y0 - 1, x1 + 1, y1 + 1, kFrameColor);
  for (int x = x0; x < x1; ++x) fill(img, x, y0, x + 1, y1, colormap_color(o.colormap, (x - x0 + 0.5) / length));
  const int tip = bar_h;
  if (r.below) arrow(img, x0 - 1, y0 - 1, y1 + 1, tip, -1, colormap_color(o.colormap, 0.0));
  if (r.above) arrow(img, x1 + 1, y0 - 1, y1 + 1, tip, 1, colormap_color(o.colormap, 1.0));
  const double scale = std::max(std::abs(r.lo), std::abs(r.hi));
  const int baseline = y1 + static_cast<int>(std::lround(0.3 * font)) + text.ascender();
  const std::string lo = format_value(r.lo, scale), hi = format_value(r.hi, scale),
                    mid = format_value(0.5 * r.lo + 0.5 * r.hi, scale);
  const int wl = text.width(lo), wh = text.width(hi), wm = text.width(mid);
  const int lx = std::max(0, x0 - wl / 2), hx = std::min(img.width - wh, x1 - wh / 2), mx = (x0 + x1 - wm) / 2;
  text.draw(img, lo, lx, baseline, kTextColor, 0, img.width);
  text.draw(img, hi, hx, baseline, kTextColor, 0, img.width);
  const int gap = std::max(2, font / 2);
  if (lx + wl + gap <= mx && mx + wm + gap <= hx) text.draw(img, mid, mx, baseline, kTextColor, 0, img.width);
  if (!name.empty()) {
    const int right = x0 - gap - (r.below ? tip : 0);
    const std::string shown = text.fit(name, right - 2);
    if (!shown.empty()) {
      const int w = text.width(shown);
      const int name_baseline = (y0 + y1 + text.ascender() - text.descender()) / 2;
      text.draw(img, shown, right - w, name_baseline, kTextColor, 0, right);
    }
  }
}

}  // namespace

std::array<int, 2> default_image_size(int panels, int columns) {
  const RenderOptions one;
  if (panels <= 1) return {one.width, one.height};
  const int cols = std::clamp(columns, 1, panels), rows = (panels + cols - 1) / cols;
  return {std::clamp(480 * cols, one.width, RenderOptions::kMaxSize),
          std::clamp(480 * rows + 90, one.height, RenderOptions::kMaxSize)};
}

Image render_panels(const std::vector<Panel>& panels, int columns, const RenderOptions& o, RenderInfo* info) {
  if (const std::string why = o.validate(); !why.empty()) throw InvalidInput(why);
  if (panels.empty()) throw InvalidInput("render: no panel to draw");
  if (columns < 1) throw InvalidInput("render: columns must be at least 1 (not " + std::to_string(columns) + ")");
  bool has_field = false, any_title = false, any_caption = false;
  std::string names;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Panel& p = panels[k];
    const std::string which = "render: panel " + std::to_string(k + 1) + ": ";
    if (!p.mesh) throw InvalidInput(which + "no mesh");
    try {
      validate_mesh(*p.mesh);
    } catch (const InvalidInput& e) {
      throw InvalidInput(which + e.what());
    }
    if (p.mesh->num_faces() == 0) throw InvalidInput(which + "the mesh has no faces");
    if (p.field && p.field->size() != p.mesh->num_vertices())
      throw InvalidInput(which + "the field has " + std::to_string(p.field->size()) + " values for " +
                         std::to_string(p.mesh->num_vertices()) + " vertices");
    has_field = has_field || p.field;
    any_title = any_title || !p.title.empty();
    any_caption = any_caption || !p.caption.empty();
    if (p.field && !p.field_name.empty() && (", " + names + ", ").find(", " + p.field_name + ", ") == std::string::npos)
      names += (names.empty() ? "" : ", ") + p.field_name;
  }
  // Layout: a grid of equal cells (title strip, viewport, caption strip), centred; the colour
  // bar's strip under it.
  const int n = static_cast<int>(panels.size());
  const int cols = std::min(columns, n), rows = (n + cols - 1) / cols;
  const bool bar = o.colorbar && has_field;
  const int font =
      o.font_size > 0
          ? o.font_size
          : std::clamp(static_cast<int>(std::lround(std::min(o.width / cols, o.height / rows) / 32.0)), 11, 48);
  const int title_h = any_title ? static_cast<int>(std::lround(1.6 * font)) : 0;
  const int caption_h = any_caption ? static_cast<int>(std::lround(1.6 * font)) : 0;
  const int bar_h = bar ? static_cast<int>(std::lround(3.4 * font)) : 0;
  const int cell_w = o.width / cols, cell_h = (o.height - bar_h) / rows;
  const int vw = cell_w, vh = cell_h - title_h - caption_h;
  std::string decorations;
  for (const auto& [present, what] : {std::pair{any_title, "titles"}, {any_caption, "captions"}, {bar, "colour bar"}})
    if (present) decorations += std::string(decorations.empty() ? " with " : ", ") + what;
  if (vw < 8 || vh < 8)
    throw InvalidInput("render: an image of " + std::to_string(o.width) + " x " + std::to_string(o.height) +
                       " pixels leaves panels of " + std::to_string(vw) + " x " + std::to_string(std::max(vh, 0)) +
                       " pixels (at least 8 x 8) for " + std::to_string(rows) + " x " + std::to_string(cols) +
                       " panels" + decorations + ": a larger size, fewer columns or rows, or a smaller font");
  const int grid_x = (o.width - cols * cell_w) / 2, grid_y = (o.height - bar_h - rows * cell_h) / 2;
  std::vector<RenderInfo::Viewport> viewports;
  for (int k = 0; k < n; ++k)
    viewports.push_back({grid_x + (k % cols) * cell_w, grid_y + (k / cols) * cell_h + title_h, vw, vh});

  const Camera camera = fit_camera(panels, o, static_cast<double>(vw) / vh);
  const double pixels_per_unit = 0.5 * vh / camera.half_height;
  const Range range = field_range(panels, o);

  Image img;
  img.width = o.width;
  img.height = o.height;
  img.rgb.resize(static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height) * 3);
  for (std::size_t i = 0; i < img.rgb.size(); i += 3) std::copy(o.background.begin(), o.background.end(), &img.rgb[i]);

  // The font first: a missing one fails before the drawing.
  std::optional<TextRenderer> text;
  if (any_title || any_caption || bar) text.emplace(o.font, font);

  // Supersampling: as large as asked while a drawn panel stays within kMaxDrawnPixels.
  int ss = o.antialias;
  while (ss > 1 && static_cast<double>(vw) * ss * vh * ss > kMaxDrawnPixels) --ss;
  std::vector<std::array<std::uint8_t, 3>> lut(256);
  for (int i = 0; i < 256; ++i) lut[static_cast<std::size_t>(i)] = colormap_color(o.colormap, i / 255.0);
  std::string renderer;
  {
    GlRenderer gl(vw * ss, vh * ss, lut);
    renderer = gl.renderer();
    GlStyle style;
    style.scale = {static_cast<float>(static_cast<double>(vh) / vw), 1.0f,
                   static_cast<float>(-1.0 / (1.01 * camera.depth))};
    style.flat = o.shading == Shading::Flat;
    style.background = o.background;
    style.surface = o.surface;
    style.line_scale = static_cast<float>(ss);
    const int W = vw * ss, H = vh * ss, samples = ss * ss;
    for (int k = 0; k < n; ++k) {
      style.has_field = panels[static_cast<std::size_t>(k)].field != nullptr;
      const std::vector<std::uint8_t>& px =
          gl.draw(gl_mesh(panels[static_cast<std::size_t>(k)], camera, range, o), style);
      const RenderInfo::Viewport& v = viewports[static_cast<std::size_t>(k)];
      for (int y = 0; y < vh; ++y)
        for (int x = 0; x < vw; ++x) {
          int sum[3] = {0, 0, 0};
          for (int sy = 0; sy < ss; ++sy) {
            const std::size_t row = static_cast<std::size_t>(H - 1 - (y * ss + sy)) * static_cast<std::size_t>(W);
            for (int sx = 0; sx < ss; ++sx) {
              const std::uint8_t* s = &px[(row + static_cast<std::size_t>(x * ss + sx)) * 4];
              for (int c = 0; c < 3; ++c) sum[c] += s[c];
            }
          }
          std::uint8_t* d = &img.rgb[(static_cast<std::size_t>(v.y + y) * static_cast<std::size_t>(o.width) +
                                      static_cast<std::size_t>(v.x + x)) *
                                     3];
          for (int c = 0; c < 3; ++c) d[c] = static_cast<std::uint8_t>((sum[c] + samples / 2) / samples);
        }
    }
  }

  if (text) {
    const int pad = std::max(2, font / 4);
    for (int k = 0; k < n; ++k) {
      const Panel& p = panels[static_cast<std::size_t>(k)];
      const RenderInfo::Viewport& v = viewports[static_cast<std::size_t>(k)];
      // Centred on the panel, the title just above the meshes' extent and the caption just
      // under it, within the panel's cell.
      auto centred = [&](const std::string& s, int baseline, std::array<std::uint8_t, 3> color) {
        const std::string shown = text->fit(s, v.width - 2 * pad);
        text->draw(img, shown, v.x + (v.width - text->width(shown)) / 2, baseline, color, v.x, v.x + v.width);
      };
      const int content = static_cast<int>(std::ceil(camera.extent_y * pixels_per_unit));
      const int top = std::max(v.y, v.y + v.height / 2 - content),
                bottom = std::min(v.y + v.height, v.y + v.height / 2 + content);
      if (!p.title.empty()) centred(p.title, top - pad - text->descender(), kTextColor);
      if (!p.caption.empty()) centred(p.caption, bottom + pad + text->ascender(), kCaptionColor);
    }
    if (bar) draw_colorbar(img, *text, o.height - bar_h, font, range, o, names);
  }

  if (info) {
    info->viewports = viewports;
    info->rotation = camera.rotation;
    info->target = camera.target;
    info->pixels_per_unit = pixels_per_unit;
    info->has_field = has_field;
    info->range_min = has_field ? range.lo : 0.0;
    info->range_max = has_field ? range.hi : 0.0;
    info->antialias = ss;
    info->renderer = renderer;
  }
  return img;
}

Image render_mesh(const Mesh& mesh, const Eigen::VectorXd* field, const RenderOptions& options, RenderInfo* info) {
  Panel p;
  p.mesh = &mesh;
  p.field = field;
  return render_panels({p}, 1, options, info);
}

}  // namespace meshemd
