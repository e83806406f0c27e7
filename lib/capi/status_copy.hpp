// How the C API hands a facet::Status to C: code and message copied into the caller's
// facet_status, the message cut to its fixed buffer with a marker.
#pragma once

#include <string_view>

#include "facet/facet.h"
#include "facet/status.hpp"

namespace facet::capi {

// Copies `message` into status->message: whole when it fits in FACET_STATUS_MESSAGE_SIZE - 1
// characters, else its first FACET_STATUS_MESSAGE_SIZE - 4 and "...".
void copy_message(std::string_view message, facet_status* status);

// `st`'s code, also copied with its message into *status when status is not NULL.
facet_status_code report(const Status& st, facet_status* status);

}  // namespace facet::capi
