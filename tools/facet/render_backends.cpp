#include "render_backends.hpp"

#include "facet/reference.hpp"

namespace facet::cli {
namespace {

class FastBackend final : public RenderBackend {
 public:
  explicit FastBackend(std::unique_ptr<Renderer> renderer) : renderer_(std::move(renderer)) {}
  Status prepare(const Scene& scene) override {
    if (Status s = PreparedScene::prepare(scene, prepared_); !s.ok()) return s;
    prepared_from_ = &scene;
    return Status::success();
  }
  Status render(const Scene& scene, Shading shading, const ColorView& color, const IdView& ids,
                FrameStats& stats) override {
    if (&scene == prepared_from_) return renderer_->render(prepared_, shading, color, {}, ids, &stats);
    return renderer_->render(scene, shading, color, {}, ids, &stats);
  }
  const char* name() const override { return "fast"; }
  std::string isa() const override { return to_string(renderer_->isa()); }
  int threads() const override { return renderer_->threads(); }
  std::size_t memory_bytes() const override { return renderer_->memory_bytes(); }

 private:
  std::unique_ptr<Renderer> renderer_;
  PreparedScene prepared_;
  const Scene* prepared_from_ = nullptr;  // the scene prepared_ was made from
};

class ReferenceBackend final : public RenderBackend {
 public:
  Status render(const Scene& scene, Shading shading, const ColorView& color, const IdView& ids,
                FrameStats& stats) override {
    ReferenceStats ref;
    const Status status = render_reference(scene, shading, color, {}, ids, &ref);
    stats = {};
    stats.triangles_in = ref.triangles_in;
    stats.triangles_culled = ref.triangles_culled;
    stats.triangles_clipped = ref.triangles_clipped;
    stats.triangles_binned = ref.triangles_rasterized;
    stats.fragments_shaded = ref.fragments_shaded;
    return status;
  }
  const char* name() const override { return "reference"; }
  std::string isa() const override { return "scalar"; }
  int threads() const override { return 1; }
  std::size_t memory_bytes() const override { return 0; }
};

}  // namespace

Status make_backend(const std::string& name, int threads, const std::string& isa, int bin_budget_mib, int width,
                    int height,
                    std::unique_ptr<RenderBackend>& out) {
  if (name == "reference") {
    out = std::make_unique<ReferenceBackend>();
    return Status::success();
  }
  if (name != "fast")
    return Status::error(StatusCode::invalid_argument,
                         "unknown renderer '" + name + "' (expected fast or reference)");
  RendererSettings settings;
  settings.max_width = width;
  settings.max_height = height;
  settings.threads = threads;
  settings.bin_budget_bytes = std::size_t(bin_budget_mib) << 20;
  settings.isa = Isa::automatic;
  for (Isa candidate : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512})
    if (isa == to_string(candidate)) settings.isa = candidate;
  if (settings.isa == Isa::automatic && isa != "auto")
    return Status::error(StatusCode::invalid_argument,
                         "unknown ISA '" + isa + "' (expected auto, scalar, sse4.2, avx2 or avx512)");
  std::unique_ptr<Renderer> renderer;
  if (Status s = Renderer::create(settings, renderer); !s.ok()) {
    s.message = "cannot create the fast renderer: " + s.message +
                (s.code == StatusCode::unsupported     ? " (try --renderer reference)"
                 : s.code == StatusCode::out_of_memory ? " (try a smaller --bin-budget or --size)"
                                                       : "");
    return s;
  }
  out = std::make_unique<FastBackend>(std::move(renderer));
  return Status::success();
}

}  // namespace facet::cli
