// Line plots in the style of the paper's Figs. 4-13 (time histories, envelopes, peak markers) and Fig. 6 (PSD on a
// log axis with labelled peaks and a cutoff line), plus filled polygons for 2-D mesh sections (Fig. 3).
// Geometry goes through OSMesa with supersampling (anti-aliasing); text is FreeType at the final resolution.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "render/font.hpp"
#include "render/image.hpp"

namespace tamale::render {

enum class LineStyle { solid, dashed, dotted, none };
enum class Marker { none, circle, square, triangle_up, triangle_down };

/// One curve (or marker set) in data units.
struct Series {
  std::string label;                 ///< legend entry; empty keeps it out of the legend
  std::vector<double> x, y;          ///< data, same length
  Rgba color{0, 0, 0, 255};
  LineStyle style = LineStyle::solid;
  double line_width = 2.5;           ///< [px]
  Marker marker = Marker::none;
  double marker_size = 11;           ///< [px], across
};

/// A filled polygon in data units (mesh sections): convex faces such as hexahedron faces.
struct Polygon {
  std::vector<std::array<double, 2>> points;
  Rgba fill{200, 200, 200, 255};
  Rgba edge{40, 40, 40, 255};
  double edge_width = 1.2;           ///< [px]; 0 draws no edge
};

/// A full-height vertical line (e.g. the filter cutoff frequency), labelled at its top.
struct VerticalLine {
  double x = 0;
  std::string label;
  Rgba color{90, 90, 90, 255};
  LineStyle style = LineStyle::dashed;
  double line_width = 2;             ///< [px]
};

/// Text anchored just above a data point (e.g. "1310 Hz" over a spectral peak).
struct Annotation {
  double x = 0, y = 0;
  std::string text;
  Rgba color{0, 0, 0, 255};
};

/// A scalar field on triangles in data units (contour pictures), coloured through viridis by the plot's ColorBar
/// range: smoothly (the value interpolated linearly across each triangle, then mapped) or in equal bands (filled
/// contours whose boundaries are the exact iso-lines of the piecewise-linear field).
struct FieldMesh {
  std::vector<std::array<double, 2>> points;  ///< vertices in data units
  std::vector<double> values;                 ///< one per vertex
  std::vector<std::array<int, 3>> triangles;  ///< vertex indices
};

/// The colour scale of the plot's fields, drawn as a bar right of the axes with ticks and a label.
struct ColorBar {
  std::string label;                 ///< with units, e.g. "relative Mach number"
  std::optional<double> min, max;    ///< value range; otherwise the fields' range
  int bands = 0;                     ///< 0: smooth; n > 0: n equal colour bands (filled contours)
};

struct AxisSpec {
  std::string label;                 ///< with units, e.g. "time [ms]"
  bool log = false;                  ///< base-10 axis, ticks at decades
  std::optional<double> min, max;    ///< fixed limits; otherwise the data range widened to nice ticks
};

enum class LegendPlace { automatic, top_right, top_left, bottom_right, bottom_left };

struct PlotSpec {
  int width = 1600, height = 1000;   ///< output size [px]
  std::string title;
  AxisSpec x, y;
  std::vector<Series> series;        ///< drawn in order, later on top
  std::vector<FieldMesh> fields;     ///< drawn first (below polygons and series); coloured by color_bar
  std::optional<ColorBar> color_bar; ///< shown when set or when there are fields
  std::vector<Polygon> polygons;     ///< drawn below the series
  std::vector<VerticalLine> vlines;
  std::vector<Annotation> annotations;
  bool grid = true;                  ///< light lines at the major ticks
  bool equal_aspect = false;         ///< one data unit is as long in x as in y (sections)
  LegendPlace legend = LegendPlace::automatic;  ///< automatic: the corner covering the fewest data points
  std::filesystem::path font = default_font_path();
  int supersample = 3;               ///< GL pass at this multiple of the size, box-filtered down
  double text_scale = 0;             ///< text and margin size relative to 1600x1000; 0: min(width/1600, height/1000)
};

/// The axes rectangle in output pixels: data x maps left..right, data y bottom..top.
struct PixelBox {
  int left = 0, top = 0, right = 0, bottom = 0;
};

struct RenderedPlot {
  Image image;
  PixelBox axes;
};

/// Draws the plot. Throws RenderError (no font, no GL context) or std::invalid_argument (bad spec).
RenderedPlot render_plot(const PlotSpec& spec);

/// Tick positions at 1, 2 or 5 x 10^k steps covering [lo, hi] with about `target` intervals (lo < hi).
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

/// A tick label for value v on an axis of the given step: fixed decimals from the step, "−" for negatives.
std::string format_tick(double v, double step);

}  // namespace tamale::render
