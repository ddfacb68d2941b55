#pragma once
// The OpenGL part of the renderer: one OSMesa context (Mesa's software OpenGL, drawing into
// memory) per object, GLSL 1.20 shaders for lit triangles and for lines.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace meshemd::render_detail {

/// What one panel draws, in camera coordinates (x right, y up, z towards the camera; the
/// viewport's half height is 1).
struct GlMesh {
  static constexpr int kFloatsPerVertex = 8;
  /// Per vertex: position (3), unit normal or 0 (3), colour-map texture coordinate, 1 if the
  /// field's value is finite (else 0: drawn in the missing-value colour).
  std::vector<float> vertices;
  std::vector<std::uint32_t> triangles;      ///< 3 indices per face
  std::vector<std::uint32_t> wire_edges;     ///< 2 indices per edge (wireframe)
  std::vector<std::uint32_t> feature_edges;  ///< 2 indices per edge
};

struct GlStyle {
  std::array<float, 3> scale{1, 1, 1};  ///< camera coordinates to clip coordinates, per axis
  bool flat = false;
  bool has_field = false;
  std::array<std::uint8_t, 3> background{255, 255, 255};
  std::array<std::uint8_t, 3> surface{200, 200, 200};
  float line_scale = 1;  ///< drawn pixels per image pixel (the supersampling factor)
};

class GlRenderer {
 public:
  /// A context drawing width x height pixels, with a 256-entry colour map.
  /// \throw RenderError if OSMesa cannot make the context or the shaders.
  GlRenderer(int width, int height, const std::vector<std::array<std::uint8_t, 3>>& colormap);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  /// Clears, draws the mesh and returns the RGBA pixels, rows from the bottom.
  /// \throw RenderError on an OpenGL error.
  const std::vector<std::uint8_t>& draw(const GlMesh& mesh, const GlStyle& style);
  /// GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& renderer() const { return renderer_; }

 private:
  struct State;
  std::unique_ptr<State> s_;
  std::string renderer_;
};

}  // namespace meshemd::render_detail
