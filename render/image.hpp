// An 8-bit RGBA raster, rows top to bottom: what every renderer here produces and png.hpp writes.
// Also the error type of render/ and the small CPU compositing helpers (text, downsampling) work on it.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace tamale::render {

/// Any failure in render/: missing font, no GL context, unwritable file. The message names the cause.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One straight-alpha colour.
struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

/// Row-major RGBA pixels, (0, 0) the top-left corner.
class Image {
 public:
  Image() = default;
  Image(int width, int height, Rgba fill = {255, 255, 255, 255});

  int width() const { return width_; }
  int height() const { return height_; }
  Rgba at(int x, int y) const;
  void set(int x, int y, Rgba c);
  /// Blends c over the pixel with coverage in [0, 1] times c.a (source-over); ignores pixels outside.
  void blend(int x, int y, Rgba c, double coverage);
  std::uint8_t* data() { return pixels_.data(); }
  const std::uint8_t* data() const { return pixels_.data(); }

  /// Box-filter reduction by an integer factor (the supersampling resolve of the GL renderers).
  Image downsampled(int factor) const;

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> pixels_;
};

}  // namespace tamale::render
