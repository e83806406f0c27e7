#include "io/json_fields.hpp"

#include <cmath>
#include <limits>

namespace facet::io {
namespace {

JsonNode child(const JsonNode& parent, const nlohmann::json& value, std::string_view key) {
  JsonNode n{&value, parent.pointer};
  append_pointer(n.pointer, key);
  return n;
}

std::string type_article(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::boolean: return "a boolean";
    case nlohmann::json::value_t::string: return "a string";
    case nlohmann::json::value_t::array: return "an array";
    case nlohmann::json::value_t::object: return "an object";
    default: return "a number";
  }
}

}  // namespace

std::string JsonFields::where(std::string_view pointer, bool at_key) const {
  const TextPosition pos = position_of(text_, locate_json(text_, pointer, at_key));
  return file_ + ":" + std::to_string(pos.line) + ":" + std::to_string(pos.column);
}

void JsonFields::fail(const JsonNode& at, const std::string& message, StatusCode code) const {
  throw LocatedError{code, where(at.pointer) + ": " + message};
}

void JsonFields::fail_at_key(const JsonNode& at, const std::string& message) const {
  throw LocatedError{StatusCode::parse_error, where(at.pointer, true) + ": " + message};
}

void JsonFields::expect_object(const JsonNode& node) const {
  if (!node.value->is_object())
    fail(node, "expected an object for " + describe_pointer(node.pointer) + ", got " +
                   type_article(*node.value));
}

void JsonFields::check_keys(const JsonNode& object, std::initializer_list<std::string_view> allowed,
                            const std::string& owner) const {
  expect_object(object);
  for (const auto& [key, value] : object.value->items()) {
    bool known = false;
    for (std::string_view a : allowed) known = known || key == a;
    if (known) continue;
    std::string list;
    for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    fail_at_key(child(object, value, key),
                "unknown key '" + key + "' in " + owner + " (expected one of: " + list + ")");
  }
}

std::optional<JsonNode> JsonFields::find(const JsonNode& object, std::string_view key) const {
  expect_object(object);
  const auto it = object.value->find(key);
  if (it == object.value->end()) return std::nullopt;
  return child(object, *it, key);
}

JsonNode JsonFields::require(const JsonNode& object, std::string_view key, const std::string& owner) const {
  if (auto n = find(object, key)) return *n;
  fail(object, "missing field '" + std::string(key) + "' in " + owner);
}

std::vector<JsonNode> JsonFields::elements(const JsonNode& array, const char* expected) const {
  if (!array.value->is_array())
    fail(array, std::string("expected ") + expected + " for " + describe_pointer(array.pointer) +
                    ", got " + type_article(*array.value));
  std::vector<JsonNode> out;
  out.reserve(array.value->size());
  for (std::size_t i = 0; i < array.value->size(); ++i) {
    JsonNode n{&(*array.value)[i], array.pointer};
    append_pointer(n.pointer, i);
    out.push_back(std::move(n));
  }
  return out;
}

float JsonFields::number(const JsonNode& node) const {
  if (!node.value->is_number())
    fail(node, "expected a number for " + describe_pointer(node.pointer) + ", got " +
                   type_article(*node.value));
  // A double beyond float range (1e300) becomes inf here; 1e999 already failed to parse.
  const float f = static_cast<float>(node.value->get<double>());
  if (!std::isfinite(f)) fail(node, describe_pointer(node.pointer) + " is not finite");
  return f;
}

int JsonFields::integer(const JsonNode& node, int min, int max) const {
  const nlohmann::json& v = *node.value;
  const bool in_range = (v.is_number_unsigned() && v.get<std::uint64_t>() <= std::uint64_t(max) &&
                         std::int64_t(v.get<std::uint64_t>()) >= min) ||
                        (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() >= min &&
                         v.get<std::int64_t>() <= max);
  if (!in_range)
    fail(node, "expected an integer from " + std::to_string(min) + " to " + std::to_string(max) +
                   " for " + describe_pointer(node.pointer));
  return int(v.get<std::int64_t>());
}

std::uint32_t JsonFields::index(const JsonNode& node) const {
  const nlohmann::json& v = *node.value;
  if (!v.is_number_unsigned() || v.get<std::uint64_t>() > std::numeric_limits<std::uint32_t>::max())
    fail(node, "expected a non-negative integer index for " + describe_pointer(node.pointer));
  return std::uint32_t(v.get<std::uint64_t>());
}

std::string JsonFields::string(const JsonNode& node) const {
  if (!node.value->is_string())
    fail(node, "expected a string for " + describe_pointer(node.pointer) + ", got " +
                   type_article(*node.value));
  return node.value->get<std::string>();
}

Vec3 JsonFields::vec3(const JsonNode& node) const {
  const auto e = elements(node, "an array of 3 numbers");
  if (e.size() != 3)
    fail(node, "expected an array of 3 numbers for " + describe_pointer(node.pointer) + ", got " +
                   std::to_string(e.size()) + " elements");
  return {number(e[0]), number(e[1]), number(e[2])};
}

Color8 JsonFields::color(const JsonNode& node) const {
  const auto e = elements(node, "an array of 3 integers 0..255");
  if (e.size() != 3)
    fail(node, "expected an array of 3 integers 0..255 for " + describe_pointer(node.pointer) +
                   ", got " + std::to_string(e.size()) + " elements");
  return {std::uint8_t(integer(e[0], 0, 255)), std::uint8_t(integer(e[1], 0, 255)),
          std::uint8_t(integer(e[2], 0, 255))};
}

Mat3 JsonFields::mat3(const JsonNode& node) const {
  const auto rows = elements(node, "an array of 3 rows");
  if (rows.size() != 3)
    fail(node, "expected an array of 3 rows for " + describe_pointer(node.pointer) + ", got " +
                   std::to_string(rows.size()) + " elements");
  Mat3 m;
  for (int r = 0; r < 3; ++r) m.row[r] = vec3(rows[r]);
  return m;
}

}  // namespace facet::io
