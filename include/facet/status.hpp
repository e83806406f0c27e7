// facet: status codes returned across the public boundary (no exceptions).
#pragma once

#include <string>
#include <utility>

namespace facet {

enum class StatusCode {
  ok = 0,
  invalid_scene,        // the scene failed validation; message names model/triangle/light
  invalid_argument,     // a parameter is out of its documented range
  capacity_exceeded,    // a framebuffer or scene is larger than the renderer was built for
  unsupported,          // e.g. a forced ISA this CPU lacks
  io_error,             // facet_io only: a file could not be read or written
  parse_error,          // facet_io only: file:line:column: what was expected
  out_of_memory,        // an allocation failed (std::bad_alloc caught at the API boundary)
};

// Outcome of an operation. `ok()` statuses carry no message and never allocate.
// [[nodiscard]] on the type rather than on each call: every function that returns a Status,
// in the public headers and inside the library, warns when its outcome is dropped, and a
// new one cannot be left without it. Where a result is deliberately ignored, say so with
// a (void) cast.
struct [[nodiscard]] Status {
  StatusCode code = StatusCode::ok;
  std::string message;

  bool ok() const { return code == StatusCode::ok; }
  static Status success() { return {}; }
  static Status error(StatusCode c, std::string msg) { return {c, std::move(msg)}; }
};

const char* to_string(StatusCode code);

}  // namespace facet
