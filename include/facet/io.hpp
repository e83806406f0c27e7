// facet_io: scene files, OBJ models and PNG images (CMake target facet::io). Not part of the
// core library; it links facet_reference for the sphere generator that scene files name.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "facet/scene.hpp"

namespace facet::io {

// The largest file facet_io reads (scenes, OBJ, PNG): 256 MiB, an OBJ of about 4 million
// triangles. Larger files, and anything but a regular file (a directory, a device such
// as /dev/zero, a pipe), are an io_error that says so.
constexpr std::size_t kMaxInputFileBytes = std::size_t(256) << 20;

// Loads a JSON scene (format: docs/scene-format.md). Relative OBJ paths resolve against
// the scene file's folder. `divs_override` > 0 replaces every sphere primitive's divs.
// A parse or validation error names the file, line and column and what was expected:
//   "scenes/bad.json:12:7: expected a number for 'intensity'"
// (status parse_error, invalid_scene or io_error; out_of_memory). An empty file is a
// parse_error that says so. Names and strings from the file are cut in messages after 64
// bytes. `out` is untouched on error.
Status load_scene_file(const std::string& path, Scene& out, int divs_override = 0);

enum class ObjNormals { from_file, flat, smooth };

// Loads an OBJ file as one model. OBJ is right-handed with the viewer on +z; facet's
// camera space is left-handed, so z is negated and each face's winding reversed, which
// keeps faces that point at an OBJ viewer pointing at a facet camera. Faces with more
// than 3 corners are triangulated as fans. Normals: from the file (faces without them
// get flat normals), or computed flat or smooth (area-weighted per position; smoothing
// groups are ignored). Every triangle gets `color`; materials are ignored. The model is
// named after the file's stem. Errors: io_error "cannot read '<path>': <reason>" (also a
// NUL in the path, not a regular file, more than kMaxInputFileBytes), parse_error
// "<path>:<line>: ..." (e.g. an index out of range), out_of_memory. `out` untouched on error.
Status load_obj(const std::string& path, ObjNormals normals, Color8 color, Model& out);

// RGBA8 image in memory, rows top to bottom, tightly packed.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
};

// Writes `image` as PNG: to `path`.tmp.<pid> first, then renamed over `path`, so the file
// is written completely or not at all. Errors: invalid_argument when rgba.size() is not
// width * height * 4; io_error "cannot write '<path>': <reason>" (no file is left behind
// and an existing `path` keeps its contents).
Status write_png(const std::string& path, const Image& image);
// Reads a PNG file (any bit depth or color type) as RGBA8. io_error when the file cannot
// be read or is not a valid PNG. `out` untouched on error.
Status read_png(const std::string& path, Image& out);

}  // namespace facet::io
