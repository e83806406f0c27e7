#include "capi/status_copy.hpp"

#include <cstring>

namespace facet::capi {

void copy_message(std::string_view message, facet_status* status) {
  constexpr std::size_t kRoom = FACET_STATUS_MESSAGE_SIZE - 1;
  std::size_t n = message.size();
  if (n > kRoom) {
    std::memcpy(status->message, message.data(), kRoom - 3);
    std::memcpy(status->message + kRoom - 3, "...", 3);
    n = kRoom;
  } else {
    std::memcpy(status->message, message.data(), n);
  }
  status->message[n] = '\0';
}

facet_status_code report(const Status& st, facet_status* status) {
  const auto code = facet_status_code(st.code);
  if (status) {
    status->code = code;
    copy_message(st.message, status);
  }
  return code;
}

}  // namespace facet::capi
