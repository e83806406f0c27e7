// Whole-file reads with an io_error status that names the path and the reason.
#pragma once

#include <string>

#include "facet/status.hpp"

namespace facet::io {

// Reads the regular file at `path` into `out`, at most kMaxInputFileBytes (facet/io.hpp).
// io_error "cannot read '<path>': <reason>": the OS's reason, a NUL in the path, not a
// regular file (a directory, a device such as /dev/zero, a pipe), or too large.
Status read_file_bytes(const std::string& path, std::string& out);

// `path` as a message shows it: a NUL as "\0", cut after 1024 bytes (abbreviated()).
std::string path_for_message(const std::string& path);

}  // namespace facet::io
