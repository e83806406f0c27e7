// write_png / read_png through stb, with facet_io's own file handling: the PNG is encoded
// in memory, written to "<path>.tmp.<pid>" and renamed over `path` (rename is atomic
// within a file system), so readers see the old file or the complete new one.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include "facet/io.hpp"
#include "io/file_bytes.hpp"

namespace facet::io {
namespace {

void append_to_vector(void* context, void* data, int size) {
  auto* bytes = static_cast<std::vector<unsigned char>*>(context);
  const auto* p = static_cast<const unsigned char*>(data);
  bytes->insert(bytes->end(), p, p + size);
}

Status write_error(const std::string& path, const std::string& reason) {
  return Status::error(StatusCode::io_error, "cannot write '" + path + "': " + reason);
}

// Writes all of `bytes` to a new file `file_path`; on failure, the reason (strerror) in
// `reason`, and `created` says whether the file was created (and must be removed).
bool write_whole_file(const std::string& file_path, const std::vector<unsigned char>& bytes,
                      bool& created, std::string& reason) {
  std::FILE* f = std::fopen(file_path.c_str(), "wb");
  if (!f) {
    reason = std::strerror(errno);
    return false;
  }
  created = true;
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;  // a full disk may only show up here
  if (!written || !closed) {
    reason = std::strerror(!written ? write_errno : errno);
    return false;
  }
  return true;
}

}  // namespace

Status write_png(const std::string& path, const Image& image) {
  if (path.find('\0') != std::string::npos)  // the OS would write to the path cut at it
    return write_error(path_for_message(path), "the path holds a NUL character");
  if (image.width <= 0 || image.height <= 0 ||
      image.width > std::numeric_limits<int>::max() / 4 / image.height ||
      image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
    return Status::error(StatusCode::invalid_argument,
                         "write_png: image is " + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + " with " + std::to_string(image.rgba.size()) +
                             " bytes; expected positive sizes and width*height*4 bytes");
  std::vector<unsigned char> encoded;
  if (!stbi_write_png_to_func(append_to_vector, &encoded, image.width, image.height, 4,
                              image.rgba.data(), image.width * 4))
    return write_error(path, "PNG encoding failed");

  const std::string temp = path + ".tmp." + std::to_string(::getpid());
  std::string reason;
  bool created = false;
  if (!write_whole_file(temp, encoded, created, reason)) {
    if (created) std::remove(temp.c_str());  // never remove what we did not create
    return write_error(path, reason);
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    reason = std::strerror(errno);
    std::remove(temp.c_str());
    return write_error(path, reason);
  }
  return Status::success();
}

Status read_png(const std::string& path, Image& out) {
  std::string bytes;
  if (Status st = read_file_bytes(path, bytes); !st.ok()) return st;
  if (bytes.size() > std::size_t(std::numeric_limits<int>::max()))
    return Status::error(StatusCode::io_error, "cannot read '" + path + "': file too large");
  int w = 0, h = 0, channels = 0;
  stbi_uc* pixels = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()), int(bytes.size()),
                                          &w, &h, &channels, 4);
  if (!pixels)
    return Status::error(StatusCode::io_error,
                         "cannot read '" + path + "': not a valid PNG (" + stbi_failure_reason() + ")");
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(pixels, pixels + std::size_t(w) * std::size_t(h) * 4);
  stbi_image_free(pixels);
  out = std::move(img);
  return Status::success();
}

}  // namespace facet::io
