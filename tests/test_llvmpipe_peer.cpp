// The llvmpipe peer (bench/llvmpipe_peer) on a tiny frame: it prints the JSON it documents
// and writes a PNG that matches facet's reference rasterizer pixel for pixel up to float
// rounding (same projection, pixel centers, culling and illumination), with object ids in
// alpha; and `facet sweep --peer llvmpipe` puts its points beside facet's. Registered only
// when CMake finds OSMesa (otherwise ctest reports it skipped).
#include <doctest/doctest.h>

#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "facet/compare.hpp"
#include "facet/io.hpp"
#include "support/run_program.hpp"

using namespace facet::test;

namespace {

facet::io::Image read_image(const std::string& path) {
  facet::io::Image image;
  const facet::Status status = facet::io::read_png(path, image);
  INFO(status.message);
  REQUIRE(status.ok());
  return image;
}

facet::ImageView view(const facet::io::Image& image) {  // ids from alpha (the PNG convention)
  return {image.rgba.data(), image.width, image.height, 4 * std::ptrdiff_t(image.width)};
}

}  // namespace

TEST_CASE("the peer renders a tiny frame like facet's reference rasterizer, and reports its timing") {
  TempFolder folder("peer");
  for (const char* mode : {"flat", "gouraud", "phong"}) {
    const std::string m = mode;
    const ProgramRun peer = run_program(
        folder, FACET_PEER, "--size 64x48 --divs 15 --threads 2 --frames 3 --json --shading " + m + " --out p.png");
    INFO(mode << "\n" << peer.err);
    REQUIRE(peer.exit_code == 0);
    const nlohmann::json j = nlohmann::json::parse(peer.out);
    CHECK(j["renderer"] == "llvmpipe");
    CHECK(contains(j["gl_renderer"].get<std::string>(), "llvmpipe"));
    CHECK(j["width"] == 64);
    CHECK(j["height"] == 48);
    CHECK(j["shading"] == m);
    CHECK(j["frames"] == 3);
    CHECK(j["frame_ms"].size() == 3);
    CHECK(j["median_ms"].get<double>() > 0);
    CHECK(j["scene_triangles"] == 3 * 2 * 15 * 15 + 2);

    const ProgramRun ref = run_program(
        folder, FACET_CLI, "render --renderer reference --size 64x48 --divs 15 --shading " + m + " --out r.png");
    REQUIRE(ref.exit_code == 0);
    const facet::io::Image a = read_image(folder / "r.png"), b = read_image(folder / "p.png");
    REQUIRE(b.width == 64);
    REQUIRE(b.height == 48);
    const facet::ImageMetrics all = facet::compare_images(view(a), view(b));
    // Same pixels covered by the same objects (alpha encodes the id) but for the odd pixel
    // center on an edge; colors within float rounding of the double-precision reference.
    CHECK(all.pixels_compared > 1500);
    CHECK(all.coverage_mismatch <= 3);
    for (std::uint32_t id = 1; id <= 4; ++id)
      CHECK(facet::compare_images(view(a), view(b), 0, id).coverage_mismatch <= 3);
    CHECK(all.rmse < 1.0);
    CHECK(all.share_over_8 < 0.005);
  }
}

TEST_CASE("the peer's two draw methods give the same pixels, and --json names the one timed") {
  TempFolder folder("peer-draw");
  for (const char* mode : {"gouraud", "phong"}) {
    const std::string common = "--size 64x48 --divs 15 --frames 2 --json --shading " + std::string(mode);
    const ProgramRun indexed = run_program(folder, FACET_PEER, common + " --draw indexed --out i.png");
    const ProgramRun arrays = run_program(folder, FACET_PEER, common + " --draw arrays --out a.png");
    const ProgramRun automatic = run_program(folder, FACET_PEER, common);
    INFO(mode << "\n" << indexed.err << arrays.err << automatic.err);
    REQUIRE(indexed.exit_code == 0);
    REQUIRE(arrays.exit_code == 0);
    REQUIRE(automatic.exit_code == 0);
    CHECK(nlohmann::json::parse(indexed.out)["draw"] == "indexed");
    CHECK(nlohmann::json::parse(arrays.out)["draw"] == "arrays");
    const std::string chosen = nlohmann::json::parse(automatic.out)["draw"];
    CHECK((chosen == "indexed" || chosen == "arrays"));
    CHECK(slurp(folder / "i.png") == slurp(folder / "a.png"));
  }
  // Flat corners carry their triangle's values: always unrolled, whatever is asked.
  const ProgramRun flat = run_program(folder, FACET_PEER, "--size 32x32 --frames 1 --json --shading flat --draw indexed");
  REQUIRE(flat.exit_code == 0);
  CHECK(nlohmann::json::parse(flat.out)["draw"] == "arrays");
  const ProgramRun bad = run_program(folder, FACET_PEER, "--draw sideways");
  CHECK(bad.exit_code == 2);
  CHECK(contains(bad.err, "--draw"));
}

TEST_CASE("facet sweep --peer llvmpipe interleaves llvmpipe's points with facet's") {
  TempFolder folder("peer");
  const ProgramRun run = run_program(
      folder, FACET_CLI,
      std::string(
          "sweep --shading gouraud --divs 8 --sizes 48x48 --threads 2 --frames 3 --quiet --out s --peer llvmpipe "
          "--peer-path '") +
          FACET_PEER + "'");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(folder.path / "s.json"));
  REQUIRE(j["points"].size() == 2);
  CHECK(j["points"][0]["renderer"] == "facet");
  CHECK(j["points"][1]["renderer"] == "llvmpipe");
  CHECK(j["points"][1]["frames"] == 3);
  CHECK(contains(j["machine"]["gl_renderer"].get<std::string>(), "llvmpipe"));
  // Same scene, same algorithm: the two errors against the ray tracer agree closely.
  const double facet_rmse = j["points"][0]["vs_raytrace"]["all"]["rmse"];
  const double peer_rmse = j["points"][1]["vs_raytrace"]["all"]["rmse"];
  CHECK(peer_rmse == doctest::Approx(facet_rmse).epsilon(0.02));
  CHECK(j["points"][1]["vs_reference"]["all"]["rmse"].get<double>() < 1.0);
  CHECK(contains(run.out, "llvmpipe 48x48 gouraud"));
}

TEST_CASE("tools/llvmpipe_table.sh prints the facet-vs-llvmpipe Markdown table, one row per cell") {
  TempFolder folder("peer");
  const ProgramRun run =
      run_program(folder, "bash",
                  std::string("'" FACET_SOURCE_DIR "/tools/llvmpipe_table.sh' --facet '") + FACET_CLI + "' --peer '" +
                      FACET_PEER + "' --passes 2 --frames 2 --sizes '48x48 64x32' --divs 8 --modes 'flat phong'");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(contains(run.out, "| mode | size | divs | facet ms | llvmpipe ms | llvmpipe / facet |"));
  int rows = 0;
  std::istringstream lines(run.out);
  for (std::string line; std::getline(lines, line);) {
    double f = 0, l = 0, ratio = 0;
    char mode[16] = {}, size[16] = {};
    int divs = 0;
    if (std::sscanf(line.c_str(), "| %15s | %15s | %d | %lf | %lf | %lfx |", mode, size, &divs, &f, &l, &ratio) == 6) {
      ++rows;
      CHECK(divs == 8);
      CHECK(f > 0);
      CHECK(l > 0);
      CHECK(ratio == doctest::Approx(l / f).epsilon(0.06));  // printed to 2 and 1 decimals
    }
  }
  CHECK(rows == 4);
  CHECK(contains(run.err, "pass 2, 8/8 cell runs"));
  const ProgramRun missing =
      run_program(folder, "bash",
                  std::string("'" FACET_SOURCE_DIR "/tools/llvmpipe_table.sh' --facet '") + FACET_CLI +
                      "' --peer /nonexistent/peer");  // --facet: the default build/facet need not exist
  CHECK(missing.exit_code == 2);
  CHECK(contains(missing.err, "no program at '/nonexistent/peer'"));
}
