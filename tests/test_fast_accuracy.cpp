// The fast path against the reference rasterizer (issue 3, "Accuracy"): on the three
// built-in scenes, at 600x600 and 1920x1080, divs 15 and 150, every shading mode,
//   - coverage differs on at most 0.01% of the reference's covered pixels,
//   - at least 99.9% of the pixels covered in both are within 1 level on every channel,
//   - no pixel is more than 4 levels off on any channel.
// Every cell's figures are printed as a table. Sanitizer builds run only the 600x600,
// divs 15 cells (the reference needs 1-3 s per 1080p divs 150 frame in Release).
#include <doctest/doctest.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "facet/compare.hpp"
#include "facet/reference.hpp"
#include "facet/renderer.hpp"
#include "support/build_flavor.hpp"
#include "support/describe.hpp"
#include "support/frame_buffers.hpp"
#include "support/scene_cache.hpp"

using namespace facet;
using facet::test::describe;
using facet::test::FrameBuffers;
using facet::test::name;

namespace {

constexpr double kMaxCoverageMismatchPercent = 0.01;
constexpr double kMinShareWithin1 = 0.999;
constexpr int kMaxAbsError = 4;

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};

struct Cell {
  std::string_view scene;
  int width, height, divs;
  Shading shading;
};

struct CellFigures {
  std::uint64_t covered_reference = 0, compared = 0, coverage_mismatch = 0;
  double coverage_mismatch_percent = 0;
  double share_within_1 = 0;
  int max_error = 0;
};

std::string cell_label(const Cell& c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s %dx%d divs %d %s", std::string(c.scene).c_str(), c.width,
                c.height, c.divs, to_string(c.shading));
  return buf;
}

// Renders the cell with the reference and with `fast`, and measures B = fast against A = reference.
CellFigures measure(Renderer& fast, const Cell& c) {
  const Scene& scene = facet::test::builtin_scene(c.scene, c.divs);
  FrameBuffers ref(c.width, c.height), out(c.width, c.height);
  const Status rs = render_reference(scene, c.shading, ref.color_view());
  REQUIRE_MESSAGE(rs.ok(), cell_label(c), ": render_reference: ", describe(rs));
  const Status fs = fast.render(scene, c.shading, out.color_view());
  REQUIRE_MESSAGE(fs.ok(), cell_label(c), ": Renderer::render: ", describe(fs));

  const ImageMetrics m = compare_images(ref.image(), out.image());
  CellFigures f;
  f.covered_reference = m.covered_a;
  f.compared = m.pixels_compared;
  f.coverage_mismatch = m.coverage_mismatch;
  f.coverage_mismatch_percent = m.covered_a ? 100.0 * double(m.coverage_mismatch) / double(m.covered_a) : 0;
  f.share_within_1 = 1.0 - m.share_over_1;
  f.max_error = m.max_abs_error;
  return f;
}

void check_bar(const Cell& c, const CellFigures& f) {
  INFO(cell_label(c));
  CHECK(f.covered_reference > 0);  // the cell draws something
  CHECK(f.compared > 0);
  CHECK(f.coverage_mismatch_percent <= kMaxCoverageMismatchPercent);
  CHECK(f.share_within_1 >= kMinShareWithin1);
  CHECK(f.max_error <= kMaxAbsError);
}

std::string table_header(const char* first_column) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "| %-8s | %-11s | %-9s | %4s | %-7s | %9s | %8s | %10s | %9s |\n",
                first_column, "scene", "size", "divs", "mode", "covered", "cov. mismatch %",
                "within 1 %", "max error");
  std::string s = buf;
  s += "| --- | --- | --- | ---: | --- | ---: | ---: | ---: | ---: |\n";
  return s;
}

std::string table_row(const char* first_column, const Cell& c, const CellFigures& f) {
  char size[24];
  std::snprintf(size, sizeof size, "%dx%d", c.width, c.height);
  char buf[240];
  std::snprintf(buf, sizeof buf, "| %-8s | %-11s | %-9s | %4d | %-7s | %9llu | %8.4f (%llu px) | %10.3f | %9d |\n",
                first_column, std::string(c.scene).c_str(), size, c.divs, to_string(c.shading),
                static_cast<unsigned long long>(f.covered_reference), f.coverage_mismatch_percent,
                static_cast<unsigned long long>(f.coverage_mismatch), 100.0 * f.share_within_1, f.max_error);
  return buf;
}

std::unique_ptr<Renderer> make_renderer(Isa isa, int max_width, int max_height) {
  RendererSettings settings;
  settings.max_width = max_width;
  settings.max_height = max_height;
  settings.isa = isa;
  std::unique_ptr<Renderer> r;
  const Status st = Renderer::create(settings, r);
  REQUIRE_MESSAGE(st.ok(), "Renderer::create(isa ", name(isa), "): ", describe(st));
  REQUIRE(r != nullptr);
  return r;
}

}  // namespace

TEST_CASE("fast path matches the reference within the accuracy bar on every built-in cell") {
  struct Size {
    int width, height;
  };
  std::vector<Size> sizes = {{600, 600}, {1920, 1080}};
  std::vector<int> divs_list = {15, 150};
  if (facet::test::kSanitized) {
    sizes = {{600, 600}};
    divs_list = {15};
    MESSAGE("sanitizer build: running only the 600x600 divs 15 cells (9 of 36)");
  }

  auto fast = make_renderer(Isa::automatic, 1920, 1080);
  const auto start = std::chrono::steady_clock::now();
  std::string table = table_header(to_string(fast->isa()));
  for (std::string_view scene : facet::test::kFastPathScenes)
    for (const Size& size : sizes)
      for (int divs : divs_list)
        for (Shading mode : kModes) {
          const Cell cell{scene, size.width, size.height, divs, mode};
          const CellFigures f = measure(*fast, cell);
          table += table_row(to_string(fast->isa()), cell, f);
          check_bar(cell, f);
        }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  MESSAGE("fast path (isa ", name(fast->isa()), ") vs render_reference; bar: coverage mismatch <= ",
          kMaxCoverageMismatchPercent, "% of the reference's covered pixels, >= ", 100 * kMinShareWithin1,
          "% of common pixels within 1 level, max error <= ", kMaxAbsError, " (", seconds, " s)\n", table);
}

// Issue 3: "the tests run every variant this CPU supports". 600x600 divs 15 keeps this cheap
// enough for sanitizer builds too.
TEST_CASE("every ISA this CPU supports meets the accuracy bar at 600x600 divs 15") {
  std::string table = table_header("isa");
  int variants = 0;
  for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512}) {
    if (!isa_supported(isa)) {
      MESSAGE("isa ", name(isa), " not supported by this CPU: skipped");
      continue;
    }
    ++variants;
    auto fast = make_renderer(isa, 600, 600);
    CHECK(fast->isa() == isa);
    for (std::string_view scene : facet::test::kFastPathScenes)
      for (Shading mode : kModes) {
        const Cell cell{scene, 600, 600, 15, mode};
        INFO("isa ", name(isa));
        const CellFigures f = measure(*fast, cell);
        table += table_row(to_string(isa), cell, f);
        check_bar(cell, f);
      }
  }
  CHECK(variants >= 1);  // scalar is always available
  MESSAGE("each ISA variant vs render_reference\n", table);
}
