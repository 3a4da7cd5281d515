// A headless OpenGL context (Mesa's OSMesa, llvmpipe) rendering straight into an Image: no X server, no GPU.
// One context is current per thread at a time; the object owns it and releases it on destruction.
#pragma once

#include "render/image.hpp"

namespace tamale::render {

/// Legacy-profile GL context with a 24-bit depth buffer drawing into its own RGBA image (row 0 at the top).
class OsmesaContext {
 public:
  /// Creates the context and makes it current. Throws RenderError if OSMesa cannot give one.
  OsmesaContext(int width, int height);
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  int width() const { return target_.width(); }
  int height() const { return target_.height(); }
  /// Sets up pixel coordinates: x right, y down, (0,0) the top-left pixel corner; z in [-1, 1].
  void use_pixel_coordinates() const;
  /// Waits for GL to finish and returns the pixels. Throws RenderError if GL reported an error.
  const Image& finish();
  /// The renderer string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  static std::string renderer();

 private:
  Image target_;
  void* context_ = nullptr;
};

}  // namespace tamale::render
