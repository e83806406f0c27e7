// facet::Status and its inline message (include/facet/status.hpp): text held without the
// heap, cut in the middle past the capacity with both ends kept, UTF-8 never split.
#include <doctest/doctest.h>

#include <sstream>
#include <string>
#include <string_view>

#include "facet/status.hpp"

using facet::Status;
using facet::StatusCode;
using facet::StatusMessage;

namespace {

constexpr std::size_t kCap = StatusMessage::kCapacity;
constexpr std::size_t kHead = StatusMessage::kHeadBytes;

// What a cut message must read: the first kHeadBytes, "...", the text's end.
std::string expected_cut(const std::string& text) {
  const std::size_t tail = kCap - kHead - StatusMessage::kCutMarker.size();
  return text.substr(0, kHead) + "..." + text.substr(text.size() - tail);
}

std::string numbered(std::size_t n) {  // distinct bytes, so a wrong offset shows
  std::string s;
  for (std::size_t i = 0; s.size() < n; ++i) s += std::to_string(i) + ",";
  s.resize(n);
  return s;
}

}  // namespace

TEST_CASE("an ok Status has an empty message; sizeof is reported") {
  const Status st = Status::success();
  CHECK(st.ok());
  CHECK(st.message.empty());
  CHECK(st.message.size() == 0);
  CHECK(std::string_view(st.message.c_str()).empty());
  CHECK_FALSE(st.message.cut());
  MESSAGE("sizeof(Status) = ", sizeof(Status), ", sizeof(StatusMessage) = ", sizeof(StatusMessage));
  CHECK(sizeof(StatusMessage) <= kCap + 8);
}

TEST_CASE("messages compare, search and print as strings") {
  const Status st = Status::error(StatusCode::invalid_argument, "view 4x4 is too small");
  CHECK(st.message == "view 4x4 is too small");
  CHECK(st.message == std::string("view 4x4 is too small"));
  CHECK("view 4x4 is too small" == st.message);
  CHECK(st.message != "view");
  CHECK(st.message.find("4x4") == 5);
  CHECK(st.message.find("8x8") == std::string::npos);
  CHECK(st.message.starts_with("view "));
  CHECK(st.message.ends_with("small"));
  CHECK(std::string(st.message) == "view 4x4 is too small");
  std::ostringstream os;
  os << st.message;
  CHECK(os.str() == "view 4x4 is too small");
  Status copy = st;
  CHECK(copy.message == st.message);
  copy.message = "other";
  CHECK(copy.message == "other");
  CHECK(st.message == "view 4x4 is too small");
}

TEST_CASE("appendf, append_int and append_uint format as snprintf and to_string do") {
  StatusMessage m;
  m.appendf("pitch %td, %s, %.4g, %f", std::ptrdiff_t(-12), "rgb565", 3e38, 0.1).append(" ").append_int(-42);
  m.append(' ').append_uint(18446744073709551615ull);
  CHECK(m == "pitch -12, rgb565, 3e+38, 0.100000 -42 18446744073709551615");
  const Status st = Status::errorf(StatusCode::capacity_exceeded, "view %dx%d", 640, 480);
  CHECK(st.code == StatusCode::capacity_exceeded);
  CHECK(st.message == "view 640x480");
}

TEST_CASE("text up to the capacity is kept whole") {
  const std::string text = numbered(kCap);
  const StatusMessage m(text);
  CHECK(m == text);
  CHECK_FALSE(m.cut());
  CHECK(m.c_str()[kCap] == '\0');
}

TEST_CASE("text past the capacity keeps its head and its end, marked") {
  for (const std::size_t n : {kCap + 1, kCap + 2, 2 * kCap, std::size_t(100000)}) {
    CAPTURE(n);
    const std::string text = numbered(n);
    const StatusMessage whole(text);
    CHECK(whole.size() == kCap);
    CHECK(whole.cut());
    CHECK(whole == expected_cut(text));
    CHECK(std::string_view(whole.c_str()).size() == kCap);
    // Appended in pieces of every size, the result is the same.
    for (const std::size_t piece : {std::size_t(1), std::size_t(7), std::size_t(200), std::size_t(600)}) {
      CAPTURE(piece);
      StatusMessage m;
      for (std::size_t i = 0; i < text.size(); i += piece) m.append(std::string_view(text).substr(i, piece));
      CHECK(m == expected_cut(text));
    }
  }
  // A parse error after a long path keeps its location and what was expected.
  const std::string path = "/data/" + std::string(2000, 'd') + "/scene.json";
  const StatusMessage located(path + ":12:7: expected a number for 'intensity'");
  CHECK(located.starts_with("/data/ddd"));
  CHECK(located.ends_with("/scene.json:12:7: expected a number for 'intensity'"));
  CHECK(located.find("...") == kHead);
}

TEST_CASE("a formatted piece longer than the capacity keeps its start, marked") {
  const std::string text = numbered(3 * kCap);
  StatusMessage m;
  m.appendf("%s", text.c_str());
  CHECK(m.size() == kCap);
  CHECK(m.starts_with(text.substr(0, kHead)));
  CHECK(m.ends_with("..."));
}

TEST_CASE("cuts never split a UTF-8 sequence") {
  // Two-byte sequences (U+00E9) from the first byte on, so every cut point is tried
  // against both a sequence start and a continuation byte by the offsets.
  for (int offset = 0; offset < 4; ++offset) {
    CAPTURE(offset);
    std::string text(std::size_t(offset), 'a');
    while (text.size() < 3 * kCap) text += "\xc3\xa9";
    const StatusMessage m(text);
    const std::string_view v = m.view();
    CHECK(m.cut());
    CHECK(v.size() <= kCap);
    const std::size_t marker = v.find("...");
    REQUIRE(marker != std::string_view::npos);
    // Before the marker and after it, the text is whole sequences: no continuation byte
    // follows a cut, and no lead byte precedes one.
    const auto lead = [](char c) { return (static_cast<unsigned char>(c) & 0xE0) == 0xC0; };
    const auto cont = [](char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; };
    CHECK_FALSE(lead(v[marker - 1]));
    CHECK_FALSE(cont(v[marker + 3]));
    CHECK(v.ends_with("\xc3\xa9"));
  }
}
