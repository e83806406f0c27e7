// Framebuffers the CLI owns, and their PNG files. The PNG's alpha channel carries the
// object id, so that `facet compare --interior` finds object boundaries from files:
//   alpha = 0 for background, else 255 - ((id - 1) % 255)
// (id = instance index + 1, so a single-object image is opaque 255). Reading maps each
// alpha value back to a distinct id: 0 -> background, a -> 256 - a. Instances 255 apart
// share an alpha value, which only matters if they touch on screen.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "facet/framebuffer.hpp"
#include "facet/io.hpp"

namespace facet::cli {

struct Framebuffer {
  io::Image image;                 // RGBA8, tightly packed: what write_png takes
  std::vector<std::uint32_t> ids;  // instance index + 1 per pixel, 0 = background

  Framebuffer(int width, int height);
  ColorView color();
  IdView id_view();
  std::uint64_t covered_pixels() const;  // pixels whose alpha is not 0
};

// Checks that `path` names a .png file in an existing folder, before any rendering, so a
// mistyped --out fails in milliseconds rather than after the render. Errors:
// invalid_argument (not .png, a folder, or its folder does not exist).
Status check_output_path(const std::string& path);

// Writes `fb` to `path` (atomically, via io::write_png), alpha from the ids as above;
// with `opaque`, alpha 255 everywhere (pictures for people). Overwrites fb's alpha.
Status write_framebuffer(const std::string& path, Framebuffer& fb, bool opaque);

// Reads a PNG and the object ids its alpha encodes.
struct ImageWithIds {
  io::Image image;
  std::vector<std::uint32_t> ids;
};
Status read_image_with_ids(const std::string& path, ImageWithIds& out);

}  // namespace facet::cli
