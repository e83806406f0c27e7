// The two rasterizers behind `facet render --renderer fast|reference`, behind one
// interface so the timing loop is written once. Each frame's statistics are brought to
// one shape: FrameStats' fields, with zero for what the reference does not measure.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "facet/framebuffer.hpp"
#include "facet/renderer.hpp"
#include "facet/scene.hpp"
#include "facet/shading.hpp"

namespace facet::cli {

class RenderBackend {
 public:
  virtual ~RenderBackend() = default;
  // Called once before the frames of `scene`, which must stay unchanged while they are
  // rendered: the fast backend validates it here and renders its PreparedScene, as an
  // application drawing one scene many times would. Errors: PreparedScene::prepare's.
  virtual Status prepare(const Scene& scene) { (void)scene; return Status::success(); }
  // One frame into `color` (and `ids`, when it is a non-null view); with `band`, that band
  // of the frame (FrameRegion: fast renderer only, the reference refuses it).
  virtual Status render(const Scene& scene, Shading shading, const ColorView& color,
                        const IdView& ids, FrameStats& stats, const FrameRegion* band = nullptr) = 0;
  virtual const char* name() const = 0;   // "fast" or "reference"
  virtual std::string isa() const = 0;    // kernels in use ("scalar" for the reference)
  virtual std::string quality() const = 0;  // the fast path's shading quality ("" for the reference)
  virtual int threads() const = 0;        // threads that really run (the pool's, not the request)
  virtual std::string tasking() const = 0;  // Renderer::tasking() ("none" for the reference)
  virtual std::size_t memory_bytes() const = 0;
};

// `name` is "fast" (facet::Renderer sized for width x height, `threads` 0 = all cores,
// at shading `quality`: a name parse_quality takes; `isa` and `tasking` names parse_isa and
// parse_tasking take) or "reference" (render_reference:
// single-threaded, holds no memory of its own, takes no quality). Errors:
// invalid_argument for another name, an unknown quality; parse_isa's, parse_tasking's and
// Renderer::create's statuses.
Status make_backend(const std::string& name, int threads, const std::string& isa, int bin_budget_mib, int width,
                    int height, const std::string& quality, std::unique_ptr<RenderBackend>& out,
                    const std::string& tasking = "automatic", const std::vector<std::string>& no_skip = {},
                    bool keep_unchanged_tiles = false);

// The names --isa and --tasking take: every Isa (and auto) and every Tasking but caller,
// whether built or not, so that one this build lacks meets parse_isa's or parse_tasking's
// error naming those it has.
std::vector<std::string> isa_names();
std::vector<std::string> tasking_names();
// A name of isa_names() / tasking_names() to its value; invalid_argument (a usage error)
// naming the values this build has when it lacks that one (FACET_ISAS, FACET_TASKING) or
// for another name.
Status parse_isa(const std::string& name, Isa& out);
Status parse_tasking(const std::string& name, Tasking& out);

// The names --no-skip takes: each field of SkipSettings, and `all`.
inline constexpr int kSkipCount = 11;  // the SkipSettings fields, then "all"
extern const char* const kSkipNames[kSkipCount];
// kSkipNames as a list (for CLI11's IsMember), and as "a, b or all" for help and error texts.
std::vector<std::string> skip_names();
std::string skip_names_listed();

// What --quality says about the levels, for the help texts.
extern const char* const kQualityHelp;

}  // namespace facet::cli
