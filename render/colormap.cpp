// Viridis sampled at 9 points from matplotlib's table (van der Walt & Smith, 2015), linearly interpolated;
// 9 knots keep the map within a few RGB levels of the 256-entry original.
#include "render/colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace tamale::render {

Rgba viridis(double s) {
  static constexpr std::array<std::array<double, 3>, 9> knots{{{68, 1, 84},
                                                               {71, 44, 122},
                                                               {59, 81, 139},
                                                               {44, 113, 142},
                                                               {33, 144, 141},
                                                               {39, 173, 129},
                                                               {92, 200, 99},
                                                               {170, 220, 50},
                                                               {253, 231, 37}}};
  const double t = std::clamp(std::isfinite(s) ? s : 0.0, 0.0, 1.0) * (knots.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(t), knots.size() - 2);
  const double f = t - static_cast<double>(i);
  const auto mix = [&](int k) {
    return static_cast<std::uint8_t>(std::lround(knots[i][static_cast<std::size_t>(k)] * (1 - f) +
                                                 knots[i + 1][static_cast<std::size_t>(k)] * f));
  };
  return {mix(0), mix(1), mix(2), 255};
}

Rgba series_color(std::size_t i) {
  static constexpr std::array<Rgba, 6> palette{{{0, 0, 0, 255},
                                                {213, 94, 0, 255},
                                                {0, 114, 178, 255},
                                                {0, 158, 115, 255},
                                                {204, 121, 167, 255},
                                                {230, 159, 0, 255}}};
  return palette[i % palette.size()];
}

}  // namespace tamale::render
