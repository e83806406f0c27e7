// What `facet render` measured, and its two printed forms: a short human summary and one
// JSON object (keys documented at kRenderJsonKeys, shown by `facet render --help`).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "facet/renderer.hpp"
#include "facet/shading.hpp"

namespace facet::cli {

struct RenderRun {
  std::string scene;
  std::optional<int> divs;     // absent: a scene file's own tessellation
  int width = 0, height = 0;
  Shading shading = Shading::phong;
  std::string renderer, isa;
  std::string quality;  // the fast renderer's shading quality; empty for the reference
  int threads = 0;
  std::string tasking;         // Renderer::tasking(), "none" for the reference
  bool timed_run = false;      // --frames given: one warm-up, then frame_ms.size() frames
  bool ids = false;            // the timed calls also filled an IdView (only with --out)
  std::vector<double> frame_ms;
  FrameStats stats;            // counts of the last frame; stage times are medians
  std::uint64_t scene_triangles = 0;
  std::uint64_t pixels_covered = 0;
  std::size_t memory_bytes = 0;
  std::string out;             // file written, empty when none
};

double median(std::vector<double> values);
// The q-quantile (0 < q <= 1) by nearest rank; 0 for no values.
double percentile(std::vector<double> values, double q);

// Median of each stage time over `frames`, counts from the last frame.
FrameStats summarize_stats(const std::vector<FrameStats>& frames);

extern const char* const kRenderJsonKeys;
nlohmann::ordered_json to_json(const RenderRun& run);
std::string human_summary(const RenderRun& run);

}  // namespace facet::cli
