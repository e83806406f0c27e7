// TEMPORARY: placeholder until the fast path (issue 3) lands; every call fails honestly.
#include "facet/renderer.hpp"

namespace facet {
struct Renderer::Impl {
  RendererSettings settings;
};
Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;
Status Renderer::create(const RendererSettings&, std::unique_ptr<Renderer>&) {
  return Status::error(StatusCode::unsupported, "the fast renderer is not built yet");
}
Status Renderer::reserve(const RendererSettings&) {
  return Status::error(StatusCode::unsupported, "the fast renderer is not built yet");
}
Status Renderer::render(const Scene&, Shading, const ColorView&, const DepthView&, const IdView&,
                        FrameStats*) {
  return Status::error(StatusCode::unsupported, "the fast renderer is not built yet");
}
const RendererSettings& Renderer::settings() const { return impl_->settings; }
Isa Renderer::isa() const { return Isa::scalar; }
std::size_t Renderer::memory_bytes() const { return 0; }
const char* to_string(Isa isa) {
  switch (isa) {
    case Isa::automatic: return "automatic";
    case Isa::scalar: return "scalar";
    case Isa::sse4_2: return "sse4.2";
    case Isa::avx2: return "avx2";
    case Isa::avx512: return "avx512";
  }
  return "unknown";
}
bool isa_supported(Isa) { return false; }
}  // namespace facet
