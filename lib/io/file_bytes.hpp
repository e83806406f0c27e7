// Whole-file reads with an io_error status that names the path and the reason.
#pragma once

#include <string>

#include "facet/status.hpp"

namespace facet::io {

// Reads the file at `path` into `out`. io_error "cannot read '<path>': <reason>".
Status read_file_bytes(const std::string& path, std::string& out);

}  // namespace facet::io
