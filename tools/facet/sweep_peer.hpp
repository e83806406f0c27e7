// `facet sweep --peer llvmpipe`: runs the peer program (bench/llvmpipe_peer, a separate
// executable built when OSMesa is present) for one point and reads back its timing and image.
#pragma once

#include <string>

#include "image_files.hpp"
#include "sweep_point.hpp"

namespace facet::cli {

// The peer next to the running `facet` binary (both are built into the same folder).
std::string default_peer_path();

// Checks that `path` is an executable file. Errors: invalid_argument naming the path and
// how to get the peer (configure with OSMesa, or --peer-path).
Status check_peer(const std::string& path);

struct PeerRequest {
  std::string path;   // the peer executable
  std::string scene;  // built-in name or scene file, as given to the sweep
  int divs = 15;
  std::string rings = "y";
  int floor_divs = 1;
  Shading shading = Shading::phong;
  int width = 0, height = 0;
  int threads = 1;  // LP_NUM_THREADS
  int frames = 5;   // timed frames after one warm-up
  std::string png;  // where the peer writes its image (removed by the caller)
};

// Runs the peer and fills point.frame_ms, median_ms, min_ms and gl_renderer, and `image`
// with its picture and object ids. Errors: io_error with the peer's exit status and stderr
// when it fails or prints something other than its JSON.
Status run_peer(const PeerRequest& request, SweepPoint& point, std::string& gl_renderer, ImageWithIds& image);

}  // namespace facet::cli
