// Text through FreeType (anti-aliased glyph coverage blended onto an Image), with a DejaVu face by default.
// Text is composited on the CPU after the GL pass, so it is drawn at the final resolution, not supersampled.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "render/image.hpp"

namespace tamale::render {

/// Where the default face is looked for: $TAMALE_FONT if set, else DejaVuSans from fonts-dejavu-core.
std::filesystem::path default_font_path();

/// Which point of the text box sits at the given (x, y).
enum class Anchor { top_left, top_center, top_right, middle_left, center, middle_right, bottom_left, bottom_center,
                    bottom_right, baseline_left };

/// Extent of a string in pixels.
struct TextExtent {
  int width = 0;    ///< advance width [px]
  int ascent = 0;   ///< above the baseline [px]
  int descent = 0;  ///< below the baseline [px], positive
};

/// One FreeType face (RAII over FT_Library + FT_Face). Not thread-safe; one per thread.
class Font {
 public:
  /// Loads the face. Throws RenderError naming the path when it is missing or not a font.
  explicit Font(const std::filesystem::path& path = default_font_path());
  ~Font();
  Font(Font&&) noexcept;
  Font& operator=(Font&&) noexcept;

  /// Size of UTF-8 text at pixel height px.
  TextExtent measure(const std::string& utf8, int px) const;
  /// Draws UTF-8 text at pixel height px with its anchor point at (x, y); rotate_ccw draws it reading bottom to top.
  void draw(Image& img, const std::string& utf8, int px, double x, double y, Rgba color, Anchor anchor = Anchor::baseline_left,
            bool rotate_ccw = false) const;
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_;
};

}  // namespace tamale::render
