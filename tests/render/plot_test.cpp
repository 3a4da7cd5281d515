// Plots put their pixels where the data says: a known horizontal line, the axis box, labels, ticks, determinism.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <cmath>

#include "tests/render/scratch.hpp"
#include "render/colormap.hpp"
#include "render/plot.hpp"
#include "render/png.hpp"

namespace fs = std::filesystem;
using namespace tamale::render;

// Each test process removes its scratch directory when it ends.
namespace {
const auto* const kCleanup = tamale::test::remove_scratch_at_exit("tamale_plot_test_");
}  // namespace

namespace {
bool is_background(Rgba c) { return c.r > 250 && c.g > 250 && c.b > 250; }
bool is_dark(Rgba c) { return c.r < 100 && c.g < 100 && c.b < 100; }

// 800 × 500 unit axes [0, 1]² without grid, nothing drawn yet.
PlotSpec unit_axes_spec() {
  PlotSpec spec;
  spec.width = 800;
  spec.height = 500;
  spec.grid = false;
  spec.x = {"x [-]", false, 0.0, 1.0};
  spec.y = {"y [-]", false, 0.0, 1.0};
  return spec;
}

PlotSpec horizontal_line_spec() {
  PlotSpec spec = unit_axes_spec();
  spec.series.push_back({"", {0.0, 1.0}, {0.5, 0.5}, {0, 0, 0, 255}, LineStyle::solid, 2.0});
  return spec;
}
}  // namespace

TEST(NiceTicks, UseOneTwoFiveSteps) {
  EXPECT_EQ(nice_ticks(0, 10), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const auto t = nice_ticks(-0.037, 0.041);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t[1] - t[0], 0.02, 1e-12);
  EXPECT_EQ(t[1], 0.0);  // zero is exactly zero, not 1e-18
  EXPECT_EQ(format_tick(-0.02, 0.01), "\u22120.02");
  EXPECT_EQ(format_tick(0.0, 0.01), "0.00");
  EXPECT_EQ(format_tick(2000, 500), "2000");
}

TEST(Plot, HorizontalLineAtHalfHeightIsDarkOnThatRowOnly) {
  const RenderedPlot p = render_plot(horizontal_line_spec());
  ASSERT_EQ(p.image.width(), 800);
  ASSERT_EQ(p.image.height(), 500);
  const PixelBox& b = p.axes;
  ASSERT_LT(b.left, b.right);
  ASSERT_LT(b.top, b.bottom);
  const int row = static_cast<int>(std::lround(0.5 * (b.top + b.bottom)));
  // Away from the frame and its ticks (20 px inset), every column on the row is dark, everything 4 px off it is not.
  for (int x = b.left + 20; x < b.right - 20; ++x) {
    const bool dark = is_dark(p.image.at(x, row)) || is_dark(p.image.at(x, row - 1));
    ASSERT_TRUE(dark) << "x=" << x;
  }
  for (int y = b.top + 20; y < b.bottom - 20; ++y) {
    if (std::abs(y - row) <= 3) continue;
    for (int x = b.left + 20; x < b.right - 20; x += 3) ASSERT_TRUE(is_background(p.image.at(x, y))) << x << "," << y;
  }
}

TEST(Plot, LabelsAndTitleLeaveInk) {
  PlotSpec spec = horizontal_line_spec();
  spec.title = "Blade tip response";
  const RenderedPlot p = render_plot(spec);
  if (const char* dump = std::getenv("TAMALE_RENDER_DUMP")) write_png(p.image, fs::path(dump) / "labels.png");
  const auto ink_in = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += is_background(p.image.at(x, y)) ? 0 : 1;
    return n;
  };
  const PixelBox& b = p.axes;
  EXPECT_GT(ink_in(b.left, 0, b.right, b.top - 2), 100) << "title";
  EXPECT_GT(ink_in(b.left, b.bottom + 30, b.right, p.image.height()), 100) << "x label";
  EXPECT_GT(ink_in(0, b.top, b.left / 3, b.bottom), 30) << "y label (rotated)";
  EXPECT_GT(ink_in(b.left / 3, b.top, b.left - 2, b.bottom), 100) << "y tick labels";
}

TEST(Plot, StylesMarkersLegendLogAxisAndVlineDraw) {
  PlotSpec spec;
  spec.width = 640;
  spec.height = 400;
  spec.title = "PSD";
  spec.x = {"frequency [Hz]", false, {}, {}};
  spec.y = {"PSD [m²/Hz]", true, {}, {}};
  std::vector<double> f, psd;
  for (int i = 1; i < 400; ++i) {
    f.push_back(i * 10.0);
    psd.push_back(1e-12 / (1 + std::pow((i * 10.0 - 1310) / 40, 2)) + 1e-16);
  }
  spec.series.push_back({"PSD", f, psd, series_color(0), LineStyle::solid, 2.0});
  spec.series.push_back({"dashed", f, std::vector<double>(f.size(), 1e-14), series_color(1), LineStyle::dashed, 2.0});
  spec.series.push_back({"dotted", f, std::vector<double>(f.size(), 1e-15), series_color(2), LineStyle::dotted, 2.0});
  spec.series.push_back({"peaks", {1310.0}, {1e-12}, series_color(3), LineStyle::none, 2.0, Marker::circle});
  spec.vlines.push_back({2000.0, "cutoff 2000 Hz"});
  spec.annotations.push_back({1310.0, 1e-12, "1310 Hz"});
  const RenderedPlot p = render_plot(spec);
  EXPECT_EQ(p.image.width(), 640);
  EXPECT_EQ(p.image.height(), 400);
}

TEST(Plot, SameSpecGivesSameBytes) {
  PlotSpec spec = horizontal_line_spec();
  spec.series.push_back({"sine", {}, {}, series_color(1), LineStyle::dashed, 2.5});
  for (int i = 0; i <= 500; ++i) {
    spec.series.back().x.push_back(i / 500.0);
    spec.series.back().y.push_back(0.5 + 0.4 * std::sin(i / 20.0));
  }
  const fs::path dir = tamale::test::scratch_root("tamale_plot_test_");
  fs::create_directories(dir);
  write_png(render_plot(spec).image, dir / "a.png", {"t", "tamale", "h"});
  write_png(render_plot(spec).image, dir / "b.png", {"t", "tamale", "h"});
  const auto bytes = [](const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::string s(static_cast<std::size_t>(fs::file_size(p)), '\0');
    f.read(s.data(), static_cast<std::streamsize>(s.size()));
    return s;
  };
  EXPECT_EQ(bytes(dir / "a.png"), bytes(dir / "b.png"));
  const Image back = read_png(dir / "a.png");
  EXPECT_EQ(back.width(), 800);
  EXPECT_EQ(back.height(), 500);
}

TEST(Plot, BadInputThrowsClearly) {
  PlotSpec spec = horizontal_line_spec();
  spec.series[0].y.push_back(1.0);
  EXPECT_THROW(render_plot(spec), std::invalid_argument);
  spec = horizontal_line_spec();
  spec.font = "/no/such/font.ttf";
  EXPECT_THROW(render_plot(spec), RenderError);
  spec = horizontal_line_spec();
  spec.y.log = true;
  spec.y.min = -1.0;
  EXPECT_THROW(render_plot(spec), std::invalid_argument);
}

// A field on two triangles covering the axes, value = x: in bands each band's centre has the band's viridis colour,
// smooth it follows viridis continuously; the colour bar takes room right of the axes.
TEST(Plot, FieldMeshIsColouredByValueInBandsOrSmoothly) {
  PlotSpec spec = unit_axes_spec();
  spec.fields.push_back({{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {0, 1, 1, 0}, {{0, 1, 2}, {0, 2, 3}}});
  spec.color_bar = ColorBar{"value [-]", 0.0, 1.0, 4};
  const RenderedPlot banded = render_plot(spec);
  const PixelBox& b = banded.axes;
  EXPECT_LT(b.right, 800 - 90);  // room for the bar, its ticks and label
  const int row = (b.top + b.bottom) / 2;
  for (int band = 0; band < 4; ++band) {
    const int x = b.left + static_cast<int>((band + 0.5) / 4 * (b.right - b.left));
    const Rgba got = banded.image.at(x, row), want = viridis((band + 0.5) / 4);
    EXPECT_NEAR(got.r, want.r, 3) << band;
    EXPECT_NEAR(got.g, want.g, 3) << band;
    EXPECT_NEAR(got.b, want.b, 3) << band;
  }
  spec.color_bar->bands = 0;
  const RenderedPlot smooth = render_plot(spec);
  for (double v : {0.1, 0.37, 0.8}) {
    const int x = b.left + static_cast<int>(v * (b.right - b.left));
    const Rgba got = smooth.image.at(x, row), want = viridis(v);
    EXPECT_NEAR(got.r, want.r, 6) << v;
    EXPECT_NEAR(got.g, want.g, 6) << v;
    EXPECT_NEAR(got.b, want.b, 6) << v;
  }
  spec.fields[0].triangles.push_back({0, 1, 7});
  EXPECT_THROW(render_plot(spec), std::invalid_argument);
}
