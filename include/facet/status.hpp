// facet: status codes returned across the public boundary (no exceptions), with messages that
// need no heap allocation.
#pragma once

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iosfwd>
#include <string_view>

#if defined(__GNUC__) || defined(__clang__)
#define FACET_PRINTF_FORMAT(fmt, first) __attribute__((format(printf, fmt, first)))
#else
#define FACET_PRINTF_FORMAT(fmt, first)
#endif

namespace facet {

enum class StatusCode {
  ok = 0,
  invalid_scene,      // the scene failed validation; message names model/triangle/light
  invalid_argument,   // a parameter is out of its documented range
  capacity_exceeded,  // a framebuffer or scene is larger than the renderer was built for
  unsupported,        // e.g. a forced ISA this CPU lacks
  io_error,           // facet_io only: a file could not be read or written
  parse_error,        // facet_io only: file:line:column: what was expected
  out_of_memory,      // an allocation failed (std::bad_alloc caught at the API boundary)
};

// A status message held inline: up to kCapacity bytes of text and a terminating NUL, so that
// an error can be reported when the heap cannot be used (an embedder without one, or one
// whose allocator just failed). Text beyond the capacity is cut in the middle and marked:
// the first kHeadBytes, "...", then the text's last bytes, so a message keeps both what it
// is about and its end (a parse error's `file:line:column: what` after a long path). Cuts
// never split a UTF-8 sequence. Copies copy only the text.
class StatusMessage {
 public:
  static constexpr std::size_t kCapacity = 511;   // bytes of text, NUL not counted
  static constexpr std::size_t kHeadBytes = 128;  // kept from the start of a cut message
  static constexpr std::string_view kCutMarker = "...";

  // User-provided, so that an empty message (an ok Status) writes one byte of its text.
  StatusMessage() { text_[0] = '\0'; }
  StatusMessage(std::string_view text) : StatusMessage() { append(text); }  // NOLINT: implicit, as std::string
  StatusMessage(const char* text) : StatusMessage(std::string_view(text)) {}
  StatusMessage(const StatusMessage& o) : size_(o.size_), head_(o.head_), cut_(o.cut_) {
    std::memcpy(text_, o.text_, o.size_ + 1u);
  }
  StatusMessage& operator=(const StatusMessage& o) {
    size_ = o.size_, head_ = o.head_, cut_ = o.cut_;
    std::memmove(text_, o.text_, o.size_ + 1u);
    return *this;
  }
  StatusMessage& operator=(std::string_view text) {
    clear();
    return append(text);
  }
  StatusMessage& operator=(const char* text) { return *this = std::string_view(text); }

  std::string_view view() const { return {text_, size_}; }
  operator std::string_view() const { return view(); }  // NOLINT: reads like a string
  const char* c_str() const { return text_; }
  const char* data() const { return text_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // True once text was dropped to fit the capacity.
  bool cut() const { return cut_; }
  void clear() { size_ = 0, cut_ = false, text_[0] = '\0'; }

  // string_view's searches, for code that tests messages.
  std::size_t find(std::string_view s, std::size_t pos = 0) const { return view().find(s, pos); }
  bool starts_with(std::string_view s) const { return view().starts_with(s); }
  bool ends_with(std::string_view s) const { return view().ends_with(s); }

  // Appends text, cutting as the class comment says. Never allocates.
  StatusMessage& append(std::string_view text);
  StatusMessage& append(char c) { return append(std::string_view(&c, 1)); }
  // Appends the decimal digits of v.
  StatusMessage& append_int(long long v);
  StatusMessage& append_uint(unsigned long long v);
  // Appends std::snprintf(fmt, ...)'s text (formatted on the stack, at most kCapacity bytes
  // of it). Never allocates.
  StatusMessage& appendf(const char* fmt, ...) FACET_PRINTF_FORMAT(2, 3);
  StatusMessage& vappendf(const char* fmt, std::va_list args) FACET_PRINTF_FORMAT(2, 0);

  friend bool operator==(const StatusMessage& a, std::string_view b) { return a.view() == b; }
  friend bool operator==(const StatusMessage& a, const char* b) { return a.view() == std::string_view(b); }
  friend bool operator==(const StatusMessage& a, const StatusMessage& b) { return a.view() == b.view(); }
  template <class Char, class Traits>
  friend std::basic_ostream<Char, Traits>& operator<<(std::basic_ostream<Char, Traits>& os, const StatusMessage& m) {
    return os << m.view();
  }

 private:
  // Writes at text_[dst] the last min(room, a_n + b.size()) bytes of text_[a, a + a_n) then b.
  std::size_t write_tail(std::size_t dst, std::size_t a, std::size_t a_n, std::string_view b, std::size_t room);

  std::uint16_t size_ = 0;
  std::uint16_t head_ = 0;  // once cut: the bytes kept before the marker
  bool cut_ = false;
  char text_[kCapacity + 1];  // only text_[0 .. size_] is ever written or read
};

// Outcome of an operation. `ok()` statuses carry an empty message; nothing, on success or on
// error, allocates. sizeof(Status) is 524 bytes (x86-64): a Status is returned through the
// caller's slot (as any class of that size), and making one (`success()`, or a copy of an ok
// one) writes the code and an empty message's first bytes only.
// [[nodiscard]] on the type rather than on each call: every function that returns a Status,
// in the public headers and inside the library, warns when its outcome is dropped, and a
// new one cannot be left without it. Where a result is deliberately ignored, say so with
// a (void) cast.
struct [[nodiscard]] Status {
  StatusCode code = StatusCode::ok;
  StatusMessage message;

  bool ok() const { return code == StatusCode::ok; }
  static Status success() { return {}; }
  static Status error(StatusCode c, std::string_view msg) { return {c, StatusMessage(msg)}; }
  // An error whose message is std::snprintf(fmt, ...), without allocating.
  static Status errorf(StatusCode c, const char* fmt, ...) FACET_PRINTF_FORMAT(2, 3);
};

const char* to_string(StatusCode code);

}  // namespace facet
