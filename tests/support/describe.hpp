// std::string names for facet enums: doctest's MESSAGE/INFO print a `const char*` as a
// pointer, so the library's to_string() results are wrapped before they are logged.
#pragma once

#include <string>

#include "facet/renderer.hpp"
#include "facet/shading.hpp"
#include "facet/status.hpp"

namespace facet::test {

inline std::string name(Isa isa) { return to_string(isa); }
inline std::string name(Shading s) { return to_string(s); }
inline std::string name(StatusCode c) { return to_string(c); }
inline std::string describe(const Status& st) {
  return st.ok() ? std::string("ok") : name(st.code) + ": " + std::string(st.message);
}

}  // namespace facet::test
