// JSON parsing that remembers where each value came from, so that scene-file errors
// can name a line and column. nlohmann::json 3.11 keeps no source positions, so the
// document is built through a SAX handler that records, for every value and object
// key, the byte offset where it starts, keyed by JSON pointer ("/lights/2/intensity").
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <unordered_map>

#include <nlohmann/json.hpp>

namespace facet::io {

struct TextPosition {
  std::size_t line = 1;    // 1-based
  std::size_t column = 1;  // 1-based, in bytes
};

// Line and column of byte `offset` of `text` (an offset past the end is allowed).
TextPosition position_of(std::string_view text, std::size_t offset);

// Appends "/<token>" to a JSON pointer, escaping '~' and '/' as RFC 6901 says.
void append_pointer(std::string& pointer, std::string_view token);
void append_pointer(std::string& pointer, std::size_t index);

// How a message names the value at `pointer`: the innermost key and the indices below
// it, "/models/0/vertices/3/1" -> "'vertices'[3][1]".
std::string describe_pointer(std::string_view pointer);

struct LocatedJson {
  nlohmann::json root;
  std::unordered_map<std::string, std::size_t> value_offset;  // pointer -> first byte of the value
  std::unordered_map<std::string, std::size_t> key_offset;    // pointer -> opening quote of its key
};

struct JsonSyntaxError {
  std::size_t offset = 0;  // byte where the parser stopped
  std::string message;     // e.g. "syntax error: unexpected '}'; expected string literal"
};

// Parses `text` (strict JSON: no comments, no trailing commas; a duplicate key is an
// error). Returns false and fills `error` on failure. Cost: one pass, plus a map entry
// and a pointer string per value.
bool parse_located_json(std::string_view text, LocatedJson& out, JsonSyntaxError& error);

}  // namespace facet::io
