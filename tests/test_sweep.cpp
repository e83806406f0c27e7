// `facet sweep` (docs/performance.md, "Run time against error"), run as a user would on a
// tiny sweep: the files it promises are written completely, with the documented columns,
// sane figures, and Phong's error falling as divs rises; bad options fail before any work.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/run_program.hpp"

using namespace facet::test;
namespace fs = std::filesystem;

namespace {

using Row = std::map<std::string, std::string>;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

// Every row must have the header's number of fields.
std::vector<Row> read_csv(const std::string& text, std::vector<std::string>& header) {
  std::stringstream in(text);
  std::string line;
  REQUIRE(std::getline(in, line));
  header = split(line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = split(line);
    REQUIRE(fields.size() == header.size());
    Row row;
    for (std::size_t i = 0; i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(row);
  }
  return rows;
}

double number(const Row& row, const std::string& column) {
  INFO(column);
  REQUIRE(row.count(column));
  REQUIRE(!row.at(column).empty());
  return std::stod(row.at(column));
}

const std::string kTinySweep = "sweep --shading phong --divs 8,30 --sizes 64x64 --threads 2 --min-ms 5 --out s";

}  // namespace

TEST_CASE("a tiny sweep writes CSV, JSON and the plot script; Phong's error falls with divs") {
  TempFolder folder("sweep");
  const ProgramRun run = run_program(folder, FACET_CLI, kTinySweep);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(contains(run.err, "[1/2] facet phong divs 8 64x64"));  // progress
  CHECK(contains(run.err, "[2/2] facet phong divs 30 64x64"));
  CHECK(contains(run.out, "Summary"));
  CHECK(contains(run.out, "facet 64x64 phong"));

  std::vector<std::string> header;
  const std::vector<Row> rows = read_csv(slurp(folder.path / "s.csv"), header);
  REQUIRE(rows.size() == 2);
  // 13 point columns, then 8 figures x (all + 4 objects of `spheres`) x 3 references.
  CHECK(header.size() == 13 + 8 * 5 * 3);
  for (const char* column : {"renderer",
                             "scene",
                             "shading",
                             "divs",
                             "rings",
                             "floor_divs",
                             "quality",
                             "width",
                             "height",
                             "triangles",
                             "frames",
                             "median_ms",
                             "min_ms",
                             "rt_all_rmse",
                             "rt_all_psnr_db",
                             "rt_all_p99_abs",
                             "rt_all_max_abs",
                             "rt_all_share_over_1",
                             "rt_all_share_over_8",
                             "rt_all_coverage_mismatch",
                             "rt_all_pixels_compared",
                             "rt_id1_rmse",
                             "rt_id4_rmse",
                             "ref_all_rmse",
                             "ref_id3_pixels_compared"})
    CHECK(std::find(header.begin(), header.end(), column) != header.end());
  for (const Row& row : rows) {
    CHECK(row.at("renderer") == "facet");
    CHECK(row.at("shading") == "phong");
    CHECK(number(row, "width") == 64);
    CHECK(number(row, "frames") >= 5);
    CHECK(number(row, "median_ms") > 0);
    CHECK(number(row, "min_ms") <= number(row, "median_ms"));
    CHECK(number(row, "rt_all_pixels_compared") > 500);
    CHECK(number(row, "rt_all_p99_abs") <= number(row, "rt_all_max_abs"));
    for (const char* share : {"rt_all_share_over_1", "rt_all_share_over_8", "ref_all_share_over_1"}) {
      CHECK(number(row, share) >= 0);
      CHECK(number(row, share) <= 1);
    }
    // The fast path against its reference: within a level (docs/design.md section 5).
    CHECK(number(row, "ref_all_rmse") < 1);
  }
  CHECK(number(rows[0], "divs") == 8);
  CHECK(number(rows[1], "divs") == 30);
  CHECK(number(rows[1], "triangles") > number(rows[0], "triangles"));
  CHECK(number(rows[1], "rt_all_rmse") < 0.5 * number(rows[0], "rt_all_rmse"));
  CHECK(number(rows[1], "rt_id1_rmse") < number(rows[0], "rt_id1_rmse"));

  const nlohmann::json j = nlohmann::json::parse(slurp(folder.path / "s.json"));
  for (const char* key : {"cpu_model", "cores", "threads", "isa", "compiler", "gl_renderer"})
    CHECK(j["machine"].contains(key));
  CHECK(j["machine"]["threads"] == 2);
  REQUIRE(j["points"].size() == 2);
  CHECK(j["points"][1]["vs_raytrace"]["all"]["rmse"].get<double>() ==
        doctest::Approx(number(rows[1], "rt_all_rmse")).epsilon(1e-5));
  CHECK(j["points"][0]["vs_reference"]["objects"].size() == 4);
  CHECK(j["points"][0]["frame_ms"].size() == j["points"][0]["frames"].get<std::size_t>());
  REQUIRE(j["summary"].size() == 1);
  CHECK(j["summary"][0]["shading"] == "phong");

  CHECK(contains(slurp(folder.path / "s.gp"), "set output"));
  if (contains(run.err, "no plot")) {
    MESSAGE("gnuplot missing: the sweep said so (" << run.err << ")");
    CHECK(!fs::exists(folder.path / "s.png"));
  } else {
    CHECK(slurp(folder.path / "s.png").substr(1, 3) == "PNG");
  }
  for (const auto& entry : fs::directory_iterator(folder.path))  // no temporary files left
    CHECK(!contains(entry.path().filename().string(), ".tmp."));
}

TEST_CASE("without the plotter the sweep says so and still writes CSV and JSON") {
  TempFolder folder("sweep");
  const ProgramRun run = run_program(
      folder, FACET_CLI,
      "sweep --shading flat --divs 4 --sizes 32x32 --min-ms 1 --quiet --plotter /nonexistent/gnuplot --out s");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(contains(run.err, "no plot: '/nonexistent/gnuplot' not found"));
  CHECK(!contains(run.err, "[1/1]"));  // --quiet
  CHECK(fs::exists(folder.path / "s.csv"));
  CHECK(fs::exists(folder.path / "s.json"));
  CHECK(!fs::exists(folder.path / "s.png"));
}

TEST_CASE("bad sweep options fail before any work, with a message and no file") {
  TempFolder folder("sweep");
  struct Case {
    const char* args;
    const char* message;
  };
  const Case cases[] = {
      {"sweep --sizes 0x5 --out s", "bad size '0x5'"},
      {"sweep --shading toon --out s", "toon"},
      {"sweep --divs 2 --out s", "--divs"},
      {"sweep --out no-such-folder/s", "no-such-folder/s"},
      {"sweep --scene no-such-scene --out s", "unknown scene 'no-such-scene'"},
      {"sweep --peer llvmpipe --peer-path /nonexistent/peer --out s", "no peer program at '/nonexistent/peer'"},
      {"sweep --quality best --out s", "unknown quality 'best'"},
      {"sweep --quality fast,fast/newton --out s", "'fast/newton' is listed twice"},
  };
  for (const Case& c : cases) {
    const ProgramRun run = run_program(folder, FACET_CLI, c.args);
    INFO(c.args << "\n" << run.err);
    CHECK(run.exit_code == 2);
    CHECK(contains(run.err, c.message));
    CHECK(!fs::exists(folder.path / "s.csv"));
    CHECK(!fs::exists(folder.path / "s.json"));
  }
}

TEST_CASE("tessellation axes: each sphere mesh and floor grid is its own series; a finer floor helps Gouraud") {
  TempFolder folder("sweep");
  const ProgramRun run = run_program(
      folder, FACET_CLI,
      "sweep --shading gouraud --divs 30 --rings y,angle --floor-divs 1,16 --sizes 64x64 --min-ms 1 --quiet --out s");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  std::vector<std::string> header;
  const std::vector<Row> rows = read_csv(slurp(folder.path / "s.csv"), header);
  REQUIRE(rows.size() == 4);
  CHECK(rows[0].at("rings") == "y");
  CHECK(number(rows[0], "floor_divs") == 1);
  CHECK(number(rows[1], "floor_divs") == 16);
  CHECK(rows[2].at("rings") == "angle");
  CHECK(number(rows[1], "triangles") == number(rows[0], "triangles") + 2 * 16 * 16 - 2);
  // The floor (id 4) lit at 16 x 16 corners instead of 4 is closer to the ray tracer.
  CHECK(number(rows[1], "rt_id4_rmse") < number(rows[0], "rt_id4_rmse"));
  // The spheres' own error changes with the rings, the floor's does not.
  CHECK(number(rows[2], "rt_id1_rmse") != number(rows[0], "rt_id1_rmse"));
  CHECK(number(rows[2], "rt_id4_rmse") == number(rows[0], "rt_id4_rmse"));
  CHECK(contains(run.out, "gouraud rings-angle floor-16"));
  const nlohmann::json j = nlohmann::json::parse(slurp(folder.path / "s.json"));
  CHECK(j["summary"].size() == 4);
  CHECK(contains(slurp(folder.path / "s.gp"), "facet gouraud rings-angle floor-16"));

  const ProgramRun file = run_program(
      folder, FACET_CLI, "sweep --scene '" FACET_SOURCE_DIR "/scenes/spheres.json' --floor-divs 4 --out s2");
  CHECK(file.exit_code == 2);
  CHECK(contains(file.err, "apply to built-in scenes only"));
}

TEST_CASE("the icosphere is a series of its own, at about the rings' triangle count; its Phong error falls") {
  TempFolder folder("sweep");
  const ProgramRun run = run_program(
      folder, FACET_CLI, "sweep --shading phong --divs 15,30 --rings y,icosphere --sizes 64x64 --min-ms 1 --out s");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  std::vector<std::string> header;
  const std::vector<Row> rows = read_csv(slurp(folder.path / "s.csv"), header);
  REQUIRE(rows.size() == 4);
  // Rows: rings y divs 15, 30, then the icosphere at divs 15 (frequency 5), 30 (frequency 9).
  CHECK(rows[2].at("rings") == "icosphere");
  CHECK(rows[3].at("rings") == "icosphere");
  CHECK(number(rows[2], "triangles") == 3 * 20 * 5 * 5 + 2);
  CHECK(number(rows[3], "triangles") == 3 * 20 * 9 * 9 + 2);
  for (int k = 0; k < 2; ++k) {  // within 15% of the rings' count at the same divs
    const double ratio = number(rows[std::size_t(k + 2)], "triangles") / number(rows[std::size_t(k)], "triangles");
    CHECK(ratio > 0.85);
    CHECK(ratio < 1.15);
  }
  CHECK(number(rows[3], "rt_all_rmse") < number(rows[2], "rt_all_rmse"));
  CHECK(contains(run.out, "phong icosphere"));
  CHECK(contains(slurp(folder.path / "s.gp"), "facet phong icosphere"));
  const nlohmann::json j = nlohmann::json::parse(slurp(folder.path / "s.json"));
  CHECK(j["points"][2]["rings"] == "icosphere");
  CHECK(j["summary"].size() == 2);
}

TEST_CASE("quality axis: one series per mode and quality, standard first, each measured against standard") {
  TempFolder folder("sweep");
  const ProgramRun run = run_program(
      folder, FACET_CLI,
      "sweep --shading gouraud,phong --divs 15 --sizes 96x96 --quality fastest,standard --min-ms 1 --out s");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(contains(run.err, "[2/4] facet gouraud divs 15 96x96 quality fastest"));
  std::vector<std::string> header;
  const std::vector<Row> rows = read_csv(slurp(folder.path / "s.csv"), header);
  REQUIRE(rows.size() == 4);
  for (int mode = 0; mode < 2; ++mode) {
    const Row& standard = rows[std::size_t(2 * mode)];
    const Row& fastest = rows[std::size_t(2 * mode + 1)];
    CHECK(standard.at("quality") == "standard");
    CHECK(fastest.at("quality") == "fastest");
    CHECK(number(standard, "std_all_rmse") == 0);
    CHECK(number(fastest, "std_all_pixels_compared") > 1000);
    CHECK(number(fastest, "std_all_rmse") < 1);  // the level's promise, on a small frame
    CHECK(number(fastest, "ref_all_rmse") < 1);
  }
  CHECK(number(rows[3], "std_all_rmse") > 0);  // Phong's highlights do move
  CHECK(contains(run.out, "facet 96x96 phong quality-fastest"));
  const nlohmann::json j = nlohmann::json::parse(slurp(folder.path / "s.json"));
  CHECK(j["summary"].size() == 4);
  CHECK(j["points"][1]["quality"] == "fastest");
  CHECK(j["points"][1]["vs_standard"]["all"]["rmse"].get<double>() ==
        doctest::Approx(number(rows[1], "std_all_rmse")).epsilon(1e-5));
  CHECK(j["settings"]["quality"] == nlohmann::json::array({"standard", "fastest"}));
  CHECK(contains(slurp(folder.path / "s.gp"), "facet phong quality-fastest"));

  // Without standard in the list there is nothing to measure against.
  const ProgramRun alone = run_program(
      folder, FACET_CLI, "sweep --shading phong --divs 15 --sizes 48x48 --quality fast --min-ms 1 --quiet --out t");
  REQUIRE(alone.exit_code == 0);
  const std::vector<Row> fast_rows = read_csv(slurp(folder.path / "t.csv"), header);
  REQUIRE(fast_rows.size() == 1);
  CHECK(fast_rows[0].at("quality") == "fast");
  CHECK(fast_rows[0].at("std_all_rmse").empty());
}
