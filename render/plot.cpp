// Line-plot layout and drawing. Layout (margins from measured tick labels, nice ticks, legend corner) is done first
// in output pixels; one GL pass at `supersample` times the size draws grid, polygons, curves, markers and frame,
// and text is composited after the box-filter resolve. Dashes and dots are cut on the CPU by arc length, so the
// pattern runs continuously along densely sampled curves (GL line stipple restarts per segment with wide lines).
#include "render/plot.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "render/colormap.hpp"
#include "render/osmesa_context.hpp"

namespace tamale::render {

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double raw = (hi - lo) / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw * 0.999) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (int k = 0;; ++k) {
    const double v = first + k * step;
    if (v > hi + step * 1e-9) break;
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

std::string format_tick(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(std::abs(step)) + 1e-9)));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v));
  const bool zero = std::all_of(buf, buf + std::char_traits<char>::length(buf), [](char c) { return c == '0' || c == '.'; });
  return (v < 0 && !zero ? "\u2212" : "") + std::string(buf);
}

namespace {

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v, bool log) {
    if (!std::isfinite(v) || (log && v <= 0)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

// An axis after layout: its limits (in log10 for log axes) and ticks with labels.
struct AxisLayout {
  bool log = false;
  double lo = 0, hi = 1;                ///< limits, log10 of the data for log axes
  std::vector<double> ticks;            ///< major tick positions, same space as lo/hi
  std::vector<double> minor;            ///< minor ticks (log axes: 2..9 x 10^k)
  std::vector<std::string> labels;      ///< for linear axes; log axes draw 10^k
  double map(double v) const { return ((log ? std::log10(v) : v) - lo) / (hi - lo); }
};

AxisLayout layout_axis(const AxisSpec& spec, Range r) {
  AxisLayout a;
  a.log = spec.log;
  if (!r.valid()) r = spec.log ? Range{1, 10} : Range{0, 1};
  if (spec.min) r.lo = *spec.min;
  if (spec.max) r.hi = *spec.max;
  if (spec.log) {
    if (r.lo <= 0 || r.hi <= 0) throw std::invalid_argument("log axis '" + spec.label + "' needs positive limits");
    double lo = std::log10(r.lo), hi = std::log10(r.hi);
    if (hi - lo < 1e-12) { lo -= 0.5; hi += 0.5; }
    a.lo = spec.min ? lo : std::floor(lo + 1e-9);
    a.hi = spec.max ? hi : std::ceil(hi - 1e-9);
    const int decades = static_cast<int>(std::ceil(a.hi) - std::floor(a.lo));
    const int every = decades > 16 ? 4 : decades > 8 ? 2 : 1;
    for (double k = std::ceil(a.lo - 1e-9); k <= a.hi + 1e-9; k += 1) {
      if (static_cast<long>(k) % every == 0) a.ticks.push_back(k);
      if (every == 1)
        for (int m = 2; m <= 9; ++m)
          if (const double v = k + std::log10(m); v > a.lo && v < a.hi) a.minor.push_back(v);
    }
    return a;
  }
  double lo = r.lo, hi = r.hi;
  if (hi - lo <= std::abs(hi) * 1e-12 || hi - lo <= 0) {
    const double d = std::abs(hi) > 0 ? std::abs(hi) * 0.1 : 1.0;
    lo -= d;
    hi += d;
  }
  std::vector<double> t = nice_ticks(lo, hi);
  const double step = t.size() > 1 ? t[1] - t[0] : (hi - lo);
  a.lo = spec.min ? lo : std::floor(lo / step + 1e-9) * step;
  a.hi = spec.max ? hi : std::ceil(hi / step - 1e-9) * step;
  a.ticks = nice_ticks(a.lo, a.hi);
  for (double v : a.ticks) a.labels.push_back(format_tick(v, step));
  return a;
}

// Cuts a pixel-space polyline into the pieces of a dash pattern (on, off, on, off... lengths in px).
std::vector<std::vector<std::array<double, 2>>> dash(const std::vector<std::array<double, 2>>& pts,
                                                      const std::vector<double>& pattern) {
  std::vector<std::vector<std::array<double, 2>>> pieces;
  if (pts.size() < 2) return pieces;
  std::size_t k = 0;
  double left = pattern[0];
  bool on = true;
  std::vector<std::array<double, 2>> cur{pts[0]};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    std::array<double, 2> a = pts[i - 1];
    const std::array<double, 2> b = pts[i];
    double seg = std::hypot(b[0] - a[0], b[1] - a[1]);
    while (seg > left) {
      const double f = left / seg;
      const std::array<double, 2> m{a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f};
      if (on) {
        cur.push_back(m);
        pieces.push_back(std::move(cur));
      }
      cur = {m};
      on = !on;
      seg -= left;
      a = m;
      k = (k + 1) % pattern.size();
      left = pattern[k];
    }
    left -= seg;
    if (on) cur.push_back(b);
  }
  if (on && cur.size() > 1) pieces.push_back(std::move(cur));
  return pieces;
}

void set_color(Rgba c) { glColor4ub(c.r, c.g, c.b, c.a); }

void draw_disc(double x, double y, double radius) {
  glBegin(GL_TRIANGLE_FAN);
  glVertex2d(x, y);
  const int n = 24;
  for (int i = 0; i <= n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    glVertex2d(x + radius * std::cos(t), y + radius * std::sin(t));
  }
  glEnd();
}

// A polyline in output pixels; GL scales to the supersampled buffer, so widths are multiplied by ss.
void draw_polyline(const std::vector<std::array<double, 2>>& pts, LineStyle style, double width, Rgba color, int ss) {
  if (style == LineStyle::none || pts.size() < 2) return;
  set_color(color);
  glLineWidth(static_cast<float>(width * ss));
  if (style == LineStyle::dotted) {
    // Round dots spaced 2.5 widths apart along the arc.
    for (const auto& piece : dash(pts, {0.01, width * 2.5})) draw_disc(piece[0][0], piece[0][1], width * 0.6);
    return;
  }
  const auto strip = [](const std::vector<std::array<double, 2>>& p) {
    glBegin(GL_LINE_STRIP);
    for (const auto& q : p) glVertex2d(q[0], q[1]);
    glEnd();
  };
  if (style == LineStyle::solid) {
    strip(pts);
    return;
  }
  for (const auto& piece : dash(pts, {width * 6, width * 3.5})) strip(piece);
}

void draw_marker(Marker m, double x, double y, double size, Rgba fill) {
  const double r = size / 2;
  const Rgba outline{0, 0, 0, 255};
  const auto shape = [&](double rr, GLenum mode) {
    switch (m) {
      case Marker::circle: {
        glBegin(mode == GL_POLYGON ? GL_TRIANGLE_FAN : GL_LINE_LOOP);
        for (int i = 0; i < 24; ++i) {
          const double t = 2 * std::numbers::pi * i / 24;
          glVertex2d(x + rr * std::cos(t), y + rr * std::sin(t));
        }
        glEnd();
        break;
      }
      case Marker::square:
        glBegin(mode);
        glVertex2d(x - rr, y - rr); glVertex2d(x + rr, y - rr); glVertex2d(x + rr, y + rr); glVertex2d(x - rr, y + rr);
        glEnd();
        break;
      case Marker::triangle_up:
      case Marker::triangle_down: {
        const double s = m == Marker::triangle_up ? 1.0 : -1.0;  // pixel y points down
        glBegin(mode);
        glVertex2d(x, y - s * rr * 1.15); glVertex2d(x + rr, y + s * rr * 0.7); glVertex2d(x - rr, y + s * rr * 0.7);
        glEnd();
        break;
      }
      case Marker::none: break;
    }
  };
  set_color(outline);
  shape(r + 1.2, GL_POLYGON);
  set_color(fill);
  shape(r - 0.3, GL_POLYGON);
}

struct Layout {
  PixelBox box;
  AxisLayout ax, ay;
  int tick_px = 0, label_px = 0, title_px = 0, legend_px = 0;
  double px(double x) const { return box.left + ax.map(x) * (box.right - box.left); }
  double py(double y) const { return box.bottom - ay.map(y) * (box.bottom - box.top); }
};

// The colour scale of the fields: value range, bar ticks, and the texture coordinate of a value. Colours come from a
// 1-D texture (viridis) so that a triangle's colour is the colormap of the linearly interpolated value, not a blend
// of its corners' colours; bands use nearest sampling of one texel per band, which cuts them at exact iso-lines.
struct ColorScale {
  bool shown = false;
  double lo = 0, hi = 1;
  int bands = 0;
  std::string label;
  std::vector<double> ticks;
  std::vector<std::string> labels;
  int texels() const { return bands > 0 ? bands : 256; }
  double coord(double v) const {
    const double s = std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
    return bands > 0 ? s : (0.5 + s * 255) / 256;
  }
};

ColorScale color_scale_of(const PlotSpec& spec) {
  ColorScale c;
  c.shown = spec.color_bar.has_value() || !spec.fields.empty();
  if (!c.shown) return c;
  const ColorBar bar = spec.color_bar.value_or(ColorBar{});
  Range r;
  for (const auto& f : spec.fields)
    for (double v : f.values) r.add(v, false);
  if (!r.valid()) r = Range{0, 1};
  c.lo = bar.min.value_or(r.lo);
  c.hi = bar.max.value_or(r.hi);
  if (!(c.hi > c.lo)) {
    const double d = std::abs(c.hi) > 0 ? std::abs(c.hi) * 0.05 : 1.0;
    c.lo -= d;
    c.hi += d;
  }
  c.bands = std::clamp(bar.bands, 0, 256);
  c.label = bar.label;
  c.ticks = nice_ticks(c.lo, c.hi, 6);
  const double step = c.ticks.size() > 1 ? c.ticks[1] - c.ticks[0] : c.hi - c.lo;
  for (double v : c.ticks) c.labels.push_back(format_tick(v, step));
  return c;
}

// Uploads the colormap texture of the scale into the current GL context, bound to GL_TEXTURE_1D.
unsigned upload_colormap(const ColorScale& c) {
  const int n = c.texels();
  std::vector<std::uint8_t> texels(static_cast<std::size_t>(n) * 4);
  for (int i = 0; i < n; ++i) {
    const Rgba col = viridis(c.bands > 0 ? (i + 0.5) / n : i / (n - 1.0));
    texels[4 * i] = col.r;
    texels[4 * i + 1] = col.g;
    texels[4 * i + 2] = col.b;
    texels[4 * i + 3] = 255;
  }
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_1D, tex);
  const GLint filter = c.bands > 0 ? GL_NEAREST : GL_LINEAR;
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA8, n, 0, GL_RGBA, GL_UNSIGNED_BYTE, texels.data());
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
  return tex;
}

std::string decade_label(double k) { return std::to_string(static_cast<long>(std::lround(k))); }

int text_width_of_ticks(const Font& font, const AxisLayout& a, int px) {
  int w = 0;
  if (a.log) {
    for (double k : a.ticks)
      w = std::max(w, font.measure("10", px).width + font.measure(decade_label(k), px * 7 / 10).width + 2);
  } else {
    for (const auto& s : a.labels) w = std::max(w, font.measure(s, px).width);
  }
  return w;
}

// Draws a log-axis label 10^k with (x, y) the anchor of the whole label.
void draw_decade(Image& img, const Font& font, double k, int px, double x, double y, Anchor anchor, Rgba c) {
  const std::string e = decade_label(k);
  const int sp = px * 7 / 10;
  const int wb = font.measure("10", px).width, we = font.measure(e, sp).width;
  const int w = wb + we + 2;
  const TextExtent ext = font.measure("10", px);
  double left = x, base = y;
  if (anchor == Anchor::middle_right) {
    left = x - w;
    base = y + (ext.ascent - ext.descent) / 2.0 + px * 0.1;
  } else {  // top_center
    left = x - w / 2.0;
    base = y + ext.ascent;
  }
  font.draw(img, "10", px, left, base, c, Anchor::baseline_left);
  font.draw(img, e, sp, left + wb + 2, base - px * 0.45, c, Anchor::baseline_left);
}

}  // namespace

RenderedPlot render_plot(const PlotSpec& spec) {
  if (spec.width < 64 || spec.height < 64) throw std::invalid_argument("plot size must be at least 64x64 px");
  for (const auto& s : spec.series)
    if (s.x.size() != s.y.size()) throw std::invalid_argument("series '" + s.label + "' has x and y of different length");
  for (const auto& f : spec.fields) {
    if (f.values.size() != f.points.size()) throw std::invalid_argument("field mesh has points and values of different length");
    for (const auto& t : f.triangles)
      for (int k : t)
        if (k < 0 || static_cast<std::size_t>(k) >= f.points.size())
          throw std::invalid_argument("field mesh triangle refers to vertex " + std::to_string(k) + " of " +
                                      std::to_string(f.points.size()));
  }
  const Font font(spec.font);
  const int ss = std::clamp(spec.supersample, 1, 4);

  Layout L;
  const double scale = spec.text_scale > 0 ? spec.text_scale : std::min(spec.width / 1600.0, spec.height / 1000.0);
  L.tick_px = std::max(10, static_cast<int>(std::lround(24 * scale)));
  L.label_px = std::max(11, static_cast<int>(std::lround(28 * scale)));
  L.title_px = std::max(12, static_cast<int>(std::lround(32 * scale)));
  L.legend_px = std::max(10, static_cast<int>(std::lround(24 * scale)));

  Range rx, ry;
  for (const auto& s : spec.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      rx.add(s.x[i], spec.x.log);
      ry.add(s.y[i], spec.y.log);
    }
  for (const auto& p : spec.polygons)
    for (const auto& q : p.points) {
      rx.add(q[0], spec.x.log);
      ry.add(q[1], spec.y.log);
    }
  for (const auto& f : spec.fields)
    for (const auto& q : f.points) {
      rx.add(q[0], spec.x.log);
      ry.add(q[1], spec.y.log);
    }
  for (const auto& v : spec.vlines) rx.add(v.x, spec.x.log);
  if (spec.y.log && ry.valid() && !spec.y.min) ry.lo = std::max(ry.lo, ry.hi * 1e-12);
  if (!spec.y.log && ry.valid() && !spec.y.min && !spec.y.max && !spec.equal_aspect) {
    const double pad = (ry.hi - ry.lo) * 0.04;
    ry.lo -= pad;
    ry.hi += pad;
  }
  L.ax = layout_axis(spec.x, rx);
  L.ay = layout_axis(spec.y, ry);

  const int pad = static_cast<int>(std::lround(18 * scale)) + 4;
  L.box.left = pad + L.label_px + pad + text_width_of_ticks(font, L.ay, L.tick_px) + pad / 2;
  L.box.right = spec.width - pad - std::max(text_width_of_ticks(font, L.ax, L.tick_px) / 2, pad);
  // The colour bar, right of the axes: gap, bar, tick labels, rotated label.
  const ColorScale cscale = color_scale_of(spec);
  const double tick = 12 * scale + 4, minor_tick = tick * 0.55;
  const double gap = tick * 0.6 + 4;
  const int bar_w = static_cast<int>(std::lround(34 * scale)) + 4;
  int bar_tick_w = 0;
  for (const auto& s : cscale.labels) bar_tick_w = std::max(bar_tick_w, font.measure(s, L.tick_px).width);
  if (cscale.shown)
    L.box.right -= bar_w + static_cast<int>(gap) + bar_tick_w + pad / 2 + (cscale.label.empty() ? 0 : L.label_px) + pad;
  L.box.top = (spec.title.empty() ? pad : pad + L.title_px + pad);
  L.box.bottom = spec.height - (pad + L.label_px + pad / 2 + L.tick_px + pad);
  if (L.box.right - L.box.left < 20 || L.box.bottom - L.box.top < 20)
    throw std::invalid_argument("plot too small for its labels");

  if (spec.equal_aspect && !L.ax.log && !L.ay.log) {
    // Widen whichever range is shorter per pixel, about its centre, then re-tick.
    const double w = L.box.right - L.box.left, h = L.box.bottom - L.box.top;
    const double sx = (L.ax.hi - L.ax.lo) / w, sy = (L.ay.hi - L.ay.lo) / h;
    AxisSpec xs = spec.x, ys = spec.y;
    if (sx > sy) {
      const double c = 0.5 * (L.ay.lo + L.ay.hi), half = 0.5 * sx * h;
      ys.min = c - half;
      ys.max = c + half;
      xs.min = L.ax.lo;
      xs.max = L.ax.hi;
    } else {
      const double c = 0.5 * (L.ax.lo + L.ax.hi), half = 0.5 * sy * w;
      xs.min = c - half;
      xs.max = c + half;
      ys.min = L.ay.lo;
      ys.max = L.ay.hi;
    }
    L.ax = layout_axis(xs, rx);
    L.ay = layout_axis(ys, ry);
  }

  // Legend: entries with a label, placed in the corner that hides the fewest data points.
  std::vector<const Series*> entries;
  for (const auto& s : spec.series)
    if (!s.label.empty()) entries.push_back(&s);
  const int sample_w = static_cast<int>(std::lround(70 * scale)) + 10;
  int legend_w = 0;
  for (const auto* s : entries) legend_w = std::max(legend_w, font.measure(s->label, L.legend_px).width);
  legend_w += sample_w + 3 * pad / 2;
  const int row_h = L.legend_px * 3 / 2;
  const int legend_h = static_cast<int>(entries.size()) * row_h + pad;
  PixelBox legend{};
  if (!entries.empty()) {
    const int inset = pad;
    const auto corner = [&](LegendPlace p) {
      PixelBox b{};
      const bool right = p == LegendPlace::top_right || p == LegendPlace::bottom_right;
      const bool top = p == LegendPlace::top_right || p == LegendPlace::top_left;
      b.left = right ? L.box.right - inset - legend_w : L.box.left + inset;
      b.top = top ? L.box.top + inset : L.box.bottom - inset - legend_h;
      b.right = b.left + legend_w;
      b.bottom = b.top + legend_h;
      return b;
    };
    LegendPlace place = spec.legend;
    if (place == LegendPlace::automatic) {
      std::size_t best = std::numeric_limits<std::size_t>::max();
      for (LegendPlace p : {LegendPlace::top_right, LegendPlace::top_left, LegendPlace::bottom_right, LegendPlace::bottom_left}) {
        const PixelBox b = corner(p);
        std::size_t hits = 0;
        for (const auto& s : spec.series)
          for (std::size_t i = 0; i < s.x.size(); ++i) {
            const double X = L.px(s.x[i]), Y = L.py(s.y[i]);
            if (X >= b.left - 6 && X <= b.right + 6 && Y >= b.top - 6 && Y <= b.bottom + 6) ++hits;
          }
        for (const auto& a : spec.annotations) {
          const double X = L.px(a.x), Y = L.py(a.y);
          if (X >= b.left - 40 && X <= b.right + 40 && Y >= b.top - 40 && Y <= b.bottom + 40) hits += 1000;
        }
        if (hits < best) {
          best = hits;
          place = p;
        }
      }
    }
    legend = corner(place);
  }

  // --- GL pass ---
  OsmesaContext gl(spec.width * ss, spec.height * ss);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0.0, spec.width, spec.height, 0.0, -1.0, 1.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glClearColor(1, 1, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);

  const PixelBox& B = L.box;
  const double bar_left = B.right + std::max(text_width_of_ticks(font, L.ax, L.tick_px) / 2, pad) + pad / 2.0;
  const double bar_right = bar_left + bar_w;
  const auto hline = [](double x0, double x1, double y) { glVertex2d(x0, y); glVertex2d(x1, y); };
  const auto vline = [](double x, double y0, double y1) { glVertex2d(x, y0); glVertex2d(x, y1); };
  const auto axis_px_x = [&](double t) { return B.left + (t - L.ax.lo) / (L.ax.hi - L.ax.lo) * (B.right - B.left); };
  const auto axis_px_y = [&](double t) { return B.bottom - (t - L.ay.lo) / (L.ay.hi - L.ay.lo) * (B.bottom - B.top); };

  if (spec.grid) {
    set_color({225, 225, 225, 255});
    glLineWidth(static_cast<float>(1.2 * ss));
    glBegin(GL_LINES);
    for (double t : L.ax.ticks) vline(axis_px_x(t), B.top, B.bottom);
    for (double t : L.ay.ticks) hline(B.left, B.right, axis_px_y(t));
    glEnd();
  }

  // Data is clipped to the axes box (GL's scissor box is in bottom-up window pixels of the big buffer).
  glEnable(GL_SCISSOR_TEST);
  glScissor(B.left * ss, (spec.height - B.bottom) * ss, (B.right - B.left) * ss, (B.bottom - B.top) * ss);
  GLuint colormap = 0;
  if (cscale.shown) {
    colormap = upload_colormap(cscale);
    glEnable(GL_TEXTURE_1D);
    glBegin(GL_TRIANGLES);
    for (const auto& f : spec.fields)
      for (const auto& t : f.triangles)
        for (int k : t) {
          const auto& q = f.points[static_cast<std::size_t>(k)];
          glTexCoord1d(cscale.coord(f.values[static_cast<std::size_t>(k)]));
          glVertex2d(L.px(q[0]), L.py(q[1]));
        }
    glEnd();
    glDisable(GL_TEXTURE_1D);
  }
  for (const auto& p : spec.polygons) {
    set_color(p.fill);
    glBegin(GL_POLYGON);
    for (const auto& q : p.points) glVertex2d(L.px(q[0]), L.py(q[1]));
    glEnd();
  }
  for (const auto& p : spec.polygons) {
    if (p.edge_width <= 0) continue;
    set_color(p.edge);
    glLineWidth(static_cast<float>(p.edge_width * ss));
    glBegin(GL_LINE_LOOP);
    for (const auto& q : p.points) glVertex2d(L.px(q[0]), L.py(q[1]));
    glEnd();
  }
  for (const auto& v : spec.vlines) {
    const double X = L.px(v.x);
    draw_polyline({{X, static_cast<double>(B.top)}, {X, static_cast<double>(B.bottom)}}, v.style, v.line_width, v.color, ss);
  }
  const auto clamp_px = [](double v) { return std::clamp(v, -1e6, 1e6); };
  for (const auto& s : spec.series) {
    std::vector<std::array<double, 2>> pts;
    pts.reserve(s.x.size());
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const bool ok = std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && !(spec.x.log && s.x[i] <= 0) &&
                      !(spec.y.log && s.y[i] <= 0);
      if (!ok) {  // a gap: draw what we have
        draw_polyline(pts, s.style, s.line_width, s.color, ss);
        pts.clear();
        continue;
      }
      pts.push_back({clamp_px(L.px(s.x[i])), clamp_px(L.py(s.y[i]))});
    }
    draw_polyline(pts, s.style, s.line_width, s.color, ss);
    if (s.marker != Marker::none)
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          draw_marker(s.marker, L.px(s.x[i]), L.py(s.y[i]), s.marker_size, s.color);
  }
  glDisable(GL_SCISSOR_TEST);

  if (cscale.shown) {
    glEnable(GL_TEXTURE_1D);
    glBegin(GL_QUADS);
    glTexCoord1d(cscale.coord(cscale.lo));
    glVertex2d(bar_left, B.bottom);
    glVertex2d(bar_right, B.bottom);
    glTexCoord1d(cscale.coord(cscale.hi));
    glVertex2d(bar_right, B.top);
    glVertex2d(bar_left, B.top);
    glEnd();
    glDisable(GL_TEXTURE_1D);
    glDeleteTextures(1, &colormap);
    set_color({0, 0, 0, 255});
    glLineWidth(static_cast<float>(1.4 * ss));
    glBegin(GL_LINE_LOOP);
    glVertex2d(bar_left, B.top); glVertex2d(bar_right, B.top); glVertex2d(bar_right, B.bottom); glVertex2d(bar_left, B.bottom);
    glEnd();
    glBegin(GL_LINES);
    for (double v : cscale.ticks) {
      const double Y = B.bottom - (v - cscale.lo) / (cscale.hi - cscale.lo) * (B.bottom - B.top);
      hline(bar_right - minor_tick, bar_right, Y);
    }
    glEnd();
  }

  // Frame and ticks (inward, on all four sides).
  set_color({0, 0, 0, 255});
  glLineWidth(static_cast<float>(1.6 * ss));
  glBegin(GL_LINE_LOOP);
  glVertex2d(B.left, B.top); glVertex2d(B.right, B.top); glVertex2d(B.right, B.bottom); glVertex2d(B.left, B.bottom);
  glEnd();
  glBegin(GL_LINES);
  for (double t : L.ax.ticks) {
    vline(axis_px_x(t), B.bottom, B.bottom - tick);
    vline(axis_px_x(t), B.top, B.top + tick);
  }
  for (double t : L.ax.minor) {
    vline(axis_px_x(t), B.bottom, B.bottom - minor_tick);
    vline(axis_px_x(t), B.top, B.top + minor_tick);
  }
  for (double t : L.ay.ticks) {
    hline(B.left, B.left + tick, axis_px_y(t));
    hline(B.right, B.right - tick, axis_px_y(t));
  }
  for (double t : L.ay.minor) {
    hline(B.left, B.left + minor_tick, axis_px_y(t));
    hline(B.right, B.right - minor_tick, axis_px_y(t));
  }
  glEnd();

  if (!entries.empty()) {
    set_color({255, 255, 255, 235});
    glBegin(GL_QUADS);
    glVertex2d(legend.left, legend.top); glVertex2d(legend.right, legend.top);
    glVertex2d(legend.right, legend.bottom); glVertex2d(legend.left, legend.bottom);
    glEnd();
    set_color({120, 120, 120, 255});
    glLineWidth(static_cast<float>(1.0 * ss));
    glBegin(GL_LINE_LOOP);
    glVertex2d(legend.left, legend.top); glVertex2d(legend.right, legend.top);
    glVertex2d(legend.right, legend.bottom); glVertex2d(legend.left, legend.bottom);
    glEnd();
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Series& s = *entries[i];
      const double y = legend.top + pad / 2.0 + row_h * (static_cast<double>(i) + 0.5);
      const double x0 = legend.left + pad / 2.0, x1 = x0 + sample_w;
      draw_polyline({{x0, y}, {x1, y}}, s.style, s.line_width, s.color, ss);
      if (s.marker != Marker::none) draw_marker(s.marker, 0.5 * (x0 + x1), y, s.marker_size, s.color);
    }
  }

  RenderedPlot out{gl.finish().downsampled(ss), B};
  Image& img = out.image;

  // --- text ---
  const Rgba ink{0, 0, 0, 255};
  if (cscale.shown) {
    for (std::size_t i = 0; i < cscale.ticks.size(); ++i) {
      const double Y = B.bottom - (cscale.ticks[i] - cscale.lo) / (cscale.hi - cscale.lo) * (B.bottom - B.top);
      font.draw(img, cscale.labels[i], L.tick_px, bar_right + gap, Y, ink, Anchor::middle_left);
    }
    if (!cscale.label.empty())
      font.draw(img, cscale.label, L.label_px, bar_right + gap + bar_tick_w + pad / 2.0, 0.5 * (B.top + B.bottom), ink,
                Anchor::top_center, true);
  }
  for (std::size_t i = 0; i < L.ax.ticks.size(); ++i) {
    const double X = axis_px_x(L.ax.ticks[i]);
    if (L.ax.log) draw_decade(img, font, L.ax.ticks[i], L.tick_px, X, B.bottom + gap, Anchor::top_center, ink);
    else font.draw(img, L.ax.labels[i], L.tick_px, X, B.bottom + gap, ink, Anchor::top_center);
  }
  for (std::size_t i = 0; i < L.ay.ticks.size(); ++i) {
    const double Y = axis_px_y(L.ay.ticks[i]);
    if (L.ay.log) draw_decade(img, font, L.ay.ticks[i], L.tick_px, B.left - gap, Y, Anchor::middle_right, ink);
    else font.draw(img, L.ay.labels[i], L.tick_px, B.left - gap, Y, ink, Anchor::middle_right);
  }
  font.draw(img, spec.x.label, L.label_px, 0.5 * (B.left + B.right), spec.height - pad, ink, Anchor::bottom_center);
  font.draw(img, spec.y.label, L.label_px, pad, 0.5 * (B.top + B.bottom), ink, Anchor::top_center, true);
  if (!spec.title.empty()) {
    // A long title shrinks to fit the image width rather than running off it.
    int px = L.title_px;
    while (px > 10 && font.measure(spec.title, px).width > spec.width - 2 * pad) --px;
    const double cx = std::clamp(0.5 * (B.left + B.right), pad + font.measure(spec.title, px).width / 2.0,
                                 spec.width - pad - font.measure(spec.title, px).width / 2.0);
    font.draw(img, spec.title, px, cx, pad + (L.title_px - px) / 2.0, ink, Anchor::top_center);
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double y = legend.top + pad / 2.0 + row_h * (static_cast<double>(i) + 0.5);
    font.draw(img, entries[i]->label, L.legend_px, legend.left + pad + sample_w, y, ink, Anchor::middle_left);
  }
  for (const auto& v : spec.vlines)
    if (!v.label.empty())
      font.draw(img, v.label, L.legend_px, L.px(v.x) + 8, B.top + tick + 6, v.color, Anchor::top_left);
  for (const auto& a : spec.annotations)
    font.draw(img, a.text, L.legend_px, L.px(a.x), L.py(a.y) - 12, a.color, Anchor::bottom_center);
  return out;
}

}  // namespace tamale::render
