// The `facet` program, run as a user would (docs/design.md section 6): it writes the PNG it is
// asked for, prints what it documents, and fails cleanly (stderr, exit status, no file).
#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "support/tasking_flavor.hpp"
#if FACET_HAS_ONETBB
#include <tbb/info.h>
#else
#include "base/worker_pool.hpp"
#endif

#include "facet/io.hpp"
#include "facet/isa.hpp"
#include "support/build_flavor.hpp"
#include "support/run_program.hpp"

namespace fs = std::filesystem;

namespace {

// A fresh folder per test case, removed afterwards; the program runs inside it.
struct TempDir : facet::test::TempFolder {
  TempDir() : TempFolder("cli-test") {}
};
using facet::test::contains;
using facet::test::slurp;
using Run = facet::test::ProgramRun;

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

// Runs `facet <args>` in `dir`, after `setup` (shell commands such as a ulimit) when given.
Run run_facet(const TempDir& dir, const std::string& args, const std::string& setup = "") {
  return facet::test::run_program(dir, FACET_CLI, args, setup);
}

facet::io::Image read_image(const std::string& path) {
  facet::io::Image image;
  const facet::Status status = facet::io::read_png(path, image);
  INFO(status.message);
  REQUIRE(status.ok());
  return image;
}

std::set<int> alpha_values(const facet::io::Image& image) {
  std::set<int> values;
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) values.insert(image.rgba[i]);
  return values;
}

std::size_t covered(const facet::io::Image& image) {
  std::size_t n = 0;
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) n += image.rgba[i] != 0;
  return n;
}

// The keys `facet render --json` documents in its --help.
const char* const kRenderKeys[] = {
    "scene", "divs", "width", "height", "shading", "renderer", "isa", "quality", "threads", "tasking", "frames",
    "warmup_frames", "ids", "median_ms", "p99_ms", "min_ms", "frame_ms", "geometry_ms", "binning_ms",
    "tile_ms", "resolve_ms", "scene_triangles", "triangles_in", "triangles_culled",
    "triangles_clipped", "triangles_drawn", "curved_planar", "curved_misfit", "curved_patches", "instances_culled",
    "culled_back_face", "culled_zero_area", "culled_off_screen", "culled_between_centers", "culled_back_cluster",
    "culled_outside_cluster",
    "tiles_rasterized",
    "flushes", "fragments_shaded",
    "tiles_whole", "tiles_partial", "tiles_empty", "clears_skipped", "depth_in_cache", "tile_pairs_out", "tile_pairs_partial",
    "tile_pairs_whole", "blocks_accepted", "blocks_rejected", "triangles_depth_culled",
    "blocks_depth_culled", "triangles_dropped", "fragments_depth_rejected",
    "tiles_unchanged", "pixels_covered", "memory_bytes", "out"};

}  // namespace

TEST_CASE("render --renderer reference writes a PNG of the asked size, alpha = object id") {
  TempDir dir;
  const Run run = run_facet(dir, "render --renderer reference --size 64x48 --out ref.png");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(run.err.empty());
  CHECK(contains(run.out, "ms"));
  CHECK(contains(run.out, "ref.png"));
  const facet::io::Image image = read_image(dir / "ref.png");
  CHECK(image.width == 64);
  CHECK(image.height == 48);
  // `spheres` has four instances (three spheres and the floor): ids 1..4 -> alpha 255..252,
  // background 0. All of them show at this size.
  CHECK(alpha_values(image) == std::set<int>{0, 252, 253, 254, 255});
  CHECK_FALSE(fs::exists(dir.path / ("ref.png.tmp." + std::to_string(::getpid()))));
}

TEST_CASE("render --opaque writes alpha 255 everywhere, same colors") {
  TempDir dir;
  REQUIRE(run_facet(dir, "render --renderer reference --size 40x40 --out ids.png").exit_code == 0);
  REQUIRE(run_facet(dir, "render --renderer reference --size 40x40 --opaque --out opaque.png").exit_code == 0);
  const facet::io::Image ids = read_image(dir / "ids.png"), opaque = read_image(dir / "opaque.png");
  CHECK(alpha_values(opaque) == std::set<int>{255});
  REQUIRE(ids.rgba.size() == opaque.rgba.size());
  bool same_rgb = true;
  for (std::size_t i = 0; i < ids.rgba.size(); ++i)
    if (i % 4 != 3 && ids.rgba[i] != opaque.rgba[i]) same_rgb = false;
  CHECK(same_rgb);
}

TEST_CASE("render --frames --json prints one JSON object with the documented keys") {
  TempDir dir;
  const Run run = run_facet(dir, "render --renderer reference --scene shading --shading gouraud "
                             "--size 64x64 --divs 8 --frames 3 --json --out j.png");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(run.out);  // throws (fails) on a second object
  REQUIRE(j.is_object());
  const Run help = run_facet(dir, "render --help");
  for (const char* key : kRenderKeys) {
    INFO(key);
    CHECK(j.contains(key));
    CHECK(contains(help.out, key));
  }
  CHECK(j.size() == std::size(kRenderKeys));
  CHECK(j["scene"] == "shading");
  CHECK(j["divs"] == 8);
  CHECK(j["shading"] == "gouraud");
  CHECK(j["renderer"] == "reference");
  CHECK(j["width"] == 64);
  CHECK(j["height"] == 64);
  CHECK(j["frames"] == 3);
  CHECK(j["warmup_frames"] == 1);
  REQUIRE(j["frame_ms"].size() == 3);
  CHECK(j["min_ms"].get<double>() > 0);
  CHECK(j["min_ms"].get<double>() <= j["median_ms"].get<double>());
  // Nearest rank: of 3 frames, the 99th percentile is the slowest.
  const std::vector<double> frames = j["frame_ms"].get<std::vector<double>>();
  CHECK(j["p99_ms"].get<double>() == *std::max_element(frames.begin(), frames.end()));
  // Two cubes of 12 triangles and one sphere(8) of 2 * 8^2.
  CHECK(j["scene_triangles"] == 2 * 12 + 2 * 8 * 8);
  CHECK(j["triangles_drawn"].get<int>() > 0);
  CHECK(j["triangles_drawn"].get<int>() < j["scene_triangles"].get<int>());  // back faces culled
  const facet::io::Image image = read_image(dir / "j.png");
  CHECK(j["pixels_covered"].get<std::size_t>() == covered(image));
  CHECK(j["fragments_shaded"].get<std::size_t>() >= covered(image));
  CHECK(j["out"] == "j.png");
}

TEST_CASE("render --shading curved counts the triangles shaded as Phong, by rule") {
  TempDir dir;
  // spheres: the floor's normals agree (planar), the spheres' fit (no misfit).
  const Run curved = run_facet(dir, "render --scene spheres --shading curved --size 64x64 --divs 8 --frames 1 --json");
  INFO(curved.err);
  REQUIRE(curved.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(curved.out);
  CHECK(j["curved_misfit"] == 0);
  CHECK(j["curved_planar"].get<int>() > 0);
  CHECK(j["curved_planar"].get<int>() < j["triangles_drawn"].get<int>());
  const Run text = run_facet(dir, "render --scene spheres --shading curved --size 64x64 --divs 8 --frames 1");
  // The spheres' triangles are patches (back faces at the outlines too).
  CHECK(j["curved_patches"].get<int>() > 0);
  CHECK(j["curved_patches"].get<int>() + j["curved_planar"].get<int>() <= j["triangles_drawn"].get<int>());
  CHECK(contains(text.out, "curved: " + std::to_string(j["curved_patches"].get<int>()) + " sphere patches; " +
                               std::to_string(j["curved_planar"].get<int>()) + " of the drawn"));
  const Run phong = run_facet(dir, "render --scene spheres --shading phong --size 64x64 --divs 8 --frames 1 --json");
  REQUIRE(phong.exit_code == 0);
  const nlohmann::json p = nlohmann::json::parse(phong.out);
  CHECK(p["curved_planar"] == 0);
  CHECK(p["curved_misfit"] == 0);
  CHECK(p["curved_patches"] == 0);
  CHECK(!contains(run_facet(dir, "render --scene spheres --size 64x64 --divs 8 --frames 1").out, "curved:"));
}

TEST_CASE("render without --frames prints one line; --json still one object") {
  TempDir dir;
  const Run line = run_facet(dir, "render --renderer reference --size 32x32");
  REQUIRE(line.exit_code == 0);
  CHECK(std::count(line.out.begin(), line.out.end(), '\n') == 1);
  CHECK(contains(line.out, " ms"));
  const Run json = run_facet(dir, "render --renderer reference --size 32x32 --json");
  REQUIRE(json.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(json.out);
  CHECK(j["frames"] == 1);
  CHECK(j["warmup_frames"] == 0);
  CHECK(j["out"].is_null());
  CHECK(j["ids"] == false);
  CHECK(fs::directory_iterator(dir.path) != fs::directory_iterator());  // only cli.std*
  for (const auto& entry : fs::directory_iterator(dir.path))
    CHECK(entry.path().filename().string().rfind("cli.std", 0) == 0);
}

TEST_CASE("render --shading all writes one image per mode, and they differ") {
  TempDir dir;
  const Run run = run_facet(dir, "render --renderer reference --size 48x48 --shading all --out s.png --json");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(run.out);
  REQUIRE(j["runs"].size() == 3);
  CHECK(j["runs"][0]["shading"] == "flat");
  CHECK(j["runs"][2]["out"] == "s-phong.png");
  const facet::io::Image flat = read_image(dir / "s-flat.png"), gouraud = read_image(dir / "s-gouraud.png"),
                         phong = read_image(dir / "s-phong.png");
  CHECK(flat.rgba != phong.rgba);
  CHECK(gouraud.rgba != phong.rgba);
  CHECK_FALSE(fs::exists(dir.path / "s.png"));
}

TEST_CASE("bad arguments and bad scenes: exit 2, 'facet: ...' on stderr, no output file") {
  TempDir dir;
  write_text(dir.path / "malformed.json", "{ \"models\": [ { \"name\": ");
  struct Case {
    const char* args;
    const char* message;
  };
  const Case cases[] = {
      {"render --scene no-such-scene", "unknown scene 'no-such-scene'"},
      {"render --size 64", "bad size '64'"},
      {"render --size 0x64", "bad size '0x64'"},
      {"render --size 64x64x2", "bad size '64x64x2'"},
      {"render --size 9000x10", "bad size '9000x10'"},
      {"render --shading shiny", "shiny"},
      {"render --renderer slow", "slow"},
      {"render --divs 2", "--divs"},
      {"render --frames 0", "--frames"},
      {"render --bin-budget 0", "--bin-budget"},
      {"render --bin-budget 65537", "--bin-budget"},
      {"render --threads 257", "--threads"},
      {"render --tasking caller", "--tasking"},
      {"raytrace --threads 257", "--threads"},
      {"render --no-such-option", "--no-such-option"},
      {"render --scene malformed.json", "malformed.json:"},
      {"raytrace --scene malformed.json", "malformed.json:"},
      {"raytrace --size 12", "bad size '12'"},
      {"raytrace --samples 0", "--samples"},
  };
  for (const Case& c : cases) {
    const std::string args = std::string(c.args) + " --size 16x16 --out out.png";
    // --size given twice is itself an error in CLI11; keep the case's own --size alone.
    const std::string full = contains(c.args, "--size") ? std::string(c.args) + " --out out.png" : args;
    const Run run = run_facet(dir, full);
    INFO(full);
    INFO(run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.err.rfind("facet: ", 0) == 0);
    CHECK(contains(run.err, c.message));
    CHECK(run.out.empty());
    CHECK_FALSE(fs::exists(dir.path / "out.png"));
  }
}

TEST_CASE("a failed render leaves an existing output file untouched") {
  TempDir dir;
  write_text(dir.path / "keep.png", "not touched");
  write_text(dir.path / "malformed.json", "[1, 2");
  for (const char* args : {"render --scene malformed.json --out keep.png",
                           "render --scene no-such-scene --out keep.png",
                           "render --shading shiny --out keep.png",
                           "raytrace --scene malformed.json --out keep.png"}) {
    INFO(args);
    CHECK(run_facet(dir, args).exit_code == 2);
    CHECK(slurp(dir.path / "keep.png") == "not touched");
  }
}

TEST_CASE("--out must be a .png in an existing folder, checked before rendering") {
  TempDir dir;
  for (const char* out : {"picture.jpg", "no-such-folder/picture.png"}) {
    const Run run = run_facet(dir, std::string("render --renderer reference --size 16x16 --out ") + out);
    INFO(out);
    CHECK(run.exit_code == 2);
    CHECK(contains(run.err, out));
    CHECK_FALSE(fs::exists(dir.path / out));
  }
}

TEST_CASE("the default fast renderer: an image, or a clean error and no file") {
  TempDir dir;
  write_text(dir.path / "keep.png", "not touched");
  const Run run = run_facet(dir, "render --size 64x64 --threads 1 --out keep.png");
  INFO(run.err);
  if (run.exit_code == 0) {
    const facet::io::Image image = read_image(dir / "keep.png");
    CHECK(image.width == 64);
    CHECK(alpha_values(image) == std::set<int>{0, 252, 253, 254, 255});
  } else {
    CHECK(run.exit_code == 1);
    CHECK(run.err.rfind("facet: cannot create the fast renderer: ", 0) == 0);
    CHECK(slurp(dir.path / "keep.png") == "not touched");
  }
}

TEST_CASE("render --bin-budget: a small budget flushes, the image is the same") {
  TempDir dir;
  const Run big = run_facet(dir, "render --size 600x600 --divs 150 --threads 2 --frames 1 --json --out big.png");
  const Run small =
      run_facet(dir, "render --size 600x600 --divs 150 --threads 2 --frames 1 --bin-budget 1 --json --out small.png");
  INFO(big.err, small.err);
  REQUIRE(big.exit_code == 0);
  REQUIRE(small.exit_code == 0);
  CHECK(nlohmann::json::parse(big.out)["flushes"] == 0);
  CHECK(nlohmann::json::parse(small.out)["flushes"] > 0);
  CHECK(slurp(dir.path / "big.png") == slurp(dir.path / "small.png"));
}

TEST_CASE("compare: an image against itself is exact; different images are not") {
  TempDir dir;
  REQUIRE(run_facet(dir, "render --renderer reference --size 64x64 --shading flat --out flat.png").exit_code == 0);
  REQUIRE(run_facet(dir, "render --renderer reference --size 64x64 --shading phong --out phong.png").exit_code == 0);
  const std::size_t covered_pixels = covered(read_image(dir / "phong.png"));

  const Run same = run_facet(dir, "compare phong.png phong.png --json");
  INFO(same.err);
  REQUIRE(same.exit_code == 0);
  const nlohmann::json s = nlohmann::json::parse(same.out);
  CHECK(s["rmse"] == 0.0);
  CHECK(s["psnr_db"].is_null());
  CHECK(s["max_abs_error"] == 0);
  CHECK(s["coverage_mismatch"] == 0);
  CHECK(s["pixels_compared"] == covered_pixels);
  CHECK(s["covered_a"] == covered_pixels);

  const Run text = run_facet(dir, "compare phong.png phong.png");
  REQUIRE(text.exit_code == 0);
  CHECK(contains(text.out, "rmse 0.0000"));

  const Run differ = run_facet(dir, "compare phong.png flat.png --json");
  REQUIRE(differ.exit_code == 0);
  const nlohmann::json d = nlohmann::json::parse(differ.out);
  CHECK(d["rmse"].get<double>() > 1);
  CHECK(d["share_over_1"].get<double>() > 0);
  // --interior leaves boundary pixels out: fewer pixels compared.
  const Run interior = run_facet(dir, "compare phong.png flat.png --interior 2 --json");
  REQUIRE(interior.exit_code == 0);
  const nlohmann::json i = nlohmann::json::parse(interior.out);
  CHECK(i["pixels_compared"].get<int>() > 0);
  CHECK(i["pixels_compared"].get<int>() < d["pixels_compared"].get<int>());
}

TEST_CASE("compare: different sizes or a missing file are clear errors") {
  TempDir dir;
  REQUIRE(run_facet(dir, "render --renderer reference --size 32x32 --out a.png").exit_code == 0);
  REQUIRE(run_facet(dir, "render --renderer reference --size 32x16 --out b.png").exit_code == 0);
  const Run sizes = run_facet(dir, "compare a.png b.png");
  CHECK(sizes.exit_code == 2);
  CHECK(contains(sizes.err, "differ in size"));
  CHECK(contains(sizes.err, "32x16"));
  CHECK(sizes.out.empty());
  const Run missing = run_facet(dir, "compare a.png missing.png");
  CHECK(missing.exit_code != 0);
  CHECK(missing.err.rfind("facet: ", 0) == 0);
  CHECK(contains(missing.err, "missing.png"));
  CHECK(run_facet(dir, "compare a.png").exit_code == 2);
}

TEST_CASE("raytrace writes an image close to the Phong rasterization") {
  TempDir dir;
  const Run run = run_facet(dir, "raytrace --size 64x64 --samples 2 --out rt.png");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(contains(run.out, "ms"));
  const facet::io::Image image = read_image(dir / "rt.png");
  CHECK(image.width == 64);
  CHECK(image.height == 64);
  CHECK(alpha_values(image) == std::set<int>{0, 252, 253, 254, 255});
  REQUIRE(run_facet(dir, "render --renderer reference --size 64x64 --out phong.png").exit_code == 0);
  const nlohmann::json m = nlohmann::json::parse(run_facet(dir, "compare rt.png phong.png --interior 2 --json").out);
  INFO(m.dump());
  CHECK(m["pixels_compared"].get<int>() > 500);
  CHECK(m["rmse"].get<double>() < 8);  // sphere(15) Phong: ~3; flat shading: ~22
}

TEST_CASE("--help works for the program and each subcommand") {
  TempDir dir;
  struct Case {
    const char* args;
    std::vector<const char*> mentions;
  };
  const Case cases[] = {
      {"--help", {"render", "raytrace", "compare"}},
      {"render --help",
       {"Usage: facet render", "--scene", "--shading", "--size", "--divs", "--threads", "--renderer",
        "--out", "--frames", "--json", "--opaque"}},
      {"raytrace --help",
       {"Usage: facet raytrace", "--scene", "--size", "--samples", "--shadows", "--reflections",
        "--threads", "--out"}},
      {"compare --help", {"Usage: facet compare", "--interior", "--json", "rmse", "psnr"}},
  };
  for (const Case& c : cases) {
    const Run run = run_facet(dir, c.args);
    INFO(c.args);
    CHECK(run.exit_code == 0);
    for (const char* m : c.mentions) {
      INFO(m);
      CHECK(contains(run.out, m));
    }
  }
  const Run none = run_facet(dir, "");
  CHECK(none.exit_code == 2);
  CHECK(none.err.rfind("facet: ", 0) == 0);
}

TEST_CASE("render --isa forces the fast renderer's kernels; an unknown ISA is a usage error") {
  TempDir dir;
  const Run scalar = run_facet(dir, "render --isa scalar --size 32x32 --frames 1 --json");
  INFO(scalar.err);
  REQUIRE(scalar.exit_code == 0);
  CHECK(nlohmann::json::parse(scalar.out)["isa"] == "scalar");
  const Run bad = run_facet(dir, "render --isa mmx --size 32x32");
  CHECK(bad.exit_code == 2);
  CHECK(contains(bad.err, "facet: "));
  CHECK(contains(bad.err, "--isa"));
}

TEST_CASE("render --isa and --tasking take every value of the library; one the build lacks names those it has") {
  TempDir dir;
  const struct {
    facet::Isa isa;
    const char* name;
  } isas[] = {{facet::Isa::scalar, "scalar"}, {facet::Isa::sse4_2, "sse4.2"}, {facet::Isa::avx2, "avx2"},
              {facet::Isa::avx512, "avx512"}, {facet::Isa::neon, "neon"}};
  for (const auto& i : isas) {
    CAPTURE(i.name);
    const Run run = run_facet(dir, std::string("render --size 32x32 --frames 1 --json --isa ") + i.name);
    INFO(run.err);
    if (facet::isa_supported(i.isa)) {
      REQUIRE(run.exit_code == 0);
      CHECK(nlohmann::json::parse(run.out)["isa"] == i.name);
    } else if (!facet::isa_built(i.isa)) {
      CHECK(run.exit_code == 2);
      CHECK(contains(run.err, std::string("this build has no ") + i.name + " kernels (FACET_ISAS); it has auto, scalar"));
    } else {
      CHECK(run.exit_code == 1);  // built, but this CPU lacks it: create()'s unsupported
    }
  }
  for (const char* tasking : {"automatic", "onetbb", "std_threads", "none"}) {
    CAPTURE(tasking);
    const Run run = run_facet(dir, std::string("render --size 32x32 --threads 2 --json --tasking ") + tasking);
    INFO(run.err);
    const bool built = std::string(tasking) == "onetbb"        ? facet::test::kHasOneTbb
                       : std::string(tasking) == "std_threads" ? facet::test::kHasThreads
                                                               : true;
    if (built) {
      REQUIRE(run.exit_code == 0);
      const nlohmann::json j = nlohmann::json::parse(run.out);
      if (std::string(tasking) != "automatic") CHECK(j["tasking"] == tasking);
      if (std::string(tasking) == "none") CHECK(j["threads"] == 1);
    } else {
      CHECK(run.exit_code == 2);
      CHECK(contains(run.err, std::string("this build has no ") + tasking + " tasking (FACET_TASKING); it has automatic"));
    }
  }
}

TEST_CASE("render --region writes the band's image: the whole frame's pixels there") {
  TempDir dir;
  REQUIRE(run_facet(dir, "render --size 200x150 --out whole.png").exit_code == 0);
  const Run band = run_facet(dir, "render --size 200x150 --region 64,37,100,50 --out band.png");
  INFO(band.err);
  REQUIRE(band.exit_code == 0);
  const facet::io::Image whole = read_image(dir / "whole.png");
  const facet::io::Image part = read_image(dir / "band.png");
  REQUIRE(part.width == 100);
  REQUIRE(part.height == 50);
  bool same = true;
  for (int y = 0; y < 50; ++y)
    for (int x = 0; x < 100 * 4; ++x)
      same = same && part.rgba[std::size_t(y) * 400 + x] == whole.rgba[std::size_t(y + 37) * 800 + 64 * 4 + x];
  CHECK(same);
  for (const char* bad : {"--region 1,2,3", "--region 0,0,0,10", "--region 32,0,10,10", "--region 0,140,10,20"}) {
    CAPTURE(bad);
    const Run run = run_facet(dir, std::string("render --size 200x150 --out bad.png ") + bad);
    CHECK(run.exit_code == 2);
    CHECK(contains(run.err, "facet: "));
    CHECK_FALSE(fs::exists(dir.path / "bad.png"));
  }
  CHECK(run_facet(dir, "render --renderer reference --region 0,0,10,10").exit_code == 2);
}

TEST_CASE("render --no-skip turns skips off with the same image; a bad name is a usage error") {
  TempDir dir;
  REQUIRE(run_facet(dir, "render --size 160x120 --out on.png").exit_code == 0);
  REQUIRE(run_facet(dir, "render --size 160x120 --no-skip all --out off.png").exit_code == 0);
  REQUIRE(run_facet(dir, "render --size 160x120 --no-skip tile_depth --no-skip covered_clear --out two.png")
              .exit_code == 0);
  CHECK(read_image(dir / "on.png").rgba == read_image(dir / "off.png").rgba);
  CHECK(read_image(dir / "on.png").rgba == read_image(dir / "two.png").rgba);
  // The switch reaches the renderer: no tile is left uncleared with covered_clear off.
  const Run on = run_facet(dir, "render --size 160x120 --frames 1 --json");
  const Run off = run_facet(dir, "render --size 160x120 --frames 1 --json --no-skip covered_clear");
  REQUIRE(on.exit_code == 0);
  REQUIRE(off.exit_code == 0);
  CHECK(nlohmann::json::parse(on.out)["clears_skipped"].get<int>() > 0);
  CHECK(nlohmann::json::parse(off.out)["clears_skipped"].get<int>() == 0);
  for (const char* bad : {"--no-skip depth", "--renderer reference --no-skip tile_depth"}) {
    const Run run = run_facet(dir, std::string("render --size 32x32 --out bad.png ") + bad);
    INFO(bad, "\n", run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.err.rfind("facet: ", 0) == 0);
    CHECK(contains(run.err, "skip"));
    CHECK(!std::filesystem::exists(dir / "bad.png"));
  }
}

TEST_CASE("render --quality picks the fast renderer's shading quality; a bad one is a usage error") {
  TempDir dir;
  auto quality_of = [&](const std::string& args) {
    const Run run = run_facet(dir, "render --size 48x48 --frames 1 --json " + args);
    INFO(args, "\n", run.err);
    REQUIRE(run.exit_code == 0);
    return nlohmann::json::parse(run.out)["quality"];
  };
  CHECK(quality_of("") == "standard");
  CHECK(quality_of("--quality exact") == "exact");
  CHECK(quality_of("--quality fastest") == "fastest");
  CHECK(quality_of("--quality coarse") == "coarse");
  CHECK(quality_of("--quality fast/estimate") == "fast/estimate");  // fastest's pair, with the divide for z
  CHECK(quality_of("--quality polynomial/estimate") == "polynomial/estimate");
  CHECK(quality_of("--renderer reference").is_null());
  // The levels give different images (the setting reaches the kernels).
  REQUIRE(run_facet(dir, "render --size 96x96 --out standard.png").exit_code == 0);
  REQUIRE(run_facet(dir, "render --size 96x96 --quality fastest --out fastest.png").exit_code == 0);
  CHECK(read_image(dir / "standard.png").rgba != read_image(dir / "fastest.png").rgba);
  for (const char* bad : {"--quality best", "--quality fast/", "--renderer reference --quality fast"}) {
    const Run run = run_facet(dir, std::string("render --size 32x32 --out bad.png ") + bad);
    INFO(bad, "\n", run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.err.rfind("facet: ", 0) == 0);
    CHECK(contains(run.err, "quality"));
    CHECK(!std::filesystem::exists(dir / "bad.png"));
  }
}

TEST_CASE("--scene that is not a regular file or is empty says so") {
  TempDir dir;
  write_text(dir.path / "empty.json", "");
  fs::create_directories(dir.path / "folder");
  struct Case {
    const char* args;
    const char* message;
  };
  const Case cases[] = {
      {"render --scene /dev/null", "facet: unknown scene '/dev/null': not a built-in scene (spheres, shading, "
                                   "close-light, raytracer) and a character device, not a regular file"},
      {"render --scene folder", "and a directory, not a file"},
      {"render --scene missing.json", "and no such file"},
      {"render --scene empty.json", "facet: empty.json:1:1: the file is empty (a scene file is a JSON object"},
      {"raytrace --scene empty.json", "facet: empty.json:1:1: the file is empty"},
  };
  for (const Case& c : cases) {
    const Run run = run_facet(dir, c.args);
    INFO(c.args, ": ", run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.err.rfind("facet: ", 0) == 0);
    CHECK(contains(run.err, c.message));
  }
}

TEST_CASE("the README and docs/design.md give the PNG alpha the files hold") {
  // tools/facet/image_files.cpp writes 255 - (id - 1) % 255 (id = instance index + 1);
  // the first test case above checks the pixels.
  for (const char* doc : {"/README.md", "/docs/design.md"}) {
    INFO(doc);
    CHECK(contains(slurp(std::string(FACET_SOURCE_DIR) + doc), "255 - ((id - 1) mod 255)"));
  }
}

TEST_CASE("render --threads reports the threads that really run, at most the cores") {
  TempDir dir;
#if FACET_HAS_ONETBB
  const int cores = tbb::info::default_concurrency();
#else
  const int cores = facet::test::threads_run(facet::pipeline::available_cores());
#endif
  for (int asked : {1, 64, 256}) {
    const Run run = run_facet(dir, "render --size 32x32 --threads " + std::to_string(asked) + " --json");
    INFO(asked, ": ", run.err);
    REQUIRE(run.exit_code == 0);
    CHECK(nlohmann::json::parse(run.out)["threads"] == std::min(asked, cores));
    CHECK_FALSE(contains(run.err, "TBB Warning"));
  }
}

TEST_CASE("render --tasking: std_threads runs the threads asked, with oneTBB's pixels") {
  if (!facet::test::kHasOneTbb) return;  // FACET_TASKING without oneTBB: nothing to compare
  TempDir dir;
  const Run tbb = run_facet(dir, "render --size 96x64 --threads 2 --tasking onetbb --json --out t.png");
  const Run std_threads = run_facet(dir, "render --size 96x64 --threads 3 --tasking std_threads --json --out s.png");
  INFO(tbb.err, std_threads.err);
  REQUIRE(tbb.exit_code == 0);
  REQUIRE(std_threads.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(std_threads.out);
  CHECK(j["tasking"] == "std_threads");
  CHECK(j["threads"] == 3);  // as asked: a std::thread pool is not bound to oneTBB's limit
  CHECK(nlohmann::json::parse(tbb.out)["tasking"] == "onetbb");
  CHECK(slurp(dir / "t.png") == slurp(dir / "s.png"));
}

// Sanitizers reserve terabytes of address space up front and abort on a failed
// allocation, so a memory limit only tells something in a plain build.
TEST_CASE("out of memory under a memory limit: 'facet: ...' and exit 1, never an abort") {
  if (facet::test::kSanitized) {
    MESSAGE("skipped in a sanitizer build (address space limits do not apply)");
    return;
  }
  TempDir dir;
  const std::string limit = "ulimit -v 1500000";  // KiB: 1.5 GB of address space
  const Run fits = run_facet(dir, "render --size 64x64 --out fits.png", limit);
  INFO(fits.err);
  REQUIRE_MESSAGE(fits.exit_code == 0, "a small render must fit the limit, or the limit proves nothing");
  struct Case {
    const char* args;
    const char* message;
  };
  const Case cases[] = {
      {"render --bin-budget 65536", "facet: cannot create the fast renderer: out of memory allocating the renderer"},
      {"render --bin-budget 4096 --renderer fast", "out of memory allocating the renderer"},
      {"render --divs 4096", "facet: out of memory building scene 'spheres' at divs 4096"},
      {"raytrace --divs 4096", "facet: out of memory building scene 'spheres' at divs 4096"},
  };
  for (const Case& c : cases) {
    const Run run = run_facet(dir, std::string(c.args) + " --out out.png", limit);
    INFO(c.args, ": ", run.err);
    CHECK(run.exit_code == 1);
    CHECK(run.err.rfind("facet: ", 0) == 0);
    CHECK(contains(run.err, c.message));
    CHECK_FALSE(fs::exists(dir.path / "out.png"));
  }
}
