// FreeType behind RAII: one library and one face per Font. Strings are UTF-8 (µ, ζ, ω, · appear in labels);
// rotated text (the y-axis label) is drawn into a scratch coverage mask and transposed, which keeps hinting intact.
#include "render/font.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <cmath>
#include <cstdlib>
#include <vector>

namespace tamale::render {

std::filesystem::path default_font_path() {
  if (const char* env = std::getenv("TAMALE_FONT"); env && *env) return env;
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

namespace {

std::vector<char32_t> decode_utf8(const std::string& s) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    int extra = 0;
    char32_t cp = c;
    if (c >= 0xF0) { extra = 3; cp = c & 0x07u; }
    else if (c >= 0xE0) { extra = 2; cp = c & 0x0Fu; }
    else if (c >= 0xC0) { extra = 1; cp = c & 0x1Fu; }
    ++i;
    for (int k = 0; k < extra && i < s.size(); ++k, ++i) cp = (cp << 6) | (static_cast<unsigned char>(s[i]) & 0x3Fu);
    out.push_back(cp);
  }
  return out;
}

// A coverage mask of a whole string, baseline at row `ascent`.
struct Mask {
  int width = 0, height = 0, ascent = 0;  ///< width: advance box; stride: allocated row, with overhang
  int stride = 0;
  std::vector<std::uint8_t> a;
};

}  // namespace

struct Font::Impl {
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
  ~Impl() {
    if (face) FT_Done_Face(face);
    if (lib) FT_Done_FreeType(lib);
  }

  void set_size(int px) const {
    if (FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(px)) != 0) throw RenderError("FreeType: cannot set size");
  }

  /// Kerning between two glyphs [1/64 px], 0 without kerning data; measure and rasterize place glyphs alike.
  long kerning(FT_UInt prev, FT_UInt gi) const {
    if (!prev || !gi || !FT_HAS_KERNING(face)) return 0;
    FT_Vector k;
    FT_Get_Kerning(face, prev, gi, FT_KERNING_DEFAULT, &k);
    return k.x;
  }

  TextExtent measure(const std::vector<char32_t>& text, int px) const {
    set_size(px);
    TextExtent e;
    e.ascent = static_cast<int>(face->size->metrics.ascender >> 6);
    e.descent = static_cast<int>(-(face->size->metrics.descender >> 6));
    long pen = 0;
    FT_UInt prev = 0;
    for (char32_t cp : text) {
      const FT_UInt gi = FT_Get_Char_Index(face, cp);
      pen += kerning(prev, gi);
      if (FT_Load_Glyph(face, gi, FT_LOAD_DEFAULT) == 0) pen += face->glyph->advance.x;
      prev = gi;
    }
    e.width = static_cast<int>((pen + 63) >> 6);
    return e;
  }

  Mask rasterize(const std::vector<char32_t>& text, int px) const {
    const TextExtent e = measure(text, px);
    Mask m;
    m.ascent = e.ascent;
    m.width = e.width;
    m.stride = e.width + px;  // room for glyphs overhanging their advance
    m.height = e.ascent + e.descent;
    m.a.assign(static_cast<std::size_t>(m.stride) * static_cast<std::size_t>(m.height), 0);
    long pen = 0;
    FT_UInt prev = 0;
    for (char32_t cp : text) {
      const FT_UInt gi = FT_Get_Char_Index(face, cp);
      pen += kerning(prev, gi);
      prev = gi;
      if (FT_Load_Glyph(face, gi, FT_LOAD_RENDER) != 0) continue;
      const FT_GlyphSlot g = face->glyph;
      const FT_Bitmap& bm = g->bitmap;
      const int x0 = static_cast<int>(pen >> 6) + g->bitmap_left;
      const int y0 = m.ascent - g->bitmap_top;
      for (unsigned r = 0; r < bm.rows; ++r) {
        for (unsigned c = 0; c < bm.width; ++c) {
          const int x = x0 + static_cast<int>(c), y = y0 + static_cast<int>(r);
          if (x < 0 || y < 0 || x >= m.stride || y >= m.height) continue;
          auto& dst = m.a[static_cast<std::size_t>(y) * static_cast<std::size_t>(m.stride) + static_cast<std::size_t>(x)];
          const std::uint8_t src = bm.buffer[static_cast<long>(r) * bm.pitch + static_cast<long>(c)];
          dst = std::max(dst, src);
        }
      }
      pen += g->advance.x;
    }
    return m;
  }
};

Font::Font(const std::filesystem::path& path) : impl_(std::make_unique<Impl>()), path_(path) {
  if (!std::filesystem::is_regular_file(path))
    throw RenderError("font not found: " + path.string() +
                      " (install fonts-dejavu-core, or point TAMALE_FONT at a .ttf file)");
  if (FT_Init_FreeType(&impl_->lib) != 0) throw RenderError("FreeType: cannot initialise the library");
  if (FT_New_Face(impl_->lib, path.c_str(), 0, &impl_->face) != 0)
    throw RenderError("FreeType: cannot load a font face from " + path.string());
}

Font::~Font() = default;
Font::Font(Font&&) noexcept = default;
Font& Font::operator=(Font&&) noexcept = default;

TextExtent Font::measure(const std::string& utf8, int px) const { return impl_->measure(decode_utf8(utf8), px); }

void Font::draw(Image& img, const std::string& utf8, int px, double x, double y, Rgba color, Anchor anchor,
                bool rotate_ccw) const {
  const Mask m = impl_->rasterize(decode_utf8(utf8), px);
  // Box of the unrotated text relative to its top-left, then the anchor offset in the same frame.
  const int bw = m.width, bh = m.height;
  double ax = 0, ay = 0;
  switch (anchor) {
    case Anchor::top_left: break;
    case Anchor::top_center: ax = bw / 2.0; break;
    case Anchor::top_right: ax = bw; break;
    case Anchor::middle_left: ay = bh / 2.0; break;
    case Anchor::center: ax = bw / 2.0; ay = bh / 2.0; break;
    case Anchor::middle_right: ax = bw; ay = bh / 2.0; break;
    case Anchor::bottom_left: ay = bh; break;
    case Anchor::bottom_center: ax = bw / 2.0; ay = bh; break;
    case Anchor::bottom_right: ax = bw; ay = bh; break;
    case Anchor::baseline_left: ay = m.ascent; break;
  }
  const auto stride = static_cast<std::size_t>(m.stride);
  const int full_w = m.stride;
  for (int r = 0; r < bh; ++r) {
    for (int c = 0; c < full_w; ++c) {
      const std::uint8_t a = m.a[static_cast<std::size_t>(r) * stride + static_cast<std::size_t>(c)];
      if (!a) continue;
      int px_x = 0, px_y = 0;
      if (!rotate_ccw) {
        px_x = static_cast<int>(std::lround(x - ax)) + c;
        px_y = static_cast<int>(std::lround(y - ay)) + r;
      } else {
        // Rotated 90° counter-clockwise: text column c goes up the image, row r goes right.
        px_x = static_cast<int>(std::lround(x - ay)) + r;
        px_y = static_cast<int>(std::lround(y + ax)) - c;
      }
      img.blend(px_x, px_y, color, a / 255.0);
    }
  }
}

}  // namespace tamale::render
