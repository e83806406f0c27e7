// Kernel variants keyed on the frame (docs/design.md, "Kernel variants keyed on the frame"):
// each variant must give the general kernel's pixels bit for bit. Every built-in fast-path
// scene is drawn under lightings that reach every key of simd::kLightKeyTable (its own
// lights; without point lights; without directional lights; one point light alone; two
// point lights; ambient alone; each with its materials or all matte), in every mode, at
// the three keyed levels and every ISA this CPU has, once with RendererSettings::keyed_kernels
// and once without; color, 1/z and ids must be identical. The test also checks that the
// lightings reach every key, so that no variant goes untested. Sanitizer builds draw
// `spheres` only (every key is still reached: the lightings, not the scene, pick it).
#include <doctest/doctest.h>

#include <algorithm>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "facet/renderer.hpp"
#include "kernels/kernels.hpp"
#include "shading/light_key.hpp"
#include "support/build_flavor.hpp"
#include "support/describe.hpp"
#include "support/frame_buffers.hpp"
#include "support/scene_cache.hpp"

using namespace facet;

namespace {

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong, Shading::curved};
constexpr Isa kIsas[] = {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512};
constexpr ShadingQuality kQualities[] = {kQualityStandard, kQualityFastest, kQualityCoarse};

enum class Lights { own, no_points, no_directionals, one_point, two_points, two_points_only, ambient };
constexpr Lights kLightings[] = {Lights::own,        Lights::no_points,  Lights::no_directionals, Lights::one_point,
                                 Lights::two_points, Lights::two_points_only, Lights::ambient};

const char* name_of(Lights l) {
  switch (l) {
    case Lights::own: return "own lights";
    case Lights::no_points: return "no point lights";
    case Lights::no_directionals: return "no directional lights";
    case Lights::one_point: return "one point light";
    case Lights::two_points: return "two point lights and the directional ones";
    case Lights::two_points_only: return "two point lights";
    default: return "ambient only";
  }
}

Scene relit(const Scene& base, Lights l, bool matte) {
  Scene s = base;
  if (matte)
    for (Instance& in : s.instances) in.specular = kMatte;
  auto drop = [&](LightType t) {
    std::erase_if(s.lights, [t](const Light& light) { return light.type == t; });
  };
  switch (l) {
    case Lights::own: break;
    case Lights::no_points: drop(LightType::point); break;
    case Lights::no_directionals: drop(LightType::directional); break;
    case Lights::one_point:
    case Lights::two_points:
    case Lights::two_points_only:
      drop(LightType::point);
      if (l != Lights::two_points) drop(LightType::directional);
      s.lights.push_back({LightType::point, 0.5f, {2, 1, 0}});
      if (l != Lights::one_point) s.lights.push_back({LightType::point, 0.3f, {-3, 2, -1}});
      break;
    case Lights::ambient:
      drop(LightType::point);
      drop(LightType::directional);
      break;
  }
  return s;
}

simd::LightKey key_of(const Scene& s) {
  simd::LightSet set;
  bool any_specular = false;
  for (const Light& l : s.lights) {
    if (l.type == LightType::point) ++set.points;
    if (l.type == LightType::directional) ++set.directionals;
  }
  for (const Instance& in : s.instances) any_specular = any_specular || in.specular != kMatte;
  return simd::light_key_for(set, any_specular);
}

}  // namespace

TEST_CASE("every keyed kernel variant gives the general kernel's pixels") {
  std::set<int> keys_reached;
  for (Isa isa : kIsas) {
    if (!isa_supported(isa)) {
      MESSAGE("this CPU lacks ", to_string(isa), ": its variants are not checked");
      continue;
    }
    for (ShadingQuality q : kQualities) {
      std::unique_ptr<Renderer> keyed, general;
      RendererSettings settings;
      settings.max_width = 320;
      settings.max_height = 240;
      settings.threads = 1;
      settings.isa = isa;
      settings.quality = q;
      REQUIRE(Renderer::create(settings, keyed).ok());
      settings.keyed_kernels = false;
      REQUIRE(Renderer::create(settings, general).ok());
      for (std::string_view name : facet::test::kFastPathScenes) {
        if (facet::test::kSanitized && name != "spheres") continue;
        const Scene& base = facet::test::builtin_scene(name, 15);
        for (Lights l : kLightings)
          for (bool matte : {false, true}) {
            const Scene scene = relit(base, l, matte);
            keys_reached.insert(simd::light_key_index(key_of(scene)));
            for (Shading mode : kModes) {
              facet::test::FrameBuffers a(320, 240), b(320, 240);
              a.fill(0x5A, -7.0f, 0xDEADBEEF);
              b.fill(0x5A, -7.0f, 0xDEADBEEF);
              const Status sa = keyed->render(scene, mode, a.color_view(), a.depth_view(), a.id_view());
              const Status sb = general->render(scene, mode, b.color_view(), b.depth_view(), b.id_view());
              REQUIRE_MESSAGE(sa.ok(), facet::test::describe(sa));
              REQUIRE_MESSAGE(sb.ok(), facet::test::describe(sb));
              CHECK_MESSAGE(a.identical(b), name, ", ", name_of(l), matte ? ", matte" : "", ", ", to_string(mode), ", ",
                            to_string(q), ", ", to_string(isa), ": the keyed variant (key ",
                            simd::light_key_index(key_of(scene)), ") differs from the general kernel");
            }
          }
      }
    }
  }
  for (int k = 0; k < simd::kLightKeys; ++k) CHECK_MESSAGE(keys_reached.count(k) == 1, "no lighting reaches key ", k);
}

TEST_CASE("light keys: chosen from the light counts and the materials") {
  simd::LightSet set;
  CHECK(simd::light_key_for(set, true) == simd::LightKey{0, 0, false});  // ambient: nothing specular
  set.points = 1;
  CHECK(simd::light_key_for(set, true) == simd::LightKey{1, 0, true});
  CHECK(simd::light_key_for(set, false) == simd::LightKey{1, 0, false});
  set.points = 3;
  set.directionals = 2;
  CHECK(simd::light_key_for(set, true) == simd::kGeneralLightKey);
  CHECK(simd::light_key_index(simd::kGeneralLightKey) == 0);
  // Every key of the table has its own index; a key without a variant takes the general one.
  for (int k = 0; k < simd::kLightKeys; ++k) CHECK(simd::light_key_index(simd::kLightKeyTable[k]) == k);
  CHECK(simd::light_key_index(simd::LightKey{0, 0, true}) == 0);
  // Pass 2's variants are for Phong and curved; batch lighting's for any mode.
  CHECK(pipeline::ShadeKernels::tile_index(Shading::gouraud, simd::LightKey{1, 0, true}, true) == 0);
  CHECK(pipeline::ShadeKernels::tile_index(Shading::phong, simd::LightKey{1, 0, true}, false) == 0);
  CHECK(pipeline::ShadeKernels::tile_index(Shading::phong, simd::LightKey{1, 0, true}, true) != 0);
  CHECK(pipeline::ShadeKernels::tile_index(Shading::curved, simd::LightKey{1, 0, true}, true) != 0);
  CHECK(pipeline::ShadeKernels::light_batch_index(simd::LightKey{1, 0, true}, true) != 0);
}

TEST_CASE("only the keyed levels have variants of their own") {
  const pipeline::IsaKernels& row = pipeline::kernels_for(Isa::scalar);
  for (int k = 1; k < simd::kLightKeys; ++k) {
    CHECK((row.at(kQualityStandard).shade[std::size_t(k)] != row.at(kQualityStandard).shade[0]));
    CHECK((row.at(kQualityFastest).tile[std::size_t(k)] != row.at(kQualityFastest).tile[0]));
    CHECK((row.at(kQualityCoarse).tile[std::size_t(k)] != row.at(kQualityCoarse).tile[0]));
    CHECK((row.at(kQualityExact).shade[std::size_t(k)] == row.at(kQualityExact).shade[0]));
    CHECK((row.at(kQualityFast).light_batch[std::size_t(k)] == row.at(kQualityFast).light_batch[0]));
  }
}
