#include "text.h"

#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_MODULE_H

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "meshemd/errors.h"

namespace meshemd::render_detail {

namespace {
void* ft_alloc(FT_Memory, long size) { return std::malloc(static_cast<std::size_t>(size)); }
void ft_free(FT_Memory, void* block) { std::free(block); }
void* ft_realloc(FT_Memory, long, long new_size, void* block) {
  return std::realloc(block, static_cast<std::size_t>(new_size));
}

// UTF-8 to code points; a malformed sequence becomes U+FFFD.
std::vector<char32_t> decode_utf8(const std::string& s) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    int n = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xe ? 2 : (c >> 3) == 0x1e ? 3 : -1;
    char32_t cp = n == 0 ? c : n == 1 ? (c & 0x1f) : n == 2 ? (c & 0x0f) : (c & 0x07);
    bool ok = n >= 0 && i + static_cast<std::size_t>(n) < s.size();
    for (int k = 1; ok && k <= n; ++k) {
      const auto d = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      if ((d >> 6) != 0x2)
        ok = false;
      else
        cp = (cp << 6) | (d & 0x3f);
    }
    if (!ok) {
      out.push_back(0xfffd);
      ++i;
      continue;
    }
    out.push_back(cp);
    i += static_cast<std::size_t>(n) + 1;
  }
  return out;
}

void append_utf8(std::string& s, char32_t cp) {
  if (cp < 0x80) {
    s += static_cast<char>(cp);
  } else if (cp < 0x800) {
    s += static_cast<char>(0xc0 | (cp >> 6));
    s += static_cast<char>(0x80 | (cp & 0x3f));
  } else if (cp < 0x10000) {
    s += static_cast<char>(0xe0 | (cp >> 12));
    s += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
    s += static_cast<char>(0x80 | (cp & 0x3f));
  } else {
    s += static_cast<char>(0xf0 | (cp >> 18));
    s += static_cast<char>(0x80 | ((cp >> 12) & 0x3f));
    s += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
    s += static_cast<char>(0x80 | (cp & 0x3f));
  }
}
}  // namespace

struct TextRenderer::State {
  FT_MemoryRec_ memory{};
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  // Pen advance (26.6) of a string, with kerning; calls f(glyph index, pen x in 26.6) per glyph.
  template <class F>
  long layout(const std::vector<char32_t>& text, F&& f) {
    long pen = 0;
    FT_UInt previous = 0;
    for (char32_t cp : text) {
      FT_UInt glyph = FT_Get_Char_Index(face, static_cast<FT_ULong>(cp));
      if (glyph == 0) glyph = FT_Get_Char_Index(face, 0xfffd);
      if (previous && glyph && FT_HAS_KERNING(face)) {
        FT_Vector delta;
        if (FT_Get_Kerning(face, previous, glyph, FT_KERNING_DEFAULT, &delta) == 0) pen += delta.x;
      }
      if (FT_Load_Glyph(face, glyph, FT_LOAD_DEFAULT) != 0) continue;
      f(glyph, pen);
      pen += face->glyph->advance.x;
      previous = glyph;
    }
    return pen;
  }
};

TextRenderer::TextRenderer(const std::string& font_file, int pixel_size) : s_(std::make_unique<State>()) {
  s_->memory.alloc = ft_alloc;
  s_->memory.free = ft_free;
  s_->memory.realloc = ft_realloc;
  if (FT_New_Library(&s_->memory, &s_->library) != 0)
    throw RenderError("FreeType: cannot create a library (out of memory?)");
  FT_Add_Default_Modules(s_->library);
  if (FT_New_Face(s_->library, font_file.c_str(), 0, &s_->face) != 0) {
    FT_Done_Library(s_->library);
    throw IOError(font_file +
                  ": cannot read the font (a TrueType or OpenType file; Debian fonts-dejavu-core has "
                  "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf)");
  }
  if (FT_Set_Pixel_Sizes(s_->face, 0, static_cast<FT_UInt>(pixel_size)) != 0) {
    FT_Done_Face(s_->face);
    FT_Done_Library(s_->library);
    throw IOError(font_file + ": the font has no size of " + std::to_string(pixel_size) + " pixels");
  }
  ascender_ = static_cast<int>((s_->face->size->metrics.ascender + 63) / 64);
  descender_ = static_cast<int>((-s_->face->size->metrics.descender + 63) / 64);
}

TextRenderer::~TextRenderer() {
  FT_Done_Face(s_->face);
  FT_Done_Library(s_->library);
}

int TextRenderer::width(const std::string& utf8) {
  const long pen = s_->layout(decode_utf8(utf8), [](FT_UInt, long) {});
  return static_cast<int>((pen + 63) / 64);
}

std::string TextRenderer::fit(const std::string& utf8, int max_width) {
  if (width(utf8) <= max_width) return utf8;
  std::vector<char32_t> text = decode_utf8(utf8);
  while (!text.empty()) {
    text.pop_back();
    std::string s;
    for (char32_t cp : text) append_utf8(s, cp);
    s += "\u2026";
    if (width(s) <= max_width) return s;
  }
  return {};
}

void TextRenderer::draw(Image& image, const std::string& utf8, int x, int y, std::array<std::uint8_t, 3> color,
                        int clip_x0, int clip_x1) {
  clip_x0 = std::max(clip_x0, 0);
  clip_x1 = std::min(clip_x1, image.width);
  FT_Face face = s_->face;
  s_->layout(decode_utf8(utf8), [&](FT_UInt, long pen) {
    if (FT_Render_Glyph(face->glyph, FT_RENDER_MODE_NORMAL) != 0) return;
    const FT_Bitmap& b = face->glyph->bitmap;
    if (b.pixel_mode != FT_PIXEL_MODE_GRAY) return;
    const int left = x + static_cast<int>((pen + 32) / 64) + face->glyph->bitmap_left;
    const int top = y - face->glyph->bitmap_top;
    for (unsigned r = 0; r < b.rows; ++r) {
      const int py = top + static_cast<int>(r);
      if (py < 0 || py >= image.height) continue;
      for (unsigned c = 0; c < b.width; ++c) {
        const int px = left + static_cast<int>(c);
        if (px < clip_x0 || px >= clip_x1) continue;
        const int a = b.buffer[static_cast<long>(r) * b.pitch + c];
        if (a == 0) continue;
        std::uint8_t* p = &image.rgb[(static_cast<std::size_t>(py) * static_cast<std::size_t>(image.width) +
                                      static_cast<std::size_t>(px)) *
                                     3];
        for (int k = 0; k < 3; ++k)
          p[k] = static_cast<std::uint8_t>((p[k] * (255 - a) + color[static_cast<std::size_t>(k)] * a + 127) / 255);
      }
    }
  });
}

}  // namespace meshemd::render_detail
