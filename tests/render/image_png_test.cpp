// PNG round trip, metadata, determinism and error paths; the OSMesa context and the font loader on their own.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <cmath>

#include "tests/render/scratch.hpp"
#include "render/font.hpp"
#include "render/image.hpp"
#include "render/osmesa_context.hpp"
#include "render/png.hpp"

#include <GL/gl.h>

namespace fs = std::filesystem;
using namespace tamale::render;

// Each test process removes its scratch directory when it ends.
namespace {
const auto* const kCleanup = tamale::test::remove_scratch_at_exit("tamale_render_test_");
}  // namespace

namespace {
fs::path temp_dir() {
  fs::path d = tamale::test::scratch_root("tamale_render_test_");
  fs::create_directories(d);
  return d;
}
std::string bytes_of(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::string s(static_cast<std::size_t>(fs::file_size(p)), '\0');
  f.read(s.data(), static_cast<std::streamsize>(s.size()));
  return s;
}
}  // namespace

TEST(OsmesaContext, StartsHeadlessAndClears) {
  unsetenv("DISPLAY");
  OsmesaContext gl(64, 32);
  glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  const Image& img = gl.finish();
  EXPECT_EQ(img.width(), 64);
  EXPECT_EQ(img.height(), 32);
  EXPECT_EQ(img.at(10, 10), (Rgba{255, 0, 0, 255}));
  EXPECT_NE(OsmesaContext::renderer().find("llvmpipe"), std::string::npos) << OsmesaContext::renderer();
}

TEST(OsmesaContext, RowZeroIsTheTop) {
  OsmesaContext gl(40, 40);
  gl.use_pixel_coordinates();
  glClearColor(1, 1, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glColor3ub(0, 0, 255);
  glBegin(GL_QUADS);  // the top 10 rows in y-down pixel coordinates
  glVertex2d(0, 0); glVertex2d(40, 0); glVertex2d(40, 10); glVertex2d(0, 10);
  glEnd();
  const Image& img = gl.finish();
  EXPECT_EQ(img.at(20, 2), (Rgba{0, 0, 255, 255}));
  EXPECT_EQ(img.at(20, 37), (Rgba{255, 255, 255, 255}));
}

TEST(Png, RoundTripKeepsSizePixelsAndMetadata) {
  Image img(37, 21, {10, 20, 30, 255});
  img.set(3, 4, {200, 100, 50, 255});
  const fs::path p = temp_dir() / "round.png";
  write_png(img, p, {"A title", "tamale test", "abc123"});
  const Image back = read_png(p);
  ASSERT_EQ(back.width(), 37);
  ASSERT_EQ(back.height(), 21);
  EXPECT_EQ(back.at(3, 4), (Rgba{200, 100, 50, 255}));
  EXPECT_EQ(back.at(0, 0), (Rgba{10, 20, 30, 255}));
  const std::string text = read_png_text(p);
  EXPECT_NE(text.find("Title=A title"), std::string::npos) << text;
  EXPECT_NE(text.find("Software=tamale test"), std::string::npos) << text;
  EXPECT_NE(text.find("Case hash=abc123"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
}

TEST(Png, SameImageGivesSameBytes) {
  Image img(50, 40, {255, 255, 255, 255});
  for (int i = 0; i < 40; ++i) img.set(i, i, {0, 0, 0, 255});
  const fs::path a = temp_dir() / "a.png", b = temp_dir() / "b.png";
  write_png(img, a, {"t", "tamale", "h"});
  write_png(img, b, {"t", "tamale", "h"});
  EXPECT_EQ(bytes_of(a), bytes_of(b));
}

TEST(Png, UnwritablePathThrowsNamingIt) {
  const Image img(8, 8);
  try {
    write_png(img, "/nonexistent-dir/sub/x.png");
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/sub/x.png"), std::string::npos) << e.what();
  }
}

TEST(Png, ReadingANonPngThrows) {
  const fs::path p = temp_dir() / "not.png";
  std::ofstream(p) << "this is not a png file at all";
  EXPECT_THROW(read_png(p), RenderError);
}

TEST(Font, MissingFontThrowsNamingThePath) {
  try {
    Font f("/no/such/font.ttf");
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/font.ttf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fonts-dejavu-core"), std::string::npos) << e.what();
  }
}

TEST(Font, NonFontFileThrows) {
  const fs::path p = temp_dir() / "fake.ttf";
  std::ofstream(p) << "nope";
  EXPECT_THROW(Font f(p), RenderError);
}

TEST(Font, DrawsInkInsideTheTextBoxOnly) {
  const Font font;
  Image img(300, 80);
  const TextExtent e = font.measure("Time [ms] ζ µ", 30);
  EXPECT_GT(e.width, 100);
  font.draw(img, "Time [ms] ζ µ", 30, 20, 10, {0, 0, 0, 255}, Anchor::top_left);
  int inside = 0, outside = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const bool ink = img.at(x, y).r < 128;
      const bool in_box = x >= 18 && x < 22 + e.width && y >= 10 && y < 10 + e.ascent + e.descent;
      (in_box ? inside : outside) += ink ? 1 : 0;
    }
  EXPECT_GT(inside, 200);
  EXPECT_EQ(outside, 0);
}
