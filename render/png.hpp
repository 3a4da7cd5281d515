// PNG files through libpng, the only place that touches its setjmp error handling. Output is byte-for-byte
// deterministic: fixed compression settings, text chunks only, no tIME chunk, so figures can be diffed and hashed.
#pragma once

#include <filesystem>
#include <string>

#include "render/image.hpp"

namespace tamale::render {

/// Text chunks written into every figure.
struct PngMetadata {
  std::string title;                  ///< "Title"
  std::string software = "tamale";    ///< "Software"
  std::string case_hash;              ///< "Case hash" (SHA-256 of the case file; omitted when empty)
};

/// Writes img as 8-bit RGBA PNG to path (via path.tmp, renamed when complete). Throws RenderError on failure.
void write_png(const Image& img, const std::filesystem::path& path, const PngMetadata& meta = {});

/// Reads an 8-bit RGB/RGBA PNG (what write_png produces); for tests and comparisons. Throws RenderError.
Image read_png(const std::filesystem::path& path);

/// Reads the text chunks of a PNG as key=value lines.
std::string read_png_text(const std::filesystem::path& path);

}  // namespace tamale::render
