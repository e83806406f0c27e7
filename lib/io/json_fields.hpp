// Typed reads of located JSON values for the scene loader. Each read either returns the
// value or throws a LocatedError whose message starts with "file:line:column: " and
// says what was expected, e.g. "scene.json:12:7: expected a number for 'intensity'".
// The exception never leaves facet_io: load_scene_file turns it into a Status.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "facet/scene.hpp"
#include "io/json_locations.hpp"

namespace facet::io {

struct LocatedError {
  StatusCode code;
  std::string message;
};

struct JsonNode {
  const nlohmann::json* value;
  std::string pointer;
};

class JsonFields {
 public:
  JsonFields(std::string file, std::string_view text, const nlohmann::json& root)
      : file_(std::move(file)), text_(text), root_(root) {}

  JsonNode root() const { return {&root_, ""}; }

  // "file:line:column" of the value at `pointer` (of its key when `at_key`), or of the
  // nearest enclosing value when it is missing. Re-reads the text: for messages only.
  std::string where(std::string_view pointer, bool at_key = false) const;

  [[noreturn]] void fail(const JsonNode& at, const std::string& message,
                         StatusCode code = StatusCode::parse_error) const;
  [[noreturn]] void fail_at_key(const JsonNode& at, const std::string& message) const;

  // Objects. `owner` names the object in messages ("light 2", "model 'cube'").
  void expect_object(const JsonNode& node) const;
  void check_keys(const JsonNode& object, std::initializer_list<std::string_view> allowed,
                  const std::string& owner) const;
  std::optional<JsonNode> find(const JsonNode& object, std::string_view key) const;
  JsonNode require(const JsonNode& object, std::string_view key, const std::string& owner) const;

  // Arrays: the elements of an array value (an error if it is not one).
  std::vector<JsonNode> elements(const JsonNode& array, const char* expected = "an array") const;

  float number(const JsonNode& node) const;                   // finite as a float
  int integer(const JsonNode& node, int min, int max) const;  // an integer in [min, max]
  std::uint32_t index(const JsonNode& node) const;            // a non-negative integer
  std::string string(const JsonNode& node) const;
  Vec3 vec3(const JsonNode& node) const;    // [x, y, z]
  Color8 color(const JsonNode& node) const; // [r, g, b], integers 0..255
  Mat3 mat3(const JsonNode& node) const;    // [[row], [row], [row]]

 private:
  std::string file_;
  std::string_view text_;
  const nlohmann::json& root_;
};

}  // namespace facet::io
