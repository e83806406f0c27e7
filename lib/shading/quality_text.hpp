// A shading quality's name (to_string(ShadingQuality)) written into a status message
// without allocating.
#pragma once

#include "facet/quality.hpp"
#include "facet/status.hpp"

namespace facet {

StatusMessage& append_quality_name(StatusMessage& m, const ShadingQuality& q);

}  // namespace facet
