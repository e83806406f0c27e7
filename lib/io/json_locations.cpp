// A SAX handler that builds the nlohmann::json document and records where each value
// starts. The input is fed through an iterator that counts the bytes the lexer has
// consumed; when a SAX event fires, the token it reports has just been read (plus one
// byte of lookahead after a number), so its start is found by a short backward scan
// over that token in the text.
#include "io/json_locations.hpp"

#include <iterator>
#include <vector>

namespace facet::io {
namespace {

using json = nlohmann::json;

// Forward iterator over the text that counts increments into a shared counter (the
// parser copies iterators, so the count cannot live in the iterator itself).
class CountingIterator {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator() = default;
  CountingIterator(const char* p, std::size_t* consumed) : p_(p), consumed_(consumed) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    ++p_;
    ++*consumed_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_ = nullptr;
  std::size_t* consumed_ = nullptr;
};

bool is_number_char(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
}

// Start of the number token that ends at or just before `end` (the lexer may have
// consumed one delimiter byte of lookahead).
std::size_t number_start(std::string_view text, std::size_t end) {
  end = std::min(end, text.size());
  if (end > 0 && !is_number_char(text[end - 1])) --end;
  while (end > 0 && is_number_char(text[end - 1])) --end;
  return end;
}

// Start (opening quote) of the string token whose closing quote is text[end - 1]. Inside
// a string every '"' is escaped, i.e. preceded by an odd run of backslashes.
std::size_t string_start(std::string_view text, std::size_t end) {
  if (end < 2) return 0;
  for (std::size_t q = end - 1; q-- > 0;) {
    if (text[q] != '"') continue;
    std::size_t backslashes = 0;
    while (backslashes < q && text[q - 1 - backslashes] == '\\') ++backslashes;
    if (backslashes % 2 == 0) return q;
  }
  return 0;
}

class LocatingHandler {
 public:
  LocatingHandler(std::string_view text, const std::size_t* consumed, LocatedJson& out,
                  JsonSyntaxError& error)
      : text_(text), consumed_(consumed), out_(out), error_(error) {}

  bool null() { return add(json(nullptr), *consumed_ - 4); }
  bool boolean(bool b) { return add(json(b), *consumed_ - (b ? 4 : 5)); }
  bool number_integer(json::number_integer_t v) { return add(json(v), number_start(text_, *consumed_)); }
  bool number_unsigned(json::number_unsigned_t v) { return add(json(v), number_start(text_, *consumed_)); }
  bool number_float(json::number_float_t v, const std::string&) {
    return add(json(v), number_start(text_, *consumed_));
  }
  bool string(std::string& s) { return add(json(std::move(s)), string_start(text_, *consumed_)); }
  bool binary(json::binary_t&) { return false; }  // never produced by the JSON lexer

  bool start_object(std::size_t) { return open(json::object(), *consumed_ - 1); }
  bool start_array(std::size_t) { return open(json::array(), *consumed_ - 1); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(std::string& k) {
    Frame& f = stack_.back();
    const std::size_t at = string_start(text_, *consumed_);
    if (f.container->contains(k)) {
      error_.offset = at;
      error_.message = "duplicate key '" + k + "'";
      return false;
    }
    f.key = std::move(k);
    f.key_pointer = f.pointer;
    append_pointer(f.key_pointer, f.key);
    out_.key_offset[f.key_pointer] = at;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& ex) {
    if (ex.id == 406) {  // out_of_range.406: a number too large for a double, e.g. 1e999
      error_.offset = number_start(text_, position);
      error_.message = describe_pointer(next_pointer()) + " is not finite ('" + token +
                       "' overflows a double)";
      return false;
    }
    error_.offset = position > 0 ? position - 1 : 0;
    std::string what = ex.what();
    // "[json.exception.parse_error.101] parse error at line 3, column 1: syntax error
    //  while parsing object key - unexpected '}'; expected string literal"
    const std::size_t body = what.find(": ", what.find("parse error"));
    if (body != std::string::npos) what = what.substr(body + 2);
    const std::size_t dash = what.find(" - ");
    if (what.rfind("syntax error", 0) == 0 && dash != std::string::npos)
      what = "syntax error: " + what.substr(dash + 3);
    error_.message = std::move(what);
    return false;
  }

 private:
  struct Frame {
    json* container = nullptr;
    std::string pointer;
    std::size_t next_index = 0;  // arrays
    std::string key;             // objects: the key whose value comes next
    std::string key_pointer;
  };

  std::string next_pointer() const {
    if (stack_.empty()) return "";
    const Frame& f = stack_.back();
    if (f.container->is_object()) return f.key_pointer;
    std::string p = f.pointer;
    append_pointer(p, f.next_index);
    return p;
  }

  // Places `value` in the innermost open container (or as the root) and returns it.
  // Only the innermost container grows while it is open, so pointers to the outer
  // ones on the stack stay valid.
  json* place(json&& value, std::size_t at, std::string& pointer) {
    pointer = next_pointer();
    out_.value_offset[pointer] = at;
    if (stack_.empty()) {
      out_.root = std::move(value);
      return &out_.root;
    }
    Frame& f = stack_.back();
    if (f.container->is_array()) {
      ++f.next_index;
      f.container->push_back(std::move(value));
      return &f.container->back();
    }
    json& slot = (*f.container)[f.key];
    slot = std::move(value);
    return &slot;
  }

  bool add(json&& value, std::size_t at) {
    std::string pointer;
    place(std::move(value), at, pointer);
    return true;
  }

  bool open(json&& container, std::size_t at) {
    std::string pointer;
    json* placed = place(std::move(container), at, pointer);
    Frame frame;
    frame.container = placed;
    frame.pointer = std::move(pointer);
    stack_.push_back(std::move(frame));
    return true;
  }

  bool close() {
    stack_.pop_back();
    return true;
  }

  std::string_view text_;
  const std::size_t* consumed_;
  LocatedJson& out_;
  JsonSyntaxError& error_;
  std::vector<Frame> stack_;
};

}  // namespace

TextPosition position_of(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  TextPosition pos;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i)
    if (text[i] == '\n') {
      ++pos.line;
      line_start = i + 1;
    }
  pos.column = offset - line_start + 1;
  return pos;
}

void append_pointer(std::string& pointer, std::string_view token) {
  pointer += '/';
  for (char c : token) {
    if (c == '~') pointer += "~0";
    else if (c == '/') pointer += "~1";
    else pointer += c;
  }
}

void append_pointer(std::string& pointer, std::size_t index) {
  pointer += '/';
  pointer += std::to_string(index);
}

std::string describe_pointer(std::string_view pointer) {
  // "/models/0/vertices/3/1" -> "'vertices'[3][1]": the innermost key and the indices
  // below it, which is how a reader finds the value in the file.
  std::vector<std::string_view> tokens;
  while (!pointer.empty()) {
    const std::size_t slash = pointer.rfind('/');
    tokens.push_back(pointer.substr(slash + 1));
    pointer = pointer.substr(0, slash);
  }
  std::string indices;
  for (std::string_view t : tokens) {  // innermost first
    const bool is_index = !t.empty() && t.find_first_not_of("0123456789") == std::string_view::npos;
    if (!is_index) {
      std::string key;
      for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] == '~' && i + 1 < t.size()) key += t[++i] == '0' ? '~' : '/';
        else key += t[i];
      }
      return "'" + key + "'" + indices;
    }
    std::string wrapped = "[";
    wrapped += t;
    wrapped += ']';
    wrapped += indices;
    indices = std::move(wrapped);
  }
  return indices.empty() ? "the document" : "element " + indices;
}

bool parse_located_json(std::string_view text, LocatedJson& out, JsonSyntaxError& error) {
  std::size_t consumed = 0;
  LocatingHandler handler(text, &consumed, out, error);
  const CountingIterator first(text.data(), &consumed), last(text.data() + text.size(), &consumed);
  return json::sax_parse(first, last, &handler);
}

}  // namespace facet::io
