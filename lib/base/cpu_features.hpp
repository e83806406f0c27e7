// The feature table behind isa_supported() (isa_features.def), for tests and tools.
#pragma once

#include <string_view>

#include "facet/isa.hpp"

namespace facet::pipeline {

// The row of `isa`: space-separated __builtin_cpu_supports names ("" for scalar, automatic).
std::string_view isa_features(Isa isa);
// Whether this CPU has feature `f`; false for a name the check does not know.
bool cpu_has_feature(std::string_view f);
// Whether the check knows `f` (every name in the table must be known).
bool cpu_feature_known(std::string_view f);

// Calls visit(name) for each feature of a space-separated row, in order; stops early, and
// returns false, when visit returns false.
template <class Visit>
bool for_each_feature(std::string_view row, Visit&& visit) {
  while (!row.empty()) {
    const std::size_t space = row.find(' ');
    if (!visit(row.substr(0, space))) return false;
    row = space == std::string_view::npos ? std::string_view{} : row.substr(space + 1);
  }
  return true;
}

}  // namespace facet::pipeline
