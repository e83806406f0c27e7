#include "sweep_peer.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sweep_report.hpp"

namespace facet::cli {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string default_peer_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "facet_llvmpipe_peer";
  return (self.parent_path() / "facet_llvmpipe_peer").string();
}

Status check_peer(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec) && ::access(path.c_str(), X_OK) == 0) return Status::success();
  return Status::error(StatusCode::invalid_argument,
                       "--peer llvmpipe: no peer program at '" + path +
                           "' (it is built as facet_llvmpipe_peer when CMake finds OSMesa, Debian package "
                           "libosmesa6-dev; or give its path with --peer-path)");
}

Status run_peer(const PeerRequest& r, SweepPoint& point, std::string& gl_renderer, ImageWithIds& image) {
  const std::string errors = r.png + ".stderr";
  const std::string command =
      shell_quoted(r.path) + " --scene " + shell_quoted(r.scene) + " --divs " + std::to_string(r.divs) + " --rings " +
      r.rings + " --floor-divs " + std::to_string(r.floor_divs) + " --shading " + to_string(r.shading) + " --size " +
      std::to_string(r.width) + "x" + std::to_string(r.height) + " --threads " + std::to_string(r.threads) +
      " --frames " + std::to_string(r.frames) + " --out " + shell_quoted(r.png) + " --json 2> " + shell_quoted(errors);
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return Status::error(StatusCode::io_error, "cannot run the peer '" + r.path + "'");
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  const int status = ::pclose(pipe);
  const std::string stderr_text = slurp(errors);
  std::error_code ec;
  std::filesystem::remove(errors, ec);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const std::string what = "the peer (" + r.path + ", " + to_string(r.shading) + " divs " + std::to_string(r.divs) +
                           " " + std::to_string(r.width) + "x" + std::to_string(r.height) + ")";
  if (code != 0)
    return Status::error(StatusCode::io_error,
                         what + " failed with exit status " + std::to_string(code) + ": " + stderr_text);
  const nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
  if (j.is_discarded() || !j.contains("frame_ms") || !j["frame_ms"].is_array() || j["frame_ms"].empty())
    return Status::error(StatusCode::io_error, what + " printed no JSON with frame_ms: '" + out.substr(0, 200) + "'");
  point.frame_ms = j["frame_ms"].get<std::vector<double>>();
  point.median_ms = j.value("median_ms", 0.0);
  point.min_ms = j.value("min_ms", 0.0);
  point.triangles = j.value("scene_triangles", std::uint64_t(0));
  gl_renderer = j.value("gl_renderer", std::string());
  return read_image_with_ids(r.png, image);
}

}  // namespace facet::cli
