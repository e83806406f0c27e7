#include "render_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace facet::cli {

const char* const kRenderJsonKeys = R"(With --json, stdout is one JSON object with these keys:
  scene, divs (null for a scene file's own), width, height, shading, renderer,
  isa, quality (the fast renderer's shading quality; null for the reference), threads,
  tasking (onetbb, std_threads; none for the reference),
  frames (timed frames), warmup_frames (1 with --frames, else 0),
  ids (whether the timed calls also wrote object ids: only with --out),
  median_ms, p99_ms (99th percentile, nearest rank: the spread an embedder budgets
  for), min_ms, frame_ms (every timed frame, ms, of the render call alone),
  geometry_ms, binning_ms, tile_ms, resolve_ms (stage medians; 0 for the reference),
  scene_triangles (all instances), triangles_in (of instances not culled),
  triangles_culled (back-facing, zero-area, off-screen, or small and covering no
  pixel center), triangles_clipped (near plane), triangles_drawn (binned or
  rasterized), curved_planar, curved_misfit (curved shading, fast renderer: of
  triangles_drawn, those shaded as plain Phong because their corner normals agree or
  describe their plane, and because no sphere fits them, a crease or inconsistent
  normals; 0 in other modes and for the reference), curved_patches (curved shading,
  fast renderer: of triangles_drawn, the sphere patches, drawn with their sphere's
  coverage and depth, back faces at a silhouette included), instances_culled,
  culled_back_face, culled_zero_area, culled_off_screen, culled_between_centers,
  culled_back_cluster, culled_outside_cluster (facing away, or outside the view, in a
  cluster of 32 triangles skipped whole) (triangles_culled by cause; they add up to it),
  tiles_rasterized, flushes, fragments_shaded (pixels shaded after the depth test),
  what the fast renderer skipped (RendererSettings::skips; 0 for the reference), per
  tile pass: tiles_whole (a triangle covered the tile), tiles_partial, tiles_empty
  (nothing binned: only cleared), clears_skipped (tiles covered whole: not cleared),
  depth_in_cache (1: the tiles' depth stayed in cache, never written to memory),
  tile_pairs_out, tile_pairs_partial, tile_pairs_whole ((triangle, tile) pairs outside
  an edge, crossing one, inside all three), blocks_accepted, blocks_rejected (8x8
  blocks), triangles_depth_culled (pairs rejected by the tile's hierarchical depth),
  blocks_depth_culled (blocks rejected by the block's hierarchical depth),
  triangles_dropped (pairs before a nearer triangle covering the tile, skipped),
  fragments_depth_rejected (covered pixels failing the depth test in pass 1),
  tiles_unchanged (--keep-unchanged-tiles: tiles whose input equalled the previous
  frame's, left untouched; 0 otherwise),
  pixels_covered (non-background pixels of the image), memory_bytes (held by the
  renderer; 0 for the reference), out (file written, or null).
With --shading all: {"runs": [one such object per mode]}.)";

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  // Nearest rank: the smallest value with at least q of the values at or below it.
  const double rank = std::ceil(q * double(values.size()));
  return values[std::size_t(std::clamp(rank, 1.0, double(values.size()))) - 1];
}

FrameStats summarize_stats(const std::vector<FrameStats>& frames) {
  if (frames.empty()) return {};
  FrameStats out = frames.back();
  auto stage_median = [&](double FrameStats::*field) {
    std::vector<double> v;
    v.reserve(frames.size());
    for (const FrameStats& f : frames) v.push_back(f.*field);
    return median(std::move(v));
  };
  out.geometry_ms = stage_median(&FrameStats::geometry_ms);
  out.binning_ms = stage_median(&FrameStats::binning_ms);
  out.tile_ms = stage_median(&FrameStats::tile_ms);
  out.resolve_ms = stage_median(&FrameStats::resolve_ms);
  return out;
}

nlohmann::ordered_json to_json(const RenderRun& run) {
  nlohmann::ordered_json j;
  j["scene"] = run.scene;
  j["divs"] = run.divs ? nlohmann::ordered_json(*run.divs) : nlohmann::ordered_json();
  j["width"] = run.width;
  j["height"] = run.height;
  j["shading"] = to_string(run.shading);
  j["renderer"] = run.renderer;
  j["isa"] = run.isa;
  j["quality"] = run.quality.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(run.quality);
  j["threads"] = run.threads;
  j["tasking"] = run.tasking;
  j["frames"] = run.frame_ms.size();
  j["warmup_frames"] = run.timed_run ? 1 : 0;
  j["ids"] = run.ids;
  j["median_ms"] = median(run.frame_ms);
  j["p99_ms"] = percentile(run.frame_ms, 0.99);
  j["min_ms"] = run.frame_ms.empty() ? 0.0 : *std::min_element(run.frame_ms.begin(), run.frame_ms.end());
  j["frame_ms"] = run.frame_ms;
  j["geometry_ms"] = run.stats.geometry_ms;
  j["binning_ms"] = run.stats.binning_ms;
  j["tile_ms"] = run.stats.tile_ms;
  j["resolve_ms"] = run.stats.resolve_ms;
  j["scene_triangles"] = run.scene_triangles;
  j["triangles_in"] = run.stats.triangles_in;
  j["triangles_culled"] = run.stats.triangles_culled;
  j["triangles_clipped"] = run.stats.triangles_clipped;
  j["triangles_drawn"] = run.stats.triangles_binned;
  j["curved_planar"] = run.stats.curved_planar;
  j["curved_misfit"] = run.stats.curved_misfit;
  j["curved_patches"] = run.stats.curved_patches;
  j["instances_culled"] = run.stats.instances_culled;
  j["culled_back_face"] = run.stats.culled_back_face;
  j["culled_zero_area"] = run.stats.culled_zero_area;
  j["culled_off_screen"] = run.stats.culled_off_screen;
  j["culled_between_centers"] = run.stats.culled_between_centers;
  j["culled_back_cluster"] = run.stats.culled_back_cluster;
  j["culled_outside_cluster"] = run.stats.culled_outside_cluster;
  j["tiles_rasterized"] = run.stats.tiles_rasterized;
  j["flushes"] = run.stats.flushes;
  j["fragments_shaded"] = run.stats.fragments_shaded;
  j["tiles_whole"] = run.stats.tiles_whole;
  j["tiles_partial"] = run.stats.tiles_partial;
  j["tiles_empty"] = run.stats.tiles_empty;
  j["clears_skipped"] = run.stats.clears_skipped;
  j["depth_in_cache"] = run.stats.depth_in_cache;
  j["tile_pairs_out"] = run.stats.tile_pairs_out;
  j["tile_pairs_partial"] = run.stats.tile_pairs_partial;
  j["tile_pairs_whole"] = run.stats.tile_pairs_whole;
  j["blocks_accepted"] = run.stats.blocks_accepted;
  j["blocks_rejected"] = run.stats.blocks_rejected;
  j["triangles_depth_culled"] = run.stats.triangles_depth_culled;
  j["blocks_depth_culled"] = run.stats.blocks_depth_culled;
  j["triangles_dropped"] = run.stats.triangles_dropped;
  j["fragments_depth_rejected"] = run.stats.fragments_depth_rejected;
  j["tiles_unchanged"] = run.stats.tiles_unchanged;
  j["pixels_covered"] = run.pixels_covered;
  j["memory_bytes"] = run.memory_bytes;
  j["out"] = run.out.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(run.out);
  return j;
}

namespace {

std::string format(const char* fmt, auto... args) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, fmt, args...);
  return buffer;
}

}  // namespace

std::string human_summary(const RenderRun& run) {
  const std::string what =
      format("%s %dx%d %s", run.scene.c_str(), run.width, run.height, to_string(run.shading));
  const std::string quality = run.quality.empty() || run.quality == "standard" ? "" : ", quality " + run.quality;
  const std::string how = format("%s renderer (%s, %d thread%s%s)", run.renderer.c_str(), run.isa.c_str(), run.threads,
                                 run.threads == 1 ? "" : "s", quality.c_str());
  const std::string wrote = run.out.empty() ? "" : " -> " + run.out;
  if (!run.timed_run)
    return format("%s: %s %.3f ms%s\n", what.c_str(), how.c_str(), median(run.frame_ms), wrote.c_str());

  const FrameStats& s = run.stats;
  std::string text = what + ", " + how + wrote + "\n";
  text += format("  %zu frames after 1 warm-up: median %.3f ms, 99th percentile %.3f ms, min %.3f ms\n",
                 run.frame_ms.size(), median(run.frame_ms), percentile(run.frame_ms, 0.99),
                 *std::min_element(run.frame_ms.begin(), run.frame_ms.end()));
  if (run.renderer == "fast")
    text += format("  stages (median ms): geometry %.3f, binning %.3f, tile %.3f, resolve %.3f\n",
                   s.geometry_ms, s.binning_ms, s.tile_ms, s.resolve_ms);
  text += format("  triangles: %llu in scene, %llu in view, %llu culled, %llu clipped, %llu drawn\n",
                 (unsigned long long)run.scene_triangles, (unsigned long long)s.triangles_in,
                 (unsigned long long)s.triangles_culled, (unsigned long long)s.triangles_clipped,
                 (unsigned long long)s.triangles_binned);
  if (run.shading == Shading::curved && run.renderer == "fast")
    text += format(
        "  curved: %llu sphere patches; %llu of the drawn triangles shaded as Phong: %llu planar, %llu misfit (no "
        "sphere fits)\n",
        (unsigned long long)s.curved_patches, (unsigned long long)(s.curved_planar + s.curved_misfit),
        (unsigned long long)s.curved_planar, (unsigned long long)s.curved_misfit);
  text += format("  pixels: %llu covered, %llu fragments shaded; renderer memory %.1f MiB\n",
                 (unsigned long long)run.pixels_covered, (unsigned long long)s.fragments_shaded,
                 double(run.memory_bytes) / (1024.0 * 1024.0));
  return text;
}

}  // namespace facet::cli
