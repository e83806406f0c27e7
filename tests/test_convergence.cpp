// The reference rasterizer against the analytic ray tracer on `spheres` (docs/design.md section 5):
// the algorithm's error per shading mode and tessellation, over the interior (2 pixels
// around every object boundary of the ray-traced image left out, as in docs/design.md section 5).
#include <doctest/doctest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "support/build_flavor.hpp"
#include "facet/builtin_scenes.hpp"
#include "facet/compare.hpp"
#include "facet/raytrace.hpp"
#include "facet/reference.hpp"

using namespace facet;

namespace {

using facet::test::kSanitized;  // support/build_flavor.hpp

// 600x600 is the scene's canvas; a sanitizer build (3-10x slower) renders 300x300 and
// skips divs 240 (115,200 triangles per mode), keeping the run short.
constexpr int kSize = kSanitized ? 300 : 600;
constexpr int kInterior = 2;

// Floors for the finest divs run (240, or 60 under a sanitizer), a few dB under the values
// measured (docs/design.md section 5; the test prints them).
constexpr double kPhongAllFloorDb = kSanitized ? 60 : 70;
constexpr double kSpheresFloorDb[3] = {kSanitized ? 40.0 : 50.0, kSanitized ? 43.0 : 58.0,
                                       kSanitized ? 60.0 : 70.0};  // flat, Gouraud, Phong

struct Frame {
  std::vector<std::uint8_t> rgba = std::vector<std::uint8_t>(std::size_t(4 * kSize * kSize));
  std::vector<std::uint32_t> ids = std::vector<std::uint32_t>(std::size_t(kSize * kSize));
  ColorView color() { return {rgba.data(), kSize, kSize, 4 * kSize}; }
  IdView id() { return {ids.data(), kSize, kSize, kSize}; }
  ImageView view() const { return {rgba.data(), kSize, kSize, 4 * kSize, ids.data(), kSize}; }

  // The same image with only the instances [first, last] (ids first+1..last+1) covered.
  Frame only(std::uint32_t first, std::uint32_t last) const {
    Frame f = *this;
    for (std::uint32_t& id : f.ids)
      if (id < first + 1 || id > last + 1) id = 0;
    return f;
  }
};

// `spheres` instances: 0 red, 1 green, 2 blue, 3 the floor.
struct Subset {
  const char* name;
  std::uint32_t first, last;
};
constexpr Subset kSubsets[] = {{"all objects", 0, 3}, {"spheres", 0, 2}, {"red sphere", 0, 0}};

std::string row(Shading mode, const Subset& subset, int divs, const ImageMetrics& m) {
  char line[240];
  std::snprintf(line, sizeof line,
                "%-7s %-11s divs %3d: RMSE %6.3f  PSNR %6.2f dB  max %3d  >1 %6.3f%%  >8 %6.3f%%  "
                "(%llu px; coverage mismatch %llu)",
                to_string(mode), subset.name, divs, m.rmse, m.psnr_db, m.max_abs_error,
                100 * m.share_over_1, 100 * m.share_over_8,
                static_cast<unsigned long long>(m.pixels_compared),
                static_cast<unsigned long long>(m.coverage_mismatch));
  return line;
}

}  // namespace

TEST_CASE("reference rasterizer vs ray tracer on spheres: interior error falls as divs grows") {
  Scene scene;
  REQUIRE(make_builtin_scene("spheres", 15, scene).ok());
  Frame traced;  // true spheres: independent of divs
  REQUIRE(raytrace(scene, {}, traced.color(), {}, traced.id()).ok());

  std::vector<int> divs_list = {15, 60};
  if (!kSanitized) divs_list.push_back(240);
  const std::string header = "spheres " + std::to_string(kSize) + "x" + std::to_string(kSize) +
                             ", interior k = " + std::to_string(kInterior) +
                             (kSanitized ? " (sanitizer build: divs 240 skipped)" : "");
  MESSAGE(header);
  for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
    // psnr[subset][divs index]
    std::vector<std::vector<double>> psnr(std::size(kSubsets));
    for (int divs : divs_list) {
      REQUIRE(make_builtin_scene("spheres", divs, scene).ok());
      Frame raster;
      REQUIRE(render_reference(scene, mode, raster.color(), {}, raster.id()).ok());
      for (std::size_t s = 0; s < std::size(kSubsets); ++s) {
        const Subset& subset = kSubsets[s];
        const ImageMetrics m = compare_images(traced.only(subset.first, subset.last).view(),
                                              raster.only(subset.first, subset.last).view(), kInterior);
        MESSAGE(row(mode, subset, divs, m));
        REQUIRE(m.pixels_compared > 0);
        psnr[s].push_back(m.psnr_db);
      }
    }
    // On the spheres every mode converges: PSNR rises strictly with the tessellation. With
    // the floor (two big triangles whatever divs is) flat and Gouraud stall, Phong does not.
    for (std::size_t i = 1; i < divs_list.size(); ++i) {
      CHECK(psnr[1][i] > psnr[1][i - 1]);
      CHECK(psnr[2][i] > psnr[2][i - 1]);
      if (mode == Shading::phong) CHECK(psnr[0][i] > psnr[0][i - 1]);
    }
    CHECK(psnr[1].back() >= kSpheresFloorDb[int(mode)]);
    if (mode == Shading::phong) CHECK(psnr[0].back() >= kPhongAllFloorDb);
  }
}
