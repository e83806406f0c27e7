// An offscreen OpenGL 3.3 core context on Mesa's llvmpipe through OSMesa, rendering into
// an RGBA8 buffer this object owns, with a 24-bit depth buffer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "facet/status.hpp"

namespace facet::peer {

class GlContext {
 public:
  GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  ~GlContext();

  // Sets LP_NUM_THREADS to `threads` (llvmpipe reads it when the context is created, so
  // it is set first; 0 leaves llvmpipe's own default, one per core) and makes a current
  // 3.3 core context of width x height. Errors: io_error when OSMesa refuses the context
  // or the buffer, or when the renderer is not llvmpipe (the figures would be another
  // driver's).
  Status create(int width, int height, int threads);

  std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version() const;   // GL_VERSION

  // The color buffer as RGBA8, row 0 at the top (GL's row 0 is the bottom one).
  std::vector<std::uint8_t> read_rgba() const;

 private:
  void* context_ = nullptr;  // OSMesaContext
  std::vector<std::uint8_t> buffer_;
  int width_ = 0, height_ = 0;
};

}  // namespace facet::peer
