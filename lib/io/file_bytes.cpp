#include "io/file_bytes.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "base/message_text.hpp"
#include "facet/io.hpp"

namespace facet::io {
namespace {

constexpr std::size_t kMaxPathBytesShown = 1024;  // paths are long more often than names

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string path_for_message(const std::string& path) {
  std::string shown;
  for (char c : path) shown += c == '\0' ? std::string("\\0") : std::string(1, c);
  return abbreviated(shown, kMaxPathBytesShown);
}

Status read_file_bytes(const std::string& path, std::string& out) {
  auto fail = [&](const std::string& reason) {
    return Status::error(StatusCode::io_error, "cannot read '" + path_for_message(path) + "': " + reason);
  };
  // The OS would read the path only up to its first NUL, i.e. another file.
  if (path.find('\0') != std::string::npos) return fail("the path holds a NUL character");
  // O_NONBLOCK: opening a pipe waits for a writer otherwise; it is refused below anyway.
  const Fd file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) return fail(std::strerror(errno));
  struct stat st{};
  if (::fstat(file.fd, &st) != 0) return fail(std::strerror(errno));
  // Devices such as /dev/zero never end, and a pipe may not: only regular files are read.
  if (!S_ISREG(st.st_mode)) return fail(std::string("not a regular file (") + kind_of(st.st_mode) + ")");
  const auto too_large = [&](std::uint64_t bytes) {
    return fail(std::to_string(bytes) + " bytes is more than facet_io reads (" + std::to_string(kMaxInputFileBytes) +
                ", kMaxInputFileBytes)");
  };
  if (std::uint64_t(st.st_size) > kMaxInputFileBytes) return too_large(std::uint64_t(st.st_size));
  std::string bytes;
  bytes.reserve(std::size_t(st.st_size));
  char buffer[1 << 16];
  for (;;) {  // to the end, which a file that grows while it is read may move
    const ssize_t n = ::read(file.fd, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail(std::strerror(errno));
    }
    if (bytes.size() + std::size_t(n) > kMaxInputFileBytes) return too_large(bytes.size() + std::size_t(n));
    bytes.append(buffer, std::size_t(n));
  }
  out = std::move(bytes);
  return Status::success();
}

}  // namespace facet::io
