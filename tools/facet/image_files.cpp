#include "image_files.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

namespace facet::cli {

Framebuffer::Framebuffer(int width, int height) {
  const std::size_t pixels = std::size_t(width) * std::size_t(height);
  image.width = width;
  image.height = height;
  image.rgba.assign(4 * pixels, 0);
  ids.assign(pixels, 0);
}

ColorView Framebuffer::color() {
  return {image.rgba.data(), image.width, image.height, 4 * std::ptrdiff_t(image.width)};
}

IdView Framebuffer::id_view() { return {ids.data(), image.width, image.height, image.width}; }

std::uint64_t Framebuffer::covered_pixels() const {
  std::uint64_t covered = 0;
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) covered += image.rgba[i] != 0;
  return covered;
}

Status check_output_path(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".png")
    return Status::error(StatusCode::invalid_argument,
                         "output file '" + path + "' must end in .png");
  std::error_code ec;
  if (fs::is_directory(p, ec))
    return Status::error(StatusCode::invalid_argument, "output file '" + path + "' is a folder");
  const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (!fs::is_directory(folder, ec))
    return Status::error(StatusCode::invalid_argument, "cannot write '" + path + "': no folder '" +
                                                   folder.string() + "'");
  return Status::success();
}

Status write_framebuffer(const std::string& path, Framebuffer& fb, bool opaque) {
  std::uint8_t* alpha = fb.image.rgba.data() + 3;
  for (std::uint32_t id : fb.ids) {
    *alpha = opaque ? 255 : id == 0 ? 0 : std::uint8_t(255 - (id - 1) % 255);
    alpha += 4;
  }
  return io::write_png(path, fb.image);
}

Status read_image_with_ids(const std::string& path, ImageWithIds& out) {
  if (Status s = io::read_png(path, out.image); !s.ok()) return s;
  const std::size_t pixels = std::size_t(out.image.width) * std::size_t(out.image.height);
  out.ids.resize(pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    const std::uint8_t a = out.image.rgba[4 * i + 3];
    out.ids[i] = a == 0 ? 0 : 256u - a;
  }
  return Status::success();
}

}  // namespace facet::cli
