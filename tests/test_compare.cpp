// compare_images (docs/design.md section 5) on small synthetic images.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "facet/compare.hpp"

using namespace facet;

namespace {

struct Image {
  int width, height;
  std::vector<std::uint8_t> rgba;
  std::vector<std::uint32_t> ids;
  Image(int w, int h) : width(w), height(h), rgba(std::size_t(4 * w * h), 0), ids(std::size_t(w * h), 0) {}
  std::uint8_t* at(int x, int y) { return &rgba[std::size_t(4 * (y * width + x))]; }
  void set(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint32_t id) {
    std::uint8_t* p = at(x, y);
    p[0] = r, p[1] = g, p[2] = b, p[3] = id ? 255 : 0;
    ids[std::size_t(y * width + x)] = id;
  }
  ImageView view() const { return {rgba.data(), width, height, 4 * width, ids.data(), width}; }
  ImageView alpha_view() const { return {rgba.data(), width, height, 4 * width}; }
};

Image filled(int w, int h, std::uint32_t id) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.set(x, y, std::uint8_t(10 * x), std::uint8_t(7 * y), 100, id);
  return img;
}

}  // namespace

TEST_CASE("identical images: rmse 0, psnr +inf, nothing off") {
  const Image a = filled(6, 4, 1);
  const ImageMetrics m = compare_images(a.view(), a.view());
  CHECK(m.pixels_compared == 24);
  CHECK(m.covered_a == 24);
  CHECK(m.covered_b == 24);
  CHECK(m.coverage_mismatch == 0);
  CHECK(m.rmse == 0);
  CHECK(m.psnr_db == std::numeric_limits<double>::infinity());
  CHECK(m.max_abs_error == 0);
  CHECK(m.share_over_1 == 0);
  CHECK(m.share_over_8 == 0);
}

TEST_CASE("a known difference gives the exact RMSE, PSNR, max and shares") {
  const Image a = filled(4, 1, 1);
  Image b = a;
  b.at(0, 0)[0] += 3;                      // pixel 0: 3 levels in red
  b.at(1, 0)[1] += 10, b.at(1, 0)[2] -= 10;  // pixel 1: 10 levels in green and blue
  b.at(3, 0)[0] += 1, b.at(3, 0)[1] += 1, b.at(3, 0)[2] += 1;  // pixel 3: 1 level everywhere
  const ImageMetrics m = compare_images(a.view(), b.view());
  // Squares: 9 + 100 + 100 + 3 = 212 over 4 pixels * 3 channels.
  const double rmse = std::sqrt(212.0 / 12.0);
  CHECK(m.pixels_compared == 4);
  CHECK(m.rmse == doctest::Approx(rmse));
  CHECK(m.psnr_db == doctest::Approx(20 * std::log10(255 / rmse)));
  CHECK(m.psnr_db == doctest::Approx(35.6593).epsilon(1e-5));
  CHECK(m.max_abs_error == 10);
  CHECK(m.share_over_1 == doctest::Approx(0.5));   // pixels 0 and 1; pixel 3 is off by 1 only
  CHECK(m.share_over_8 == doctest::Approx(0.25));  // pixel 1
  // Symmetric in A and B.
  CHECK(compare_images(b.view(), a.view()).rmse == doctest::Approx(rmse));
}

TEST_CASE("p99_abs_error: the nearest-rank 99th percentile of each pixel's largest channel error") {
  // 200 pixels: 197 exact, then 1, 5 and 40 levels off in one channel each. Rank
  // ceil(0.99 * 200) = 198: the 198th smallest error is 1; with one more pixel 5 levels off
  // (a 5 replacing an exact pixel) the 198th is 5.
  const Image a = filled(200, 1, 1);
  Image b = a;
  b.at(197, 0)[1] += 1, b.at(198, 0)[2] += 5, b.at(199, 0)[0] += 40;
  ImageMetrics m = compare_images(a.view(), b.view());
  CHECK(m.p99_abs_error == 1);
  CHECK(m.max_abs_error == 40);
  b.at(0, 0)[0] += 5;
  m = compare_images(a.view(), b.view());
  CHECK(m.p99_abs_error == 5);
  CHECK(compare_images(a.view(), a.view()).p99_abs_error == 0);
  // One pixel: the percentile is that pixel's error.
  const Image c = filled(1, 1, 1);
  Image d = c;
  d.at(0, 0)[2] += 7;
  CHECK(compare_images(c.view(), d.view()).p99_abs_error == 7);
}

TEST_CASE("object > 0: the figures of one object alone") {
  // ids 1 on x < 4, 2 on x >= 4 in A; B shows object 2 from x >= 3 (one pixel of object 1
  // taken) and differs by 9 levels on object 2 at x = 6, by 3 on object 1 at x = 0.
  Image a(8, 1), b(8, 1);
  for (int x = 0; x < 8; ++x) {
    a.set(x, 0, 50, 50, 50, x < 4 ? 1 : 2);
    b.set(x, 0, 50, 50, 50, x < 3 ? 1 : 2);
  }
  b.at(6, 0)[0] += 9;
  b.at(0, 0)[1] += 3;
  const ImageMetrics one = compare_images(a.view(), b.view(), 0, 1);
  CHECK(one.covered_a == 4);
  CHECK(one.covered_b == 3);
  CHECK(one.coverage_mismatch == 1);  // x = 3
  CHECK(one.pixels_compared == 3);
  CHECK(one.max_abs_error == 3);
  CHECK(one.rmse == doctest::Approx(std::sqrt(9.0 / 9.0)));
  const ImageMetrics two = compare_images(a.view(), b.view(), 0, 2);
  CHECK(two.covered_a == 4);
  CHECK(two.covered_b == 5);
  CHECK(two.coverage_mismatch == 1);
  CHECK(two.pixels_compared == 4);
  CHECK(two.max_abs_error == 9);
  const ImageMetrics all = compare_images(a.view(), b.view());
  CHECK(all.pixels_compared == 8);  // both covered everywhere, whatever the object
  CHECK(all.coverage_mismatch == 0);
  CHECK(compare_images(a.view(), b.view(), 0, 3).pixels_compared == 0);  // no such object
}

TEST_CASE("coverage: only pixels covered in both are compared; mismatches are counted") {
  Image a = filled(4, 1, 1), b = filled(4, 1, 1);
  a.set(3, 0, 0, 0, 0, 0);    // A covers 0, 1, 2
  b.set(0, 0, 0, 0, 0, 0);    // B covers 1, 2, 3
  b.at(3, 0)[0] = 255;        // differences where only one covers do not count
  SUBCASE("by id plane") {
    const ImageMetrics m = compare_images(a.view(), b.view());
    CHECK(m.covered_a == 3);
    CHECK(m.covered_b == 3);
    CHECK(m.coverage_mismatch == 2);
    CHECK(m.pixels_compared == 2);
    CHECK(m.rmse == 0);
  }
  SUBCASE("by alpha when there is no id plane") {
    const ImageMetrics m = compare_images(a.alpha_view(), b.alpha_view());
    CHECK(m.coverage_mismatch == 2);
    CHECK(m.pixels_compared == 2);
  }
  SUBCASE("the id plane wins over alpha") {
    a.ids[1] = 0;  // alpha still 255 there
    const ImageMetrics m = compare_images(a.view(), b.view());
    CHECK(m.covered_a == 2);
    CHECK(m.pixels_compared == 1);
  }
}

TEST_CASE("different sizes or empty views give empty metrics") {
  const Image a = filled(4, 2, 1), b = filled(2, 4, 1);
  CHECK(compare_images(a.view(), b.view()).pixels_compared == 0);
  CHECK(compare_images(a.view(), ImageView{}).pixels_compared == 0);
  CHECK(compare_images(a.view(), b.view()).covered_a == 0);
}

TEST_CASE("interior_k drops the pixels within k pixels of an object boundary of A") {
  // Two objects side by side, no background: ids 1 for x < 8, 2 for x >= 8. The boundary
  // runs between columns 7 and 8, each 1 pixel from it; the image border is no boundary.
  Image a(16, 10);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 16; ++x) a.set(x, y, 50, 50, 50, x < 8 ? 1 : 2);
  Image b = a;
  b.at(6, 3)[0] += 100;  // 2 pixels from the boundary
  b.at(4, 5)[1] += 50;   // 4 pixels from it
  CHECK(compare_images(a.view(), b.view(), 0).max_abs_error == 100);
  ImageMetrics m = compare_images(a.view(), b.view(), 1);
  CHECK(m.pixels_compared == 14 * 10);  // columns 7 and 8 dropped
  CHECK(m.max_abs_error == 100);
  m = compare_images(a.view(), b.view(), 2);
  CHECK(m.pixels_compared == 12 * 10);  // columns 6..9
  CHECK(m.max_abs_error == 50);
  m = compare_images(a.view(), b.view(), 3);
  CHECK(m.pixels_compared == 10 * 10);  // columns 5..10
  CHECK(m.max_abs_error == 50);
  m = compare_images(a.view(), b.view(), 4);
  CHECK(m.pixels_compared == 8 * 10);   // columns 4..11
  CHECK(m.max_abs_error == 0);
  CHECK(m.covered_a == 160);  // coverage counts are not masked
}

TEST_CASE("interior mask: Chebyshev squares around every boundary pixel, against brute force") {
  // Random blob images (a few ids, background 0) with and without an id plane; B differs
  // from A at one pixel p; p is compared iff no boundary pixel of A (a pixel whose label
  // differs from a 4-neighbour's) lies within Chebyshev distance k - 1 of it.
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 6; ++trial) {
    const int w = 13 + trial, h = 11;
    Image a(w, h);
    std::uniform_int_distribution<int> coarse(0, 2);
    std::vector<int> cell(std::size_t((w / 4 + 1) * (h / 4 + 1)));
    for (int& c : cell) c = coarse(rng);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int id = cell[std::size_t((y / 4) * (w / 4 + 1) + x / 4)];
        a.set(x, y, 90, 90, 90, std::uint32_t(id));
      }
    const bool with_ids = trial % 2 == 0;
    auto label = [&](int x, int y) {
      const std::uint32_t id = a.ids[std::size_t(y * w + x)];
      return with_ids ? id : std::uint32_t(id != 0);
    };
    auto is_boundary = [&](int x, int y) {
      const std::uint32_t id = label(x, y);
      return (x > 0 && label(x - 1, y) != id) || (x + 1 < w && label(x + 1, y) != id) ||
             (y > 0 && label(x, y - 1) != id) || (y + 1 < h && label(x, y + 1) != id);
    };
    for (int k = 1; k <= 4; ++k) {
      const int r = k - 1;
      int mismatches = 0;
      for (int py = 0; py < h; ++py)
        for (int px = 0; px < w; ++px) {
          if (label(px, py) == 0) continue;
          bool near = false;
          for (int y = std::max(0, py - r); y <= std::min(h - 1, py + r); ++y)
            for (int x = std::max(0, px - r); x <= std::min(w - 1, px + r); ++x) near = near || is_boundary(x, y);
          Image b = a;
          b.at(px, py)[2] += 20;
          const ImageView va = with_ids ? a.view() : a.alpha_view();
          const ImageView vb = with_ids ? b.view() : b.alpha_view();
          const bool compared = compare_images(va, vb, k).max_abs_error == 20;
          mismatches += compared == near;
        }
      CHECK_MESSAGE(mismatches == 0, "trial ", trial, " k ", k);
    }
  }
}
