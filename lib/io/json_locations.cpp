// One SAX handler serves both jobs: building the document (parse_json) and finding a
// value's offset (locate_json). The input is fed through an iterator that counts the
// bytes the lexer has consumed; when a SAX event fires, the token it reports has just
// been read (plus one byte of lookahead after a number), so its start is found by a
// short backward scan over that token in the text.
#include "io/json_locations.hpp"

#include <iterator>
#include <optional>
#include <string>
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

// The JSON pointer of the value being read is kept in one string that grows and
// shrinks with the nesting, so a value costs an append, not a rebuild.
class SceneJsonHandler {
 public:
  // Build mode: the document goes to `*root`.
  SceneJsonHandler(std::string_view text, const std::size_t* consumed, json* root, JsonSyntaxError* error)
      : text_(text), consumed_(consumed), root_(root), error_(error) {}
  // Locate mode: nothing is built; the handler stops at `target`.
  SceneJsonHandler(std::string_view text, const std::size_t* consumed, std::string_view target, bool at_key)
      : text_(text), consumed_(consumed), target_(target), target_is_key_(at_key) {}

  std::size_t best_offset() const { return best_offset_; }

  bool null() { return add(json(nullptr), *consumed_ - 4); }
  bool boolean(bool b) { return add(json(b), *consumed_ - (b ? 4 : 5)); }
  bool number_integer(json::number_integer_t v) { return add(json(v), number_start(text_, *consumed_)); }
  bool number_unsigned(json::number_unsigned_t v) { return add(json(v), number_start(text_, *consumed_)); }
  bool number_float(json::number_float_t v, const std::string&) {
    return add(json(v), number_start(text_, *consumed_));
  }
  bool string(std::string& s) { return add(json(std::move(s)), string_start(text_, *consumed_)); }
  bool binary(json::binary_t&) { return false; }  // never produced by the JSON lexer

  bool start_object(std::size_t) { return open(json::value_t::object, *consumed_ - 1); }
  bool start_array(std::size_t) { return open(json::value_t::array, *consumed_ - 1); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(std::string& k) {
    Frame& f = stack_.back();
    const std::size_t at = string_start(text_, *consumed_);
    if (root_ && f.container->contains(k)) {
      error_->offset = at;
      error_->message = "duplicate key '" + k + "'";
      return false;
    }
    f.key = std::move(k);
    if (!root_ && target_is_key_) {
      enter_value_pointer();
      const bool found = path_ == target_;
      if (found) best_offset_ = at;
      return !found;
    }
    return true;
  }

  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& ex) {
    if (!error_) return false;
    if (ex.id == 406) {  // out_of_range.406: a number too large for a double, e.g. 1e999
      enter_value_pointer();
      error_->offset = number_start(text_, position);
      error_->message = describe_pointer(path_) + " is not finite ('" + token + "' overflows a double)";
      return false;
    }
    error_->offset = position > 0 ? position - 1 : 0;
    std::string what = ex.what();
    // "[json.exception.parse_error.101] parse error at line 3, column 1: syntax error
    //  while parsing object key - unexpected '}'; expected string literal"
    const std::size_t body = what.find(": ", what.find("parse error"));
    if (body != std::string::npos) what = what.substr(body + 2);
    const std::size_t dash = what.find(" - ");
    if (what.rfind("syntax error", 0) == 0 && dash != std::string::npos)
      what = "syntax error: " + what.substr(dash + 3);
    error_->message = std::move(what);
    return false;
  }

 private:
  struct Frame {
    json* container = nullptr;    // build mode only
    bool is_array = false;
    std::size_t path_length = 0;  // length of path_ at this container
    std::size_t next_index = 0;   // arrays
    std::string key;              // objects: the key whose value comes next
  };

  // Sets path_ to the pointer of the value about to be read in the innermost container.
  void enter_value_pointer() {
    if (stack_.empty()) return path_.clear();
    const Frame& f = stack_.back();
    path_.resize(f.path_length);
    if (f.is_array) append_pointer(path_, f.next_index);
    else append_pointer(path_, f.key);
  }

  // Locate mode: remembers the deepest value on the way to the target. Returns false
  // (stop parsing) once the target itself is reached.
  bool visit(std::size_t at) {
    if (target_is_key_) return true;
    const bool prefix = target_.size() >= path_.size() && target_.compare(0, path_.size(), path_) == 0 &&
                        (target_.size() == path_.size() || target_[path_.size()] == '/');
    if (prefix) best_offset_ = at;
    return !(prefix && target_.size() == path_.size());
  }

  // Places `value` in the innermost open container (or as the root). Only the
  // innermost container grows while it is open, so pointers to the outer ones on the
  // stack stay valid.
  json* place(json&& value) {
    if (stack_.empty()) {
      *root_ = std::move(value);
      return root_;
    }
    Frame& f = stack_.back();
    if (f.is_array) {
      f.container->push_back(std::move(value));
      return &f.container->back();
    }
    json& slot = (*f.container)[f.key];
    slot = std::move(value);
    return &slot;
  }

  bool add(json&& value, std::size_t at) {
    bool go_on = true;
    if (root_) place(std::move(value));
    else {
      enter_value_pointer();
      go_on = visit(at);
    }
    if (!stack_.empty() && stack_.back().is_array) ++stack_.back().next_index;
    return go_on;
  }

  bool open(json::value_t type, std::size_t at) {
    if (root_ && stack_.size() >= kMaxJsonDepth) {
      error_->offset = at;
      error_->message = "arrays and objects nested deeper than " + std::to_string(kMaxJsonDepth) + " levels";
      return false;
    }
    Frame frame;
    frame.is_array = type == json::value_t::array;
    enter_value_pointer();
    bool go_on = true;
    if (root_) frame.container = place(json(type));
    else go_on = visit(at);
    if (!stack_.empty() && stack_.back().is_array) ++stack_.back().next_index;
    frame.path_length = path_.size();
    stack_.push_back(std::move(frame));
    return go_on;
  }

  bool close() {
    stack_.pop_back();
    return true;
  }

  std::string_view text_;
  const std::size_t* consumed_;
  json* root_ = nullptr;
  JsonSyntaxError* error_ = nullptr;
  std::string_view target_;
  bool target_is_key_ = false;
  std::size_t best_offset_ = 0;
  std::string path_;
  std::vector<Frame> stack_;
};

template <class Handler>
bool run_sax(std::string_view text, std::size_t& consumed, Handler& handler) {
  const CountingIterator first(text.data(), &consumed), last(text.data() + text.size(), &consumed);
  return json::sax_parse(first, last, &handler);
}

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

void dismantle_json(json& value) noexcept {
  if (value.is_array()) {
    json::array_t& elements = value.get_ref<json::array_t&>();
    for (json& e : elements) dismantle_json(e);
    elements.clear();
  } else if (value.is_object()) {
    json::object_t& members = value.get_ref<json::object_t&>();
    for (auto& member : members) dismantle_json(member.second);
    members.clear();
  }
}

bool parse_json(std::string_view text, json& root, JsonSyntaxError& error) {
  std::size_t consumed = 0;
  SceneJsonHandler handler(text, &consumed, &root, &error);
  return run_sax(text, consumed, handler);
}

std::size_t locate_json(std::string_view text, std::string_view pointer, bool at_key) {
  std::size_t consumed = 0;
  SceneJsonHandler handler(text, &consumed, pointer, at_key);
  run_sax(text, consumed, handler);
  if (at_key && handler.best_offset() == 0 && !pointer.empty())  // no such key: its object
    return locate_json(text, pointer.substr(0, pointer.rfind('/')), false);
  return handler.best_offset();
}

}  // namespace facet::io
