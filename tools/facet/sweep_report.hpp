// `facet sweep`'s outputs: one CSV row and one JSON object per point with every figure,
// the machine, and the summary (per renderer, size and mode: the cheapest point reaching
// an error, the lowest error within a time). Error in the summary and the plot is the
// interior RMSE against the ray tracer over all objects.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sweep_point.hpp"

namespace facet::cli {

struct Machine {
  std::string cpu_model;    // /proc/cpuinfo "model name"
  int cores = 0;            // hardware threads the OS reports
  int threads = 0;          // threads the renderers were given
  std::string isa;          // the fast renderer's kernels
  std::string compiler;     // the compiler that built facet
  std::string gl_renderer;  // the peer's GL_RENDERER, when it ran
};
Machine describe_machine(int threads, const std::string& isa);

// A series' name: the mode, with the tessellation when it is not the book's and the
// quality when it is not the standard one ("phong rings-angle floor-16 quality-fast",
// "gouraud icosphere").
std::string series_name(Shading mode, const std::string& rings, int floor_divs, const std::string& quality);

// The summary of one series (renderer, size, shading, tessellation, quality): indices into the points.
struct SeriesSummary {
  std::string renderer;
  int width = 0, height = 0;
  Shading shading = Shading::phong;
  std::string rings;
  int floor_divs = 1;
  std::string quality;
  std::optional<std::size_t> cheapest_reaching;  // lowest median_ms with RMSE <= target
  std::optional<std::size_t> best_within;        // lowest RMSE with median_ms <= budget
};
std::vector<SeriesSummary> summarize(const std::vector<SweepPoint>& points, double target_rmse, double budget_ms);

// The error the summary and the plot use (ray tracer, all objects, interior RMSE), or
// nothing when the ray tracer was not run for the point.
std::optional<double> headline_error(const SweepPoint& point);

extern const char* const kSweepColumns;  // what the CSV columns and JSON keys are, for --help
std::string to_csv(const std::vector<SweepPoint>& points, int objects);
nlohmann::ordered_json to_json(const Machine& machine, const nlohmann::ordered_json& settings,
                               const std::vector<SweepPoint>& points, int objects,
                               const std::vector<SeriesSummary>& summary, double target_rmse, double budget_ms);
std::string summary_text(const std::vector<SweepPoint>& points, const std::vector<SeriesSummary>& summary,
                         double target_rmse, double budget_ms);

// One shell word: `text` single-quoted, each ' written as '\''.
std::string shell_quoted(const std::string& text);

// Writes `text` to `path` completely or not at all (temporary file, then rename).
Status write_text_file(const std::string& path, const std::string& text);

}  // namespace facet::cli
