#include "gl_context.hpp"

#include <cstdlib>
#include <cstring>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/osmesa.h>

namespace facet::peer {

GlContext::~GlContext() {
  if (context_) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

Status GlContext::create(int width, int height, int threads) {
  if (threads > 0) setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  // OSMesa 22.3 creates core contexts only through OSMesaCreateContextAttribs.
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  OSMesaContext context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context) return Status::error(StatusCode::io_error, "OSMesa refused a 3.3 core context");
  context_ = context;
  width_ = width;
  height_ = height;
  buffer_.assign(std::size_t(width) * std::size_t(height) * 4, 0);
  if (!OSMesaMakeCurrent(context, buffer_.data(), GL_UNSIGNED_BYTE, width, height))
    return Status::error(StatusCode::io_error, "OSMesa cannot make a " + std::to_string(width) + "x" +
                                                   std::to_string(height) + " buffer current");
  if (renderer().find("llvmpipe") == std::string::npos)
    return Status::error(StatusCode::io_error, "the OSMesa renderer is '" + renderer() + "', not llvmpipe");
  return Status::success();
}

std::string GlContext::renderer() const {
  const auto* text = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return text ? text : "";
}

std::string GlContext::version() const {
  const auto* text = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return text ? text : "";
}

std::vector<std::uint8_t> GlContext::read_rgba() const {
  std::vector<std::uint8_t> bottom_up(buffer_.size()), top_down(buffer_.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  const std::size_t row = std::size_t(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(top_down.data() + std::size_t(y) * row, bottom_up.data() + std::size_t(height_ - 1 - y) * row, row);
  return top_down;
}

}  // namespace facet::peer
