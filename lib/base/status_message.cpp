// StatusMessage's cutting and formatting (include/facet/status.hpp): all on the caller's
// stack or in the message itself, never on the heap.
#include <algorithm>
#include <charconv>
#include <cstdarg>
#include <cstdio>

#include "facet/status.hpp"

namespace facet {
namespace {

bool continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

}  // namespace

std::size_t StatusMessage::write_tail(std::size_t dst, std::size_t a, std::size_t a_n, std::string_view b,
                                      std::size_t room) {
  const std::size_t keep = std::min(room, a_n + b.size());
  const std::size_t from_b = std::min(keep, b.size()), from_a = keep - from_b;
  std::memmove(text_ + dst, text_ + a + a_n - from_a, from_a);  // may overlap its source
  std::memcpy(text_ + dst + from_a, b.data() + b.size() - from_b, from_b);
  return keep;
}

StatusMessage& StatusMessage::append(std::string_view t) {
  if (t.empty()) return *this;  // its data() may be null, which memcpy must not get
  constexpr std::size_t kMarker = kCutMarker.size();
  if (!cut_ && size_ + t.size() <= kCapacity) {
    std::memcpy(text_ + size_, t.data(), t.size());
    size_ = std::uint16_t(size_ + t.size());
    text_[size_] = '\0';
    return *this;
  }
  std::size_t tail, total;  // where the tail starts; the bytes it would hold uncut
  if (!cut_) {
    // The text is size_ bytes here and t after them; more than kCapacity > kHeadBytes in all,
    // so byte h exists. The head ends before a byte that starts a UTF-8 sequence.
    const auto at = [&](std::size_t i) { return i < size_ ? text_[i] : t[i - size_]; };
    std::size_t h = kHeadBytes;
    while (h > 0 && continuation(at(h))) --h;
    std::size_t old_n = 0;
    if (h > size_) {
      std::memcpy(text_ + size_, t.data(), h - size_);
      t.remove_prefix(h - size_);
    } else {
      old_n = size_ - h;
    }
    tail = h + kMarker;
    total = old_n + t.size();
    size_ = std::uint16_t(tail + write_tail(tail, h, old_n, t, kCapacity - tail));
    std::memcpy(text_ + h, kCutMarker.data(), kMarker);
    head_ = std::uint16_t(h);
    cut_ = true;
  } else {
    tail = head_ + kMarker;
    total = size_ - tail + t.size();
    size_ = std::uint16_t(tail + write_tail(tail, tail, size_ - tail, t, kCapacity - tail));
  }
  if (total > kCapacity - tail) {  // the tail was cut at its start: drop a split sequence's rest
    std::size_t skip = 0;
    while (skip < 3 && tail + skip < size_ && continuation(text_[tail + skip])) ++skip;
    std::memmove(text_ + tail, text_ + tail + skip, size_ - tail - skip);
    size_ = std::uint16_t(size_ - skip);
  }
  text_[size_] = '\0';
  return *this;
}

StatusMessage& StatusMessage::append_int(long long v) {
  char digits[24];
  const auto end = std::to_chars(digits, digits + sizeof digits, v).ptr;
  return append(std::string_view(digits, std::size_t(end - digits)));
}

StatusMessage& StatusMessage::append_uint(unsigned long long v) {
  char digits[24];
  const auto end = std::to_chars(digits, digits + sizeof digits, v).ptr;
  return append(std::string_view(digits, std::size_t(end - digits)));
}

namespace {

// vsnprintf into a stack buffer of the capacity; a piece longer than that keeps its start
// and is marked as cut.
void append_formatted(StatusMessage& m, const char* fmt, std::va_list args) {
  char piece[StatusMessage::kCapacity + 1];
  const int n = std::vsnprintf(piece, sizeof piece, fmt, args);
  if (n < 0) return;  // an encoding error: nothing to show
  if (std::size_t(n) <= StatusMessage::kCapacity) {
    m.append(std::string_view(piece, std::size_t(n)));
  } else {
    m.append(std::string_view(piece, StatusMessage::kCapacity - StatusMessage::kCutMarker.size()));
    m.append(StatusMessage::kCutMarker);
  }
}

}  // namespace

StatusMessage& StatusMessage::vappendf(const char* fmt, std::va_list args) {
  append_formatted(*this, fmt, args);
  return *this;
}

StatusMessage& StatusMessage::appendf(const char* fmt, ...) {
  std::va_list args;
  va_start(args, fmt);
  append_formatted(*this, fmt, args);
  va_end(args);
  return *this;
}

Status Status::errorf(StatusCode c, const char* fmt, ...) {
  Status st;
  st.code = c;
  std::va_list args;
  va_start(args, fmt);
  append_formatted(st.message, fmt, args);
  va_end(args);
  return st;
}

}  // namespace facet
