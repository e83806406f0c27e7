#include "render_backends.hpp"

#include <optional>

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
  Status render(const Scene& scene, Shading shading, const ColorView& color, const IdView& ids, FrameStats& stats,
                const FrameRegion* band) override {
    if (&scene == prepared_from_) return renderer_->render(prepared_, shading, color, {}, ids, &stats, band);
    return renderer_->render(scene, shading, color, {}, ids, &stats, band);
  }
  const char* name() const override { return "fast"; }
  std::string isa() const override { return to_string(renderer_->isa()); }
  std::string quality() const override { return to_string(renderer_->settings().quality); }
  int threads() const override { return renderer_->threads(); }
  std::string tasking() const override { return to_string(renderer_->tasking()); }
  std::size_t memory_bytes() const override { return renderer_->memory_bytes(); }

 private:
  std::unique_ptr<Renderer> renderer_;
  PreparedScene prepared_;
  const Scene* prepared_from_ = nullptr;  // the scene prepared_ was made from
};

class ReferenceBackend final : public RenderBackend {
 public:
  Status render(const Scene& scene, Shading shading, const ColorView& color, const IdView& ids, FrameStats& stats,
                const FrameRegion* band) override {
    if (band) return Status::error(StatusCode::invalid_argument, "--region: only the fast renderer draws bands");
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
  std::string quality() const override { return ""; }
  int threads() const override { return 1; }
  std::string tasking() const override { return "none"; }
  std::size_t memory_bytes() const override { return 0; }
};

}  // namespace

const char* const kQualityHelp =
    "the fast path's shading approximations (include/facet/quality.hpp): standard (the default), exact, fast, "
    "fastest, coarse, or POW/INVSQRT with POW exact|polynomial|fast and INVSQRT exact|newton|estimate";

const char* const kSkipNames[kSkipCount] = {"instance_cull", "cluster_cull", "small_triangle_cull",
                                            "accepted_rectangle", "block_level", "tile_depth", "covered_clear",
                                            "block_depth", "covered_drop", "depth_in_cache", "all"};

namespace {

// "a, b or c".
std::string listed(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

constexpr Isa kIsas[] = {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon};
// The taskings a command line can ask for (caller needs a pool in code).
constexpr Tasking kTaskings[] = {Tasking::automatic, Tasking::onetbb, Tasking::std_threads, Tasking::none};

}  // namespace

std::vector<std::string> skip_names() { return {kSkipNames, kSkipNames + kSkipCount}; }
std::string skip_names_listed() { return listed(skip_names()); }

std::vector<std::string> isa_names() {
  std::vector<std::string> names{"auto"};
  for (Isa isa : kIsas) names.push_back(to_string(isa));
  return names;
}

std::vector<std::string> tasking_names() {
  std::vector<std::string> names;
  for (Tasking t : kTaskings) names.push_back(to_string(t));
  return names;
}

Status parse_isa(const std::string& name, Isa& out) {
  std::vector<std::string> built{"auto"};
  for (Isa isa : kIsas)
    if (isa_built(isa)) built.push_back(to_string(isa));
  out = Isa::automatic;
  if (name == "auto") return Status::success();
  for (Isa isa : kIsas) {
    if (name != to_string(isa)) continue;
    out = isa;
    if (isa_built(isa)) return Status::success();
    return Status::error(StatusCode::invalid_argument, "--isa " + name + ": this build has no " + name +
                                                      " kernels (FACET_ISAS); it has " + listed(built));
  }
  return Status::error(StatusCode::invalid_argument, "unknown ISA '" + name + "' (expected " + listed(built) + ")");
}

Status parse_tasking(const std::string& name, Tasking& out) {
  std::vector<std::string> built;
  for (Tasking t : kTaskings)
    if (tasking_built(t)) built.push_back(to_string(t));
  for (Tasking t : kTaskings) {
    if (name != to_string(t)) continue;
    out = t;
    if (tasking_built(t)) return Status::success();
    return Status::error(StatusCode::invalid_argument, "--tasking " + name + ": this build has no " + name +
                                                      " tasking (FACET_TASKING); it has " + listed(built));
  }
  return Status::error(StatusCode::invalid_argument,
                       "unknown tasking '" + name + "' (expected " + listed(built) + ")");
}

Status make_backend(const std::string& name, int threads, const std::string& isa, int bin_budget_mib, int width,
                    int height, const std::string& quality, std::unique_ptr<RenderBackend>& out,
                    const std::string& tasking, const std::vector<std::string>& no_skip, bool keep_unchanged_tiles) {
  if (name == "reference") {
    if (keep_unchanged_tiles)
      return Status::error(StatusCode::invalid_argument,
                           "--keep-unchanged-tiles: only the fast renderer keeps unchanged tiles");
    if (!no_skip.empty())
      return Status::error(StatusCode::invalid_argument,
                           "--no-skip " + no_skip.front() + ": only the fast renderer has skips");
    if (quality != "standard")
      return Status::error(StatusCode::invalid_argument,
                           "--quality " + quality +
                               ": only the fast renderer has quality settings (the reference "
                               "evaluates the equation in double)");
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
  settings.keep_unchanged_tiles = keep_unchanged_tiles;
  if (Status s = parse_isa(isa, settings.isa); !s.ok()) return s;
  const std::optional<ShadingQuality> q = parse_quality(quality);
  if (!q)
    return Status::error(StatusCode::invalid_argument,
                         "unknown quality '" + quality +
                             "' (expected standard, exact, fast, fastest, coarse or POW/INVSQRT, POW one of exact, "
                             "polynomial, fast and INVSQRT one of exact, newton, estimate)");
  settings.quality = *q;
  if (Status s = parse_tasking(tasking, settings.tasking); !s.ok()) return s;
  for (const std::string& skip : no_skip) {
    SkipSettings& k = settings.skips;
    bool* const fields[kSkipCount - 1] = {&k.instance_cull, &k.cluster_cull,  &k.small_triangle_cull,
                                          &k.accepted_rectangle, &k.block_level, &k.tile_depth,
                                          &k.covered_clear, &k.block_depth, &k.covered_drop,
                                          &k.depth_in_cache};
    bool known = false;
    for (int i = 0; i < kSkipCount; ++i) {
      if (skip != kSkipNames[i]) continue;
      known = true;
      if (i == kSkipCount - 1) {
        for (bool* f : fields) *f = false;
      } else {
        *fields[i] = false;
      }
    }
    if (!known)
      return Status::error(StatusCode::invalid_argument,
                           "unknown skip '" + skip + "' (expected " + skip_names_listed() + ")");
  }
  std::unique_ptr<Renderer> renderer;
  if (Status s = Renderer::create(settings, renderer); !s.ok()) {
    s.message = "cannot create the fast renderer: " + std::string(s.message) +
                (s.code == StatusCode::unsupported     ? " (try --renderer reference)"
                 : s.code == StatusCode::out_of_memory ? " (try a smaller --bin-budget or --size)"
                                                       : "");
    return s;
  }
  out = std::make_unique<FastBackend>(std::move(renderer));
  return Status::success();
}

}  // namespace facet::cli
