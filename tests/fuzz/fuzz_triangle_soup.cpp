// libFuzzer target: raw scenes built straight from bytes (positions, normals, indices,
// instances, camera, lights, any float bit pattern), fed to facet::validate() and, when
// it accepts them, to the fast renderer (each ISA this CPU has) and the reference.
//
// validate() is the renderers' whole precondition (docs/design.md section 11): whatever it
// accepts must render without a crash, a sanitizer report or a hang.
#include <bit>
#include <cstdint>

#include "fuzz/fuzz_support.hpp"

namespace {

// Half the values are raw bit patterns (NaN, infinities, denormals, 1e38: what validation
// must sort out), half small multiples of 1/64 around the origin (what lands on screen).
float any_float(facet::fuzz::Bytes& in) {
  if (in.boolean()) return std::bit_cast<float>(in.integral<std::uint32_t>());
  return float(in.in_range<int>(-512, 512)) / 64.0f;
}

facet::Vec3 any_vec3(facet::fuzz::Bytes& in) {
  facet::Vec3 v;
  v.x = any_float(in);
  v.y = any_float(in);
  v.z = any_float(in);
  return v;
}

facet::Mat3 any_orientation(facet::fuzz::Bytes& in) {
  switch (in.in_range<int>(0, 2)) {
    case 0: return facet::Mat3{};
    case 1: return facet::rotation_y(in.in_range<int>(-360, 360));
    default: {
      facet::Mat3 m;
      for (facet::Vec3& row : m.row) row = any_vec3(in);
      return m;
    }
  }
}

// An index in [0, count]: in range, or now and then one past the end (validation's job).
std::uint32_t any_index(facet::fuzz::Bytes& in, std::size_t count) {
  return in.in_range<std::uint32_t>(0, std::uint32_t(count));
}

facet::Model any_model(facet::fuzz::Bytes& in) {
  facet::Model m;
  m.name = "soup";
  const int positions = in.in_range<int>(0, 48);
  for (int i = 0; i < positions; ++i) m.positions.push_back(any_vec3(in));
  const int normals = in.in_range<int>(0, 16);
  for (int i = 0; i < normals; ++i) m.normals.push_back(any_vec3(in));
  const int triangles = in.in_range<int>(0, 96);
  for (int t = 0; t < triangles; ++t) {
    facet::Triangle tri{};
    for (std::uint32_t& p : tri.position) p = any_index(in, m.positions.size());
    for (std::uint32_t& n : tri.normal) n = any_index(in, m.normals.size());
    tri.color = {in.integral<std::uint8_t>(), in.integral<std::uint8_t>(),
                 in.integral<std::uint8_t>()};
    m.triangles.push_back(tri);
  }
  if (in.in_range<int>(0, 15) != 15) facet::compute_bounds(m);
  else {  // bounds as given (validation must catch the non-finite ones)
    m.bounds_center = any_vec3(in);
    m.bounds_radius = any_float(in);
  }
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  facet::fuzz::Bytes in(data, size);
  facet::Scene scene;
  const std::uint8_t choice = in.integral<std::uint8_t>();
  scene.width = in.in_range<int>(1, facet::fuzz::kCanvas);
  scene.height = in.in_range<int>(1, facet::fuzz::kCanvas);
  const int models = in.in_range<int>(1, 2);
  for (int i = 0; i < models; ++i) scene.models.push_back(any_model(in));
  const int instances = in.in_range<int>(0, 3);
  for (int i = 0; i < instances; ++i) {
    facet::Instance instance;
    instance.model = any_index(in, scene.models.size());
    instance.position = in.boolean() ? facet::Vec3{0, 0, 3} : any_vec3(in);
    instance.orientation = any_orientation(in);
    instance.scale = in.boolean() ? 1.0f : any_float(in);
    instance.specular = in.boolean() ? facet::kMatte : any_float(in);
    scene.instances.push_back(instance);
  }
  if (in.boolean()) {
    scene.camera.position = any_vec3(in);
    scene.camera.orientation = any_orientation(in);
  }
  const int lights = in.in_range<int>(0, 4);
  for (int i = 0; i < lights; ++i) {
    facet::Light light;
    light.type = facet::LightType(in.in_range<int>(0, 3));  // 3: unknown, rejected
    light.intensity = in.boolean() ? 0.5f : any_float(in);
    light.vector = any_vec3(in);
    scene.lights.push_back(light);
  }
  facet::fuzz::render_both(scene, choice);
  return 0;
}
