// Built-in scenes built once per (name, divs) and kept for the test program's lifetime:
// sphere(700) alone is 2.9M triangles, too slow to rebuild per test cell.
#pragma once

#include <doctest/doctest.h>

#include <map>
#include <string>
#include <string_view>
#include <utility>

#include "facet/builtin_scenes.hpp"

namespace facet::test {

inline constexpr std::string_view kFastPathScenes[] = {"spheres", "shading", "close-light"};

inline const Scene& builtin_scene(std::string_view name, int divs) {
  static std::map<std::pair<std::string, int>, Scene> cache;
  auto key = std::make_pair(std::string(name), divs);
  auto it = cache.find(key);
  if (it == cache.end()) {
    Scene s;
    const Status st = make_builtin_scene(name, divs, s);
    REQUIRE_MESSAGE(st.ok(), "make_builtin_scene(", name, ", ", divs, "): ", st.message);
    it = cache.emplace(std::move(key), std::move(s)).first;
  }
  return it->second;
}

}  // namespace facet::test
