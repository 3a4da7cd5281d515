// RGBA raster storage, source-over blending and the supersampling resolve.
#include "render/image.hpp"

#include <algorithm>
#include <cmath>

namespace tamale::render {

Image::Image(int width, int height, Rgba fill) : width_(width), height_(height) {
  if (width <= 0 || height <= 0)
    throw RenderError("image size must be positive, got " + std::to_string(width) + "x" + std::to_string(height));
  pixels_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  for (std::size_t i = 0; i < pixels_.size(); i += 4) {
    pixels_[i] = fill.r;
    pixels_[i + 1] = fill.g;
    pixels_[i + 2] = fill.b;
    pixels_[i + 3] = fill.a;
  }
}

Rgba Image::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) * 4;
  return {pixels_[i], pixels_[i + 1], pixels_[i + 2], pixels_[i + 3]};
}

void Image::set(int x, int y, Rgba c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) * 4;
  pixels_[i] = c.r;
  pixels_[i + 1] = c.g;
  pixels_[i + 2] = c.b;
  pixels_[i + 3] = c.a;
}

void Image::blend(int x, int y, Rgba c, double coverage) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const double a = std::clamp(coverage, 0.0, 1.0) * c.a / 255.0;
  if (a <= 0) return;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) * 4;
  const auto mix = [a](std::uint8_t dst, std::uint8_t src) {
    return static_cast<std::uint8_t>(std::lround(dst + (src - dst) * a));
  };
  pixels_[i] = mix(pixels_[i], c.r);
  pixels_[i + 1] = mix(pixels_[i + 1], c.g);
  pixels_[i + 2] = mix(pixels_[i + 2], c.b);
  pixels_[i + 3] = static_cast<std::uint8_t>(std::lround(pixels_[i + 3] + (255 - pixels_[i + 3]) * a));
}

Image Image::downsampled(int factor) const {
  if (factor <= 1) return *this;
  Image out(width_ / factor, height_ / factor);
  const int n = factor * factor;
  for (int y = 0; y < out.height_; ++y) {
    for (int x = 0; x < out.width_; ++x) {
      int sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < factor; ++dy) {
        const std::uint8_t* row = &pixels_[(static_cast<std::size_t>(y * factor + dy) * static_cast<std::size_t>(width_) +
                                            static_cast<std::size_t>(x * factor)) * 4];
        for (int dx = 0; dx < factor * 4; dx += 4)
          for (int k = 0; k < 4; ++k) sum[k] += row[dx + k];
      }
      const std::size_t o = (static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width_) + static_cast<std::size_t>(x)) * 4;
      for (int k = 0; k < 4; ++k) out.pixels_[o + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>((sum[k] + n / 2) / n);
    }
  }
  return out;
}

}  // namespace tamale::render
