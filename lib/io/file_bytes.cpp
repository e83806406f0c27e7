#include "io/file_bytes.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace facet::io {

Status read_file_bytes(const std::string& path, std::string& out) {
  auto fail = [&](int err) {
    return Status::error(StatusCode::io_error, "cannot read '" + path + "': " + std::strerror(err));
  };
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) return fail(errno);
  std::string bytes;
  char buffer[1 << 16];
  std::size_t n;
  errno = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) bytes.append(buffer, n);
  if (std::ferror(file.get())) return fail(errno != 0 ? errno : EIO);  // e.g. EISDIR
  out = std::move(bytes);
  return Status::success();
}

}  // namespace facet::io
