// `facet compare A B`: docs/design.md section 5's metrics of image B against the reference A.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "facet/compare.hpp"
#include "image_files.hpp"

namespace facet::cli {
namespace {

struct CompareOptions {
  std::string a, b;
  int interior = 0;
  bool json = false;
};

ImageView view_of(const ImageWithIds& image) {
  return {image.image.rgba.data(), image.image.width,  image.image.height,
          4 * std::ptrdiff_t(image.image.width), image.ids.data(), image.image.width};
}

nlohmann::ordered_json to_json(const CompareOptions& o, const ImageMetrics& m) {
  nlohmann::ordered_json j;
  j["a"] = o.a;
  j["b"] = o.b;
  j["interior"] = o.interior;
  j["pixels_compared"] = m.pixels_compared;
  j["covered_a"] = m.covered_a;
  j["covered_b"] = m.covered_b;
  j["coverage_mismatch"] = m.coverage_mismatch;
  j["rmse"] = m.rmse;
  // JSON has no infinity: identical images (rmse 0) give psnr_db null.
  j["psnr_db"] = std::isfinite(m.psnr_db) ? nlohmann::ordered_json(m.psnr_db) : nlohmann::ordered_json();
  j["max_abs_error"] = m.max_abs_error;
  j["p99_abs_error"] = m.p99_abs_error;
  j["share_over_1"] = m.share_over_1;
  j["share_over_8"] = m.share_over_8;
  return j;
}

void print_human(const CompareOptions& o, const ImageMetrics& m) {
  std::printf("A (reference) %s, B %s%s\n", o.a.c_str(), o.b.c_str(),
              o.interior > 0 ? (", interior k = " + std::to_string(o.interior)).c_str() : "");
  if (m.pixels_compared == 0)
    std::printf("  no pixel is covered in both images%s\n", o.interior > 0 ? " (and interior)" : "");
  else if (std::isfinite(m.psnr_db))
    std::printf("  rmse %.4f, psnr %.2f dB, max abs %d levels, 99th percentile %d\n", m.rmse, m.psnr_db,
                m.max_abs_error, m.p99_abs_error);
  else
    std::printf("  rmse %.4f, psnr inf dB, max abs %d levels, 99th percentile %d\n", m.rmse, m.max_abs_error,
                m.p99_abs_error);
  std::printf("  off by > 1: %.4f%%, by > 8: %.4f%% of %llu pixels compared\n",
              100 * m.share_over_1, 100 * m.share_over_8, (unsigned long long)m.pixels_compared);
  std::printf("  covered: %llu in A, %llu in B, %llu in one only\n",
              (unsigned long long)m.covered_a, (unsigned long long)m.covered_b,
              (unsigned long long)m.coverage_mismatch);
}

int run_compare(const CompareOptions& o) {
  ImageWithIds a, b;
  if (Status s = read_image_with_ids(o.a, a); !s.ok()) return report(s);
  if (Status s = read_image_with_ids(o.b, b); !s.ok()) return report(s);
  if (a.image.width != b.image.width || a.image.height != b.image.height)
    return report(Status::error(
        StatusCode::invalid_argument,
        "images differ in size: " + o.a + " is " + std::to_string(a.image.width) + "x" +
            std::to_string(a.image.height) + ", " + o.b + " is " + std::to_string(b.image.width) +
            "x" + std::to_string(b.image.height)));
  const ImageMetrics m = compare_images(view_of(a), view_of(b), o.interior);
  if (o.json) std::cout << to_json(o, m).dump(2) << '\n';
  else print_human(o, m);
  return kExitOk;
}

}  // namespace

Command add_compare_command(CLI::App& parent) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* app = parent.add_subcommand(
      "compare", "error metrics of image B against the reference image A (docs/design.md section 5)");
  app->add_option("A", options->a, "reference PNG (its object boundaries define --interior)")
      ->type_name("A.png")
      ->required();
  app->add_option("B", options->b, "PNG to measure")->type_name("B.png")->required();
  app->add_option("--interior", options->interior,
                  "leave out pixels within K pixels of an object boundary of A")
      ->type_name("K")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000).description(""));
  app->add_flag("--json", options->json, "print the metrics as one JSON object on stdout");
  app->footer(
      "Pixels covered in both images are compared (coverage and object ids from the PNG\n"
      "alpha channel written by render/raytrace: 0 = background, each other value one\n"
      "object). Metrics: rmse and psnr_db (8-bit levels, over RGB), max_abs_error,\n"
      "p99_abs_error (99th percentile of a pixel's largest channel error, nearest rank),\n"
      "share_over_1 / share_over_8 (share of compared pixels off by more than 1 / 8\n"
      "levels in any channel), coverage_mismatch (covered in exactly one image),\n"
      "covered_a, covered_b, pixels_compared. --json keys: a, b, interior and those;\n"
      "psnr_db is null when the images are identical (infinite PSNR).\n"
      "Exit status: 0 ok; 2 usage error or sizes differ; 1 unreadable file.");
  return {app, [options] { return run_compare(*options); }};
}

}  // namespace facet::cli
