// libpng behind RAII. libpng reports errors by longjmp; each setjmp lives in a small function whose locals are
// all trivial, so no destructor is skipped, and the caller turns the saved message into a RenderError.
#include "render/png.hpp"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>
#include <vector>

namespace tamale::render {
namespace {

struct ErrorText {
  char message[256] = "unknown libpng error";
};

extern "C" void on_png_error(png_structp png, png_const_charp msg) {
  auto* err = static_cast<ErrorText*>(png_get_error_ptr(png));
  std::snprintf(err->message, sizeof err->message, "%s", msg);
  std::longjmp(png_jmpbuf(png), 1);
}
extern "C" void on_png_warning(png_structp, png_const_charp) {}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

struct WriteHandle {
  png_structp png = nullptr;
  png_infop info = nullptr;
  explicit WriteHandle(ErrorText* err) {
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, on_png_error, on_png_warning);
    if (png) info = png_create_info_struct(png);
    if (!png || !info) throw RenderError("libpng: out of memory creating a write struct");
  }
  ~WriteHandle() { png_destroy_write_struct(&png, &info); }
  WriteHandle(const WriteHandle&) = delete;
  WriteHandle& operator=(const WriteHandle&) = delete;
};

struct ReadHandle {
  png_structp png = nullptr;
  png_infop info = nullptr;
  explicit ReadHandle(ErrorText* err) {
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, err, on_png_error, on_png_warning);
    if (png) info = png_create_info_struct(png);
    if (!png || !info) throw RenderError("libpng: out of memory creating a read struct");
  }
  ~ReadHandle() { png_destroy_read_struct(&png, &info, nullptr); }
  ReadHandle(const ReadHandle&) = delete;
  ReadHandle& operator=(const ReadHandle&) = delete;
};

// Only trivial locals between setjmp and any longjmp.
bool write_all(png_structp png, png_infop info, std::FILE* f, png_uint_32 w, png_uint_32 h, png_bytepp rows,
               png_textp text, int num_text) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, f);
  png_set_compression_level(png, 6);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB | PNG_FILTER_UP | PNG_FILTER_PAETH);
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (num_text > 0) png_set_text(png, info, text, num_text);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

bool read_header(png_structp png, png_infop info, std::FILE* f, png_uint_32* w, png_uint_32* h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, f);
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  *w = png_get_image_width(png, info);
  *h = png_get_image_height(png, info);
  return true;
}

bool read_rows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

File open_file(const std::filesystem::path& path, const char* mode, const char* what) {
  File f(std::fopen(path.c_str(), mode));
  if (!f) throw RenderError(std::string("cannot open ") + what + " " + path.string() + ": " + std::strerror(errno));
  return f;
}

}  // namespace

void write_png(const Image& img, const std::filesystem::path& path, const PngMetadata& meta) {
  if (img.width() <= 0 || img.height() <= 0) throw RenderError("write_png: empty image for " + path.string());
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  ErrorText err;
  {
    File f = open_file(tmp, "wb", "PNG for writing");
    WriteHandle h(&err);
    std::vector<png_bytep> rows(static_cast<std::size_t>(img.height()));
    for (int y = 0; y < img.height(); ++y)
      rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(img.data()) + static_cast<std::size_t>(y) *
                                                                                  static_cast<std::size_t>(img.width()) * 4;
    std::string keys[3] = {"Title", "Software", "Case hash"};
    std::string values[3] = {meta.title, meta.software, meta.case_hash};
    std::vector<png_text> text;
    for (int k = 0; k < 3; ++k) {
      if (values[k].empty()) continue;
      png_text t{};
      t.compression = PNG_TEXT_COMPRESSION_NONE;
      t.key = keys[k].data();
      t.text = values[k].data();
      t.text_length = values[k].size();
      text.push_back(t);
    }
    const bool ok = write_all(h.png, h.info, f.get(), static_cast<png_uint_32>(img.width()),
                              static_cast<png_uint_32>(img.height()), rows.data(), text.data(),
                              static_cast<int>(text.size()));
    if (!ok) {
      f.reset();
      std::filesystem::remove(tmp);
      throw RenderError("libpng: writing " + path.string() + ": " + err.message);
    }
    if (std::fflush(f.get()) != 0 || std::ferror(f.get())) {
      f.reset();
      std::filesystem::remove(tmp);
      throw RenderError("writing " + path.string() + ": " + std::strerror(errno));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw RenderError("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
}

Image read_png(const std::filesystem::path& path) {
  File f = open_file(path, "rb", "PNG for reading");
  ErrorText err;
  ReadHandle h(&err);
  png_uint_32 w = 0, hgt = 0;
  if (!read_header(h.png, h.info, f.get(), &w, &hgt))
    throw RenderError("libpng: reading " + path.string() + ": " + err.message);
  Image img(static_cast<int>(w), static_cast<int>(hgt));
  std::vector<png_bytep> rows(hgt);
  for (png_uint_32 y = 0; y < hgt; ++y) rows[y] = img.data() + static_cast<std::size_t>(y) * w * 4;
  if (!read_rows(h.png, h.info, rows.data())) throw RenderError("libpng: reading " + path.string() + ": " + err.message);
  return img;
}

std::string read_png_text(const std::filesystem::path& path) {
  File f = open_file(path, "rb", "PNG for reading");
  ErrorText err;
  ReadHandle h(&err);
  png_uint_32 w = 0, hgt = 0;
  if (!read_header(h.png, h.info, f.get(), &w, &hgt))
    throw RenderError("libpng: reading " + path.string() + ": " + err.message);
  png_textp text = nullptr;
  int n = 0;
  png_get_text(h.png, h.info, &text, &n);
  std::string out;
  for (int i = 0; i < n; ++i) out += std::string(text[i].key) + "=" + std::string(text[i].text) + "\n";
  return out;
}

}  // namespace tamale::render
