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

}  // namespace facet::pipeline
