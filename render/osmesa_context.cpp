// OSMesa behind RAII. OSMESA_Y_UP is switched off so the image is top-down like PNG rows, which keeps the
// pixel coordinates of plots (y down) and of images the same.
#include "render/osmesa_context.hpp"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <string>

namespace tamale::render {

OsmesaContext::OsmesaContext(int width, int height) : target_(width, height, {255, 255, 255, 255}) {
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!ctx) throw RenderError("OSMesa: cannot create an off-screen GL context (is libosmesa6 installed?)");
  if (!OSMesaMakeCurrent(ctx, target_.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(ctx);
    throw RenderError("OSMesa: cannot make a " + std::to_string(width) + "x" + std::to_string(height) +
                      " context current (too large?)");
  }
  context_ = ctx;
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  glViewport(0, 0, width, height);
}

OsmesaContext::~OsmesaContext() {
  if (!context_) return;
  OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

void OsmesaContext::use_pixel_coordinates() const {
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  // GL window y still points up; Y_UP off only changes where rows are stored. Mapping y = 0 to the window top
  // makes pixel coordinates and image rows agree.
  glOrtho(0.0, width(), height(), 0.0, -1.0, 1.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
}

const Image& OsmesaContext::finish() {
  glFinish();
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) throw RenderError("OpenGL error 0x" + std::to_string(err) + " while rendering");
  return target_;
}

std::string OsmesaContext::renderer() {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "(no current context)";
}

}  // namespace tamale::render
