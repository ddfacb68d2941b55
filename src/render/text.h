#pragma once
// Text on an Image with FreeType: one font at one pixel size, antialiased glyphs blended over
// the pixels. A library of its own per object (FT_New_Library, without FT_Init_FreeType's read
// of the FREETYPE_PROPERTIES environment variable).
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "meshemd/render/render.h"

namespace meshemd::render_detail {

class TextRenderer {
 public:
  /// \throw IOError naming the font file if it cannot be read as a font.
  TextRenderer(const std::string& font_file, int pixel_size);
  ~TextRenderer();
  TextRenderer(const TextRenderer&) = delete;
  TextRenderer& operator=(const TextRenderer&) = delete;

  int ascender() const { return ascender_; }    ///< pixels above the baseline
  int descender() const { return descender_; }  ///< pixels below the baseline (>= 0)
  /// Advance width of a UTF-8 string, in pixels.
  int width(const std::string& utf8);
  /// The string, or its longest prefix followed by "…" that is at most max_width wide.
  std::string fit(const std::string& utf8, int max_width);
  /// Draws the string with its baseline at y, starting at x, clipped to the columns
  /// [clip_x0, clip_x1) and to the image.
  void draw(Image& image, const std::string& utf8, int x, int y, std::array<std::uint8_t, 3> color, int clip_x0,
            int clip_x1);

 private:
  struct State;
  std::unique_ptr<State> s_;
  int ascender_ = 0, descender_ = 0;
};

}  // namespace meshemd::render_detail
