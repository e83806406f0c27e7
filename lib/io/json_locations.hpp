// JSON parsing for scene files, and finding where a value is in the text afterwards.
// nlohmann::json 3.11 keeps no source positions. Rather than record one for every value
// (a map entry per number costs more than the parse itself for a big mesh), an error
// path re-reads the text through a SAX handler that stops at the value it is asked for:
// locations cost nothing until a message needs one.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace facet::io {

struct TextPosition {
  std::size_t line = 1;    // 1-based
  std::size_t column = 1;  // 1-based, in bytes
};

// Line and column of byte `offset` of `text` (an offset past the end is allowed).
TextPosition position_of(std::string_view text, std::size_t offset);

// Appends "/<token>" to a JSON pointer (RFC 6901: '~' -> "~0", '/' -> "~1").
void append_pointer(std::string& pointer, std::string_view token);
void append_pointer(std::string& pointer, std::size_t index);

// How a message names the value at `pointer`: the innermost key and the indices below
// it, "/models/0/vertices/3/1" -> "'vertices'[3][1]".
std::string describe_pointer(std::string_view pointer);

struct JsonSyntaxError {
  std::size_t offset = 0;  // byte where the parser stopped
  std::string message;     // e.g. "syntax error: unexpected '}'; expected string literal"
};

// Deepest nesting of arrays and objects parse_json accepts (a scene file needs 5).
constexpr std::size_t kMaxJsonDepth = 64;

// Parses `text` as strict JSON (no comments, no trailing commas) into `root`; a duplicate
// key, a number that overflows a double and nesting deeper than kMaxJsonDepth are errors
// too. Returns false and fills `error` on failure; `root` is then unspecified.
bool parse_json(std::string_view text, nlohmann::json& root, JsonSyntaxError& error);

// Empties every array and object in `value`, innermost first. nlohmann's destructor moves
// the children of a non-empty container onto a heap-allocated stack, and an allocation
// failing there, in a destructor, terminates the program; empty containers are destroyed
// without allocating. Recursion is as deep as the nesting, which parse_json bounds.
void dismantle_json(nlohmann::json& value) noexcept;

// Byte offset in `text` (which parse_json accepted) where the value at `pointer` starts,
// or with `at_key` the opening quote of its key; when there is no such value (a missing
// field), the start of the nearest enclosing value. Costs one pass over the text.
std::size_t locate_json(std::string_view text, std::string_view pointer, bool at_key = false);

}  // namespace facet::io
