// Scalar-to-colour maps for field pictures (viridis: perceptually uniform and readable in grey) and the
// fixed series palette of line plots (Okabe-Ito-like, distinguishable by colour-blind readers).
#pragma once

#include <cstddef>

#include "render/image.hpp"

namespace tamale::render {

/// Viridis at s in [0, 1] (clamped).
Rgba viridis(double s);

/// The i-th line-plot series colour (cycles).
Rgba series_color(std::size_t i);

}  // namespace tamale::render
