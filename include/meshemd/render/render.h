#pragma once
/// \file render.h
/// Headless pictures of meshes and their per-vertex fields: panels side by side in one image,
/// written to PNG. A separate library (`meshemd::render`, src/render/) so that the core library
/// needs no OpenGL: the triangles are drawn by OSMesa (Mesa's software OpenGL, on the CPU,
/// without a display or a GPU), the text by FreeType, the file by libpng. docs/render.md.
///
/// Each call creates and destroys its own OSMesa context and FreeType library and reads no
/// environment variable itself; Mesa keeps its software rasteriser (and its threads) for the
/// process after the first call, and reads its own variables (LP_NUM_THREADS, GALLIUM_DRIVER,
/// ...). One call at a time per process: calls from several threads at once are not supported.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshemd/mesh.h"

namespace meshemd {

/// OSMesa or FreeType failed (no context, a shader that does not compile, a font that cannot
/// be read as a font). Bad options and meshes are InvalidInput; file errors IOError.
class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& what) : std::runtime_error(what) {}
};

enum class Shading {
  Smooth,  ///< area-weighted vertex normals, lit per pixel (Phong)
  Flat     ///< one normal per face
};

/// The world axis that points up in the picture.
enum class UpAxis { Y, Z };

struct RenderOptions {
  static constexpr int kMinSize = 16, kMaxSize = 8192;
  int width = 800;   ///< the whole image, in pixels (kMinSize..kMaxSize)
  int height = 600;  ///< the whole image, in pixels (kMinSize..kMaxSize), colour bar included
  /// Degrees about the up axis: 0 looks at the mesh from +z (y up) or -y (z up), with +x to
  /// the right; positive values move the camera towards +x.
  double azimuth = 30;
  double elevation = 20;  ///< degrees above the horizontal plane, -90..90
  double zoom = 1;        ///< > 1 enlarges (0 < zoom <= 1000); 1 fits the meshes with a 5 % margin
  UpAxis up = UpAxis::Y;
  Shading shading = Shading::Smooth;
  bool wireframe = false;             ///< every edge drawn as a thin dark line
  double feature_angle = 0;           ///< degrees, 0..180; > 0: draws the edges whose dihedral angle
                                      ///< (between face normals) exceeds it, and boundary edges
  std::string colormap = "coolwarm";  ///< "coolwarm" (diverging) or "viridis" (sequential)
  /// The field values at the two ends of the colour map, shared by all panels; values beyond
  /// saturate. Default: from the panels' values (see symmetric).
  std::optional<std::array<double, 2>> range;
  /// Without a range, a signed field (negative and positive values) gets a range symmetric
  /// about 0: ± the robust_percentile-th percentile of |value| over all panels (98: the range
  /// of the coolwarm colours `meshemd signal` writes, robust to spikes; 100: ± max |value|).
  /// Other fields, or symmetric = false: min..max.
  bool symmetric = true;
  double robust_percentile = 98;  ///< 50..100
  bool colorbar = true;           ///< a colour bar under the panels when a panel has a field
  /// Supersampling factor (1..4): the panels are drawn at antialias times the size and averaged
  /// down; lowered for large images so that a drawn panel stays within 16.7 M pixels.
  int antialias = 3;
  int font_size = 0;  ///< text height in pixels (6..200); 0: from the panel size
  std::string font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";  ///< a TrueType font file
  std::array<std::uint8_t, 3> background{255, 255, 255};
  std::array<std::uint8_t, 3> surface{200, 200, 200};  ///< colour of a mesh without a field
  /// Empty if valid, else what is wrong (naming the field).
  std::string validate() const;
};

/// The image size for `panels` panels in `columns` columns when none is asked for: 800 x 600
/// for one panel (RenderOptions' default); for more, 480 x 480 pixels a panel and room for the
/// colour bar (at least 800 x 600, at most kMaxSize).
std::array<int, 2> default_image_size(int panels, int columns);

/// One picture of the grid: a mesh, optionally coloured by a per-vertex field. The pointers
/// must stay valid for the call.
struct Panel {
  const Mesh* mesh = nullptr;
  const Eigen::VectorXd* field = nullptr;  ///< #V values or nullptr (mesh in the surface colour)
  std::string field_name;                  ///< the colour bar's label
  std::string title;                       ///< above the panel (UTF-8; empty: none)
  std::string caption;                     ///< under the panel, e.g. "Ea 2.1°, Ev 0.013"
};

/// An 8-bit RGB image, rows from the top.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes
  std::array<std::uint8_t, 3> pixel(int x, int y) const {
    const std::size_t i =
        (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// Where the panels went and how they were drawn, for reports and tests.
struct RenderInfo {
  struct Viewport {
    int x = 0, y = 0, width = 0, height = 0;  ///< the 3D view inside the image (pixels, from the top left)
  };
  std::vector<Viewport> viewports;      ///< one per panel
  Eigen::Matrix3d rotation;             ///< world to camera: rows right, up, towards the camera
  Eigen::Vector3d target;               ///< the world point at the centre of every viewport
  double pixels_per_unit = 0;           ///< image pixels per world unit (the same in every panel)
  bool has_field = false;               ///< a panel had a field (range below is meaningful)
  double range_min = 0, range_max = 0;  ///< the colour map's range used
  int antialias = 1;                    ///< the supersampling factor used
  std::string renderer;                 ///< OpenGL's GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  /// The image position (x right, y down, in pixels; pixel (i, j) covers [i, i+1) x [j, j+1))
  /// of a world point in a panel.
  Eigen::Vector2d project(int panel, const Eigen::Vector3d& p) const;
};

/// Draws the panels in a grid of `columns` columns (row after row) in one image of
/// options.width x options.height: each panel's title above it, its caption under it, one
/// colour bar for all under the grid. Every panel has the same camera, fitted to the union of
/// the panels' meshes (an orthographic view along the options' direction that holds every
/// vertex of every panel), so that sizes compare across panels; the same colour range too.
/// Deterministic: the same input gives the same bytes with the same Mesa on the same machine.
/// \throw InvalidInput for bad options (options.validate()), no panel, columns < 1, a null
/// mesh, a mesh without faces or that fails validate_mesh, a field of the wrong size, or an
/// image too small for the grid; IOError if text is needed and the font cannot be read;
/// RenderError if OSMesa fails.
Image render_panels(const std::vector<Panel>& panels, int columns, const RenderOptions& options = {},
                    RenderInfo* info = nullptr);

/// One panel alone.
Image render_mesh(const Mesh& mesh, const Eigen::VectorXd* field = nullptr, const RenderOptions& options = {},
                  RenderInfo* info = nullptr);

/// Writes an RGB PNG, through a temporary file in the same folder renamed into place.
/// \throw IOError naming the file; InvalidInput if the image's size and data disagree.
void write_png(const std::string& path, const Image& image);

/// Colour of the render's colour maps at u in [0, 1] (clamped; NaN: the middle).
/// \throw InvalidInput for a name other than "coolwarm" and "viridis".
std::array<std::uint8_t, 3> colormap_color(const std::string& name, double u);

}  // namespace meshemd
