#include "sweep_report.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>
#include <tuple>

namespace facet::cli {
namespace {

std::string format(const char* fmt, auto... args) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, fmt, args...);
  return buffer;
}

// The figures of one comparison, in column order; psnr_db is +inf for identical images.
constexpr const char* kMetricNames[] = {"rmse",         "psnr_db",      "p99_abs",           "max_abs",
                                        "share_over_1", "share_over_8", "coverage_mismatch", "pixels_compared"};

std::vector<double> metric_values(const ImageMetrics& m) {
  return {m.rmse,         m.psnr_db,      double(m.p99_abs_error),     double(m.max_abs_error),
          m.share_over_1, m.share_over_8, double(m.coverage_mismatch), double(m.pixels_compared)};
}

std::string csv_number(double v) {
  if (std::isinf(v)) return "inf";
  if (v == std::floor(v) && std::fabs(v) < 1e15) return format("%.0f", v);
  return format("%.6g", v);
}

nlohmann::ordered_json json_metrics(const ImageMetrics& m) {
  nlohmann::ordered_json j;
  const std::vector<double> values = metric_values(m);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string name = kMetricNames[i];
    if (name == "psnr_db")
      j[name] = std::isfinite(values[i]) ? nlohmann::ordered_json(values[i]) : nlohmann::ordered_json();
    else if (i >= 2 && name != "share_over_1" && name != "share_over_8") j[name] = std::uint64_t(values[i]);
    else j[name] = values[i];
  }
  return j;
}

nlohmann::ordered_json json_errors(const ErrorFigures& e) {
  if (!e.measured) return nullptr;
  nlohmann::ordered_json j;
  j["all"] = json_metrics(e.all);
  nlohmann::ordered_json objects = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < e.objects.size(); ++k) {
    nlohmann::ordered_json o = json_metrics(e.objects[k]);
    o["id"] = k + 1;
    objects.push_back(o);
  }
  j["objects"] = objects;
  return j;
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

const char* const kSweepColumns = R"(CSV (one row per point; the JSON's "points" hold the same figures):
  renderer (facet or llvmpipe), scene, shading, divs, rings (y, angle or icosphere), floor_divs,
  quality (facet's shading quality; empty for llvmpipe), width, height, triangles
  (scene), frames (timed, after one warm-up), median_ms, min_ms, then for R in rt
  (against the ray tracer), ref (against the reference rasterizer) and std (against
  facet's image at the standard quality, when --quality lists it), for O in all and id1, id2, ... (one object, by instance index + 1):
  R_O_rmse, R_O_psnr_db (inf when exact), R_O_p99_abs, R_O_max_abs (8-bit levels),
  R_O_share_over_1, R_O_share_over_8 (share of compared pixels off by more than 1 / 8
  levels), R_O_coverage_mismatch, R_O_pixels_compared; empty where R was not run.
JSON: {"machine": {cpu_model, cores, threads, isa, compiler, gl_renderer},
  "settings": {the sweep's options, seconds}, "objects": N,
  "points": [{renderer, scene, shading, divs, rings, floor_divs, quality, width, height,
  triangles, frames, median_ms, min_ms, frame_ms, vs_raytrace, vs_reference,
  vs_standard: {all: {metrics}, objects: [{id, metrics}]} or null}],
  "summary": [{renderer, width, height, shading, rings, floor_divs, quality, target_rmse,
  cheapest_reaching, budget_ms, best_within: point index or null}]}.)";

Machine describe_machine(int threads, const std::string& isa) {
  Machine m;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      m.cpu_model = colon == std::string::npos ? line : line.substr(line.find_first_not_of(' ', colon + 1));
      break;
    }
  m.cores = int(std::thread::hardware_concurrency());
  m.threads = threads;
  m.isa = isa;
#if defined(__clang__)
  m.compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
  m.compiler = "gcc " __VERSION__;
#else
  m.compiler = "unknown";
#endif
  return m;
}

std::string series_name(Shading mode, const std::string& rings, int floor_divs, const std::string& quality) {
  std::string name = to_string(mode);
  if (rings == "icosphere") name += " icosphere";
  else if (rings != "y") name += " rings-" + rings;
  if (floor_divs != 1) name += " floor-" + std::to_string(floor_divs);
  if (!quality.empty() && quality != "standard") name += " quality-" + quality;
  return name;
}

std::optional<double> headline_error(const SweepPoint& p) {
  if (!p.vs_raytrace.measured || p.vs_raytrace.all.pixels_compared == 0) return std::nullopt;
  return p.vs_raytrace.all.rmse;
}

std::vector<SeriesSummary> summarize(const std::vector<SweepPoint>& points, double target_rmse, double budget_ms) {
  std::vector<SeriesSummary> out;
  std::map<std::tuple<std::string, int, int, int, std::string, int, std::string>, std::size_t> series;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const SweepPoint& p = points[i];
    const auto key = std::make_tuple(p.renderer, p.width, p.height, int(p.shading), p.rings, p.floor_divs, p.quality);
    auto [it, added] = series.try_emplace(key, out.size());
    if (added)
      out.push_back(
          {p.renderer, p.width, p.height, p.shading, p.rings, p.floor_divs, p.quality, std::nullopt, std::nullopt});
    SeriesSummary& s = out[it->second];
    const std::optional<double> error = headline_error(p);
    if (!error) continue;
    if (*error <= target_rmse && (!s.cheapest_reaching || p.median_ms < points[*s.cheapest_reaching].median_ms))
      s.cheapest_reaching = i;
    if (p.median_ms <= budget_ms && (!s.best_within || *error < *headline_error(points[*s.best_within])))
      s.best_within = i;
  }
  return out;
}

std::string to_csv(const std::vector<SweepPoint>& points, int objects) {
  std::string text =
      "renderer,scene,shading,divs,rings,floor_divs,quality,width,height,triangles,frames,median_ms,min_ms";
  for (const char* r : {"rt", "ref", "std"})
    for (int o = 0; o <= objects; ++o)
      for (const char* metric : kMetricNames)
        text += std::string(",") + r + "_" + (o == 0 ? std::string("all") : "id" + std::to_string(o)) + "_" + metric;
  text += '\n';
  for (const SweepPoint& p : points) {
    text += p.renderer + "," + p.scene + "," + to_string(p.shading) + "," + std::to_string(p.divs) + "," + p.rings +
            "," + std::to_string(p.floor_divs) + "," + p.quality + "," + std::to_string(p.width) + "," +
            std::to_string(p.height) + "," + std::to_string(p.triangles) + "," + std::to_string(p.frame_ms.size()) +
            "," + csv_number(p.median_ms) + "," + csv_number(p.min_ms);
    for (const ErrorFigures* e : {&p.vs_raytrace, &p.vs_reference, &p.vs_standard})
      for (int o = 0; o <= objects; ++o) {
        const bool have = e->measured && (o == 0 || std::size_t(o) <= e->objects.size());
        const std::vector<double> values = have ? metric_values(o == 0 ? e->all : e->objects[std::size_t(o - 1)])
                                                : std::vector<double>(std::size(kMetricNames), 0.0);
        for (double v : values) {
          text += ',';
          if (have) text += csv_number(v);
        }
      }
    text += '\n';
  }
  return text;
}

nlohmann::ordered_json to_json(const Machine& machine, const nlohmann::ordered_json& settings,
                               const std::vector<SweepPoint>& points, int objects,
                               const std::vector<SeriesSummary>& summary, double target_rmse, double budget_ms) {
  nlohmann::ordered_json j;
  j["machine"] = {{"cpu_model", machine.cpu_model},
                  {"cores", machine.cores},
                  {"threads", machine.threads},
                  {"isa", machine.isa},
                  {"compiler", machine.compiler},
                  {"gl_renderer", machine.gl_renderer.empty() ? nlohmann::ordered_json()
                                                              : nlohmann::ordered_json(machine.gl_renderer)}};
  j["settings"] = settings;
  j["objects"] = objects;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const SweepPoint& p : points) {
    nlohmann::ordered_json r;
    r["renderer"] = p.renderer;
    r["scene"] = p.scene;
    r["shading"] = to_string(p.shading);
    r["divs"] = p.divs;
    r["rings"] = p.rings;
    r["floor_divs"] = p.floor_divs;
    r["quality"] = p.quality.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(p.quality);
    r["width"] = p.width;
    r["height"] = p.height;
    r["triangles"] = p.triangles;
    r["frames"] = p.frame_ms.size();
    r["median_ms"] = p.median_ms;
    r["min_ms"] = p.min_ms;
    r["frame_ms"] = p.frame_ms;
    r["vs_raytrace"] = json_errors(p.vs_raytrace);
    r["vs_reference"] = json_errors(p.vs_reference);
    r["vs_standard"] = json_errors(p.vs_standard);
    rows.push_back(r);
  }
  j["points"] = rows;
  nlohmann::ordered_json series = nlohmann::ordered_json::array();
  auto index = [](const std::optional<std::size_t>& i) {
    return i ? nlohmann::ordered_json(*i) : nlohmann::ordered_json();
  };
  for (const SeriesSummary& s : summary)
    series.push_back({{"renderer", s.renderer},
                      {"width", s.width},
                      {"height", s.height},
                      {"shading", to_string(s.shading)},
                      {"rings", s.rings},
                      {"floor_divs", s.floor_divs},
                      {"quality", s.quality.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(s.quality)},
                      {"target_rmse", target_rmse},
                      {"cheapest_reaching", index(s.cheapest_reaching)},
                      {"budget_ms", budget_ms},
                      {"best_within", index(s.best_within)}});
  j["summary"] = series;
  return j;
}

std::string summary_text(const std::vector<SweepPoint>& points, const std::vector<SeriesSummary>& summary,
                         double target_rmse, double budget_ms) {
  std::string text = format(
      "Summary (error: interior RMSE against the ray tracer, 8-bit levels):\n"
      "  %-42s %-40s %s\n",
      "renderer size mode", format("cheapest reaching RMSE <= %g", target_rmse).c_str(),
      format("lowest RMSE within %g ms", budget_ms).c_str());
  for (const SeriesSummary& s : summary) {
    auto describe = [&](const std::optional<std::size_t>& i) {
      if (!i) return std::string("none");
      const SweepPoint& p = points[*i];
      return format("divs %d: %.3f ms, RMSE %.3f", p.divs, p.median_ms, *headline_error(p));
    };
    const std::string name = s.renderer + " " + size_text(s.width, s.height) + " " +
                             series_name(s.shading, s.rings, s.floor_divs, s.quality);
    text += format("  %-42s %-40s %s\n", name.c_str(), describe(s.cheapest_reaching).c_str(),
                   describe(s.best_within).c_str());
  }
  return text;
}

std::string shell_quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

Status write_text_file(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(temporary, ec);
      return Status::error(StatusCode::io_error, "cannot write '" + path + "'");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    return Status::error(StatusCode::io_error, "cannot write '" + path + "': " + ec.message());
  }
  return Status::success();
}

}  // namespace facet::cli
