// How error messages show text that came from the input (model, scene and file names,
// JSON strings): whole when short, else cut, so that a 50 MB name makes a short message.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "facet/status.hpp"

namespace facet {

// Input text longer than this is cut in messages.
constexpr std::size_t kMaxQuotedBytes = 64;

// `text` if it is at most `max` bytes long; else its first `max` bytes (less the bytes of
// a UTF-8 sequence the cut would split) and "... (N bytes)".
inline std::string abbreviated(std::string_view text, std::size_t max = kMaxQuotedBytes) {
  if (text.size() <= max) return std::string(text);
  std::size_t cut = max;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // a continuation byte
  return std::string(text.substr(0, cut)) + "... (" + std::to_string(text.size()) + " bytes)";
}

// abbreviated(text, max) appended to a status message, without allocating.
inline StatusMessage& append_abbreviated(StatusMessage& m, std::string_view text, std::size_t max = kMaxQuotedBytes) {
  if (text.size() <= max) return m.append(text);
  std::size_t cut = max;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return m.append(text.substr(0, cut)).append("... (").append_uint(text.size()).append(" bytes)");
}

}  // namespace facet
