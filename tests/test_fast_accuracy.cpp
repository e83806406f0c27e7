// The fast path against the reference rasterizer (docs/design.md section 5): on the three
// built-in scenes, at 600x600 and 1920x1080, divs 15 and 150, every shading mode,
//   - coverage differs on at most 0.01% of the reference's covered pixels,
//   - at least 99.9% of the pixels covered in both are within 1 level on every channel,
//   - no pixel is more than 4 levels off on any channel, measured against the reference's
//     3x3 neighbourhood: a pixel may take the value of a reference neighbour.
// Why the neighbourhood: fixed-point snapping (1/256 px) and float32 coordinates move an
// edge by up to ~1/500 px against the unsnapped double-precision reference, so a pixel
// center that lies that close to an edge can land on the other side of it. Where the two
// sides differ a lot (a flat-shaded facet edge, a sphere meeting the floor), that pixel then
// shows the neighbouring surface, exactly as the reference shows it one pixel away. No
// fixed-point rasterizer avoids this against an unsnapped reference, so the strict per-pixel
// maximum is printed (and its outliers listed) but the bar is the neighbourhood one.
// Every cell's figures are printed as a table. Sanitizer builds run only the 600x600,
// divs 15 cells (the reference needs 1-3 s per 1080p divs 150 frame in Release).
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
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

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong, Shading::curved};

struct Cell {
  std::string_view scene;
  int width, height, divs;
  Shading shading;
};

struct CellFigures {
  std::uint64_t covered_reference = 0, compared = 0, coverage_mismatch = 0;
  double coverage_mismatch_percent = 0;
  double share_within_1 = 0;
  int max_error = 0;               // strict: same pixel in both images
  int max_error_neighbourhood = 0; // against the best of the reference's 3x3 neighbourhood
  // Diagnostics for a failing cell: pixels covered in both that are more than kMaxAbsError
  // off, and the worst one, with both images' object ids (a differing id means a different
  // surface won the pixel, not a shading error).
  std::uint64_t over_bar = 0, over_bar_other_object = 0;
  int worst_x = -1, worst_y = -1;
  std::uint8_t worst_ref[3] = {}, worst_fast[3] = {};
  std::uint32_t worst_ref_id = 0, worst_fast_id = 0;
};

std::string cell_label(const Cell& c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s %dx%d divs %d %s", std::string(c.scene).c_str(), c.width,
                c.height, c.divs, to_string(c.shading));
  return buf;
}

int channel_error(const std::uint8_t* a, const std::uint8_t* b) {
  int e = 0;
  for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(int(a[k]) - int(b[k])));
  return e;
}

// Every pixel covered in both: the strict outliers (over kMaxAbsError), the worst one, and
// the neighbourhood error (the fast pixel against the closest of the reference's covered
// 3x3 neighbours, the pixel itself included).
void find_outliers(const FrameBuffers& ref, const FrameBuffers& out, CellFigures& f) {
  int worst = -1;
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x) {
      const std::size_t i = std::size_t(y) * ref.width + x;
      const std::uint8_t* a = &ref.color[4 * i];
      const std::uint8_t* b = &out.color[4 * i];
      if (a[3] == 0 || b[3] == 0) continue;
      const int e = channel_error(a, b);
      if (e == 0) continue;
      int nearest = e;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (qx < 0 || qy < 0 || qx >= ref.width || qy >= ref.height) continue;
          const std::uint8_t* q = &ref.color[4 * (std::size_t(qy) * ref.width + qx)];
          if (q[3] != 0) nearest = std::min(nearest, channel_error(q, b));
        }
      f.max_error_neighbourhood = std::max(f.max_error_neighbourhood, nearest);
      if (e <= kMaxAbsError) continue;
      ++f.over_bar;
      f.over_bar_other_object += ref.ids[i] != out.ids[i];
      if (e > worst) {
        worst = e;
        f.worst_x = x;
        f.worst_y = y;
        std::copy(a, a + 3, f.worst_ref);
        std::copy(b, b + 3, f.worst_fast);
        f.worst_ref_id = ref.ids[i];
        f.worst_fast_id = out.ids[i];
      }
    }
}

// Renders the cell with the reference and with `fast` (into `out`), and measures B = fast
// against A = reference.
CellFigures measure(Renderer& fast, const Cell& c, FrameBuffers& out) {
  const Scene& scene = facet::test::builtin_scene(c.scene, c.divs);
  FrameBuffers ref(c.width, c.height);
  const Status rs = render_reference(scene, c.shading, ref.color_view(), ref.depth_view(), ref.id_view());
  REQUIRE_MESSAGE(rs.ok(), cell_label(c), ": render_reference: ", describe(rs));
  const Status fs = fast.render(scene, c.shading, out.color_view(), out.depth_view(), out.id_view());
  REQUIRE_MESSAGE(fs.ok(), cell_label(c), ": Renderer::render: ", describe(fs));

  const ImageMetrics m = compare_images(ref.image(), out.image());
  CellFigures f;
  f.covered_reference = m.covered_a;
  f.compared = m.pixels_compared;
  f.coverage_mismatch = m.coverage_mismatch;
  f.coverage_mismatch_percent = m.covered_a ? 100.0 * double(m.coverage_mismatch) / double(m.covered_a) : 0;
  f.share_within_1 = 1.0 - m.share_over_1;
  f.max_error = m.max_abs_error;
  if (f.max_error > 0) find_outliers(ref, out, f);
  return f;
}

std::string outlier_line(const char* first_column, const Cell& c, const CellFigures& f) {
  if (f.over_bar == 0) return {};
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s %s: %llu px over %d levels (%llu where the visible object differs); worst %d at "
                "(%d, %d): reference (%d, %d, %d) id %u, fast (%d, %d, %d) id %u\n",
                first_column, cell_label(c).c_str(), static_cast<unsigned long long>(f.over_bar), kMaxAbsError,
                static_cast<unsigned long long>(f.over_bar_other_object), f.max_error, f.worst_x, f.worst_y,
                f.worst_ref[0], f.worst_ref[1], f.worst_ref[2], f.worst_ref_id, f.worst_fast[0], f.worst_fast[1],
                f.worst_fast[2], f.worst_fast_id);
  return buf;
}

void check_bar(const Cell& c, const CellFigures& f) {
  INFO(cell_label(c));
  CHECK(f.covered_reference > 0);  // the cell draws something
  CHECK(f.compared > 0);
  CHECK(f.coverage_mismatch_percent <= kMaxCoverageMismatchPercent);
  CHECK(f.share_within_1 >= kMinShareWithin1);
  CHECK(f.max_error_neighbourhood <= kMaxAbsError);
}

std::string table_header(const char* first_column) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "| %-8s | %-11s | %-9s | %4s | %-7s | %9s | %8s | %10s | %9s |\n",
                first_column, "scene", "size", "divs", "mode", "covered", "cov. mismatch %",
                "within 1 %", "max error (3x3)");
  std::string s = buf;
  s += "| --- | --- | --- | ---: | --- | ---: | ---: | ---: | ---: |\n";
  return s;
}

std::string table_row(const char* first_column, const Cell& c, const CellFigures& f) {
  char size[24];
  std::snprintf(size, sizeof size, "%dx%d", c.width, c.height);
  char buf[240];
  std::snprintf(buf, sizeof buf, "| %-8s | %-11s | %-9s | %4d | %-7s | %9llu | %8.4f (%llu px) | %10.3f | %4d (%d) |\n",
                first_column, std::string(c.scene).c_str(), size, c.divs, to_string(c.shading),
                static_cast<unsigned long long>(f.covered_reference), f.coverage_mismatch_percent,
                static_cast<unsigned long long>(f.coverage_mismatch), 100.0 * f.share_within_1, f.max_error,
                f.max_error_neighbourhood);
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
    MESSAGE("sanitizer build: running only the 600x600 divs 15 cells (12 of 48)");
  }

  auto fast = make_renderer(Isa::automatic, 1920, 1080);
  const auto start = std::chrono::steady_clock::now();
  std::string table = table_header(to_string(fast->isa()));
  std::string outliers;
  for (std::string_view scene : facet::test::kFastPathScenes)
    for (const Size& size : sizes)
      for (int divs : divs_list)
        for (Shading mode : kModes) {
          const Cell cell{scene, size.width, size.height, divs, mode};
          FrameBuffers out(cell.width, cell.height);
          const CellFigures f = measure(*fast, cell, out);
          table += table_row(to_string(fast->isa()), cell, f);
          outliers += outlier_line(to_string(fast->isa()), cell, f);
          check_bar(cell, f);
        }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  MESSAGE("fast path (isa ", name(fast->isa()), ") vs render_reference; bar: coverage mismatch <= ",
          kMaxCoverageMismatchPercent, "% of the reference's covered pixels, >= ", 100 * kMinShareWithin1,
          "% of common pixels within 1 level, max error <= ", kMaxAbsError,
          " against the reference's 3x3 neighbourhood (strict per-pixel max first, neighbourhood max in brackets)", " (", seconds, " s)\n", table,
          outliers);
}

// Every kernel variant this CPU supports is held to the same bar. 600x600 divs 15 keeps this cheap
// enough for sanitizer builds too.
TEST_CASE("every ISA this CPU supports meets the accuracy bar at 600x600 divs 15") {
  std::string table = table_header("isa"), outliers, agreement;
  std::vector<FrameBuffers> scalar_images;  // one per cell, to compare the other ISAs with
  int variants = 0;
  for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon}) {
    if (!isa_supported(isa)) {
      MESSAGE("isa ", name(isa), " not supported by this CPU: skipped");
      continue;
    }
    ++variants;
    auto fast = make_renderer(isa, 600, 600);
    CHECK(fast->isa() == isa);
    std::size_t cell_index = 0, differing_cells = 0, differing_pixels = 0;
    for (std::string_view scene : facet::test::kFastPathScenes)
      for (Shading mode : kModes) {
        const Cell cell{scene, 600, 600, 15, mode};
        INFO("isa ", name(isa));
        FrameBuffers out(600, 600);
        const CellFigures f = measure(*fast, cell, out);
        table += table_row(to_string(isa), cell, f);
        outliers += outlier_line(to_string(isa), cell, f);
        check_bar(cell, f);
        if (isa == Isa::scalar) {
          scalar_images.push_back(std::move(out));
        } else if (cell_index < scalar_images.size()) {
          const std::size_t d = out.differing_pixels(scalar_images[cell_index]);
          differing_cells += d != 0;
          differing_pixels += d;
        }
        ++cell_index;
      }
    // The renderer promises bit-identical output across threads and budgets, not across
    // ISAs (FMA where the ISA has it, two roundings where not; different 1/sqrt
    // estimates), so this is reported, not asserted.
    if (isa != Isa::scalar)
      agreement += name(isa) + " vs scalar: " + std::to_string(differing_cells) + " of " +
                   std::to_string(cell_index) + " cells differ, " + std::to_string(differing_pixels) +
                   " pixels (color, 1/z bits or id)\n";
  }
  CHECK(variants >= 1);  // scalar is always available
  MESSAGE("each ISA variant vs render_reference\n", table, outliers, agreement);
}
