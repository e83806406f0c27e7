// The book's illumination equation (docs/design.md section 2) as reference::illuminate
// implements it, against values worked out by hand in the comments.
#include <doctest/doctest.h>

#include <cmath>

#include "reference/illumination.hpp"

using facet::LightType;
using facet::kMatte;
using facet::reference::CameraSpaceLights;
using facet::reference::illuminate;
using glm::dvec3;

namespace {

CameraSpaceLights ambient(double a) {
  CameraSpaceLights l;
  l.ambient = a;
  return l;
}

CameraSpaceLights with_light(double a, LightType type, double intensity, dvec3 vector) {
  CameraSpaceLights l = ambient(a);
  l.lights.push_back({type, intensity, vector});
  return l;
}

const dvec3 kOrigin{0, 0, 0};
const dvec3 kUp{0, 1, 0};

}  // namespace

TEST_CASE("ambient only: I = I_ambient whatever the normal, view or exponent") {
  const CameraSpaceLights lights = ambient(0.3);
  CHECK(illuminate(lights, {1, 2, 3}, kUp, {0, 0, -1}, kMatte) == doctest::Approx(0.3));
  CHECK(illuminate(lights, {1, 2, 3}, {0, 0, -1}, {5, 0, 0}, 500) == doctest::Approx(0.3));
}

TEST_CASE("diffuse from a point light: I_i <N, L> / (|N| |L|) with L = light - P") {
  // P = (1, 0, 0), light at (4, 4, 0): L = (3, 4, 0), |L| = 5, <N, L> = 4 -> 0.8.
  // I = 0.1 + 0.5 * 0.8 = 0.5.
  const CameraSpaceLights lights = with_light(0.1, LightType::point, 0.5, {4, 4, 0});
  CHECK(illuminate(lights, {1, 0, 0}, kUp, {0, 1, 0}, kMatte) == doctest::Approx(0.5));
  // The same light seen from P = (4, 0, 0): L = (0, 4, 0), straight above -> 0.1 + 0.5 = 0.6.
  CHECK(illuminate(lights, {4, 0, 0}, kUp, {0, 1, 0}, kMatte) == doctest::Approx(0.6));
}

TEST_CASE("diffuse from a directional light: L is the given vector, independent of P") {
  // L = (1, 1, 0): <N, L> / |L| = 1 / sqrt(2) = 0.7071068. I = 0.2 + 0.6 * 0.7071068 = 0.6242641.
  const CameraSpaceLights lights = with_light(0.2, LightType::directional, 0.6, {1, 1, 0});
  CHECK(illuminate(lights, kOrigin, kUp, {0, 1, 0}, kMatte) == doctest::Approx(0.6242641));
  CHECK(illuminate(lights, {-7, 3, 9}, kUp, {0, 1, 0}, kMatte) == doctest::Approx(0.6242641));
}

TEST_CASE("specular: I_i (<R, V> / (|R| |V|))^s with R = 2 N <N, L> - L; off for s = -1") {
  // N = (0, 1, 0), L = (1, 1, 0) directional: R = 2 (0, 1, 0) 1 - (1, 1, 0) = (-1, 1, 0).
  // V = (0, 3, 0): <R, V> = 3, |R| |V| = sqrt(2) * 3 -> cos = 0.7071068.
  const CameraSpaceLights lights = with_light(0, LightType::directional, 1.0, {1, 1, 0});
  const dvec3 view{0, 3, 0};
  // s = 2: 0.7071068^2 = 0.5; diffuse 0.7071068; total 1.2071068.
  CHECK(illuminate(lights, kOrigin, kUp, view, 2) == doctest::Approx(1.2071068));
  // s = 10: 0.5^5 = 0.03125; total 0.7383568.
  CHECK(illuminate(lights, kOrigin, kUp, view, 10) == doctest::Approx(0.7383568));
  // s = -1 (matte): diffuse only.
  CHECK(illuminate(lights, kOrigin, kUp, view, kMatte) == doctest::Approx(0.7071068));
  // Viewer along R: cos = 1, so the specular term is I_i for any s: 0.7071068 + 1.
  CHECK(illuminate(lights, kOrigin, kUp, {-2, 2, 0}, 500) == doctest::Approx(1.7071068));
  // Viewer on the other side of R: V = (1, 0.1, 0), <R, V> = -0.9 < 0 -> no specular term.
  CHECK(illuminate(lights, kOrigin, kUp, {1, 0.1, 0}, 2) == doctest::Approx(0.7071068));
}

TEST_CASE("specular from a point light uses L = light - P") {
  // P = (0, 0, 5), N = (0, 0, -1), point light at the camera (origin): L = (0, 0, -5),
  // V = -P = (0, 0, -5), R = 2 N 5 - L = (0, 0, -5): cos = 1. Diffuse 1, specular 1.
  // I = 0.2 + 0.6 * (1 + 1) = 1.4.
  const CameraSpaceLights lights = with_light(0.2, LightType::point, 0.6, kOrigin);
  CHECK(illuminate(lights, {0, 0, 5}, {0, 0, -1}, {0, 0, -5}, 50) == doctest::Approx(1.4));
  // Move P sideways to (3, 0, 4): L = V = (-3, 0, -4), |L| = 5, <N, L> = 4 -> diffuse 0.8;
  // R = 2 (0, 0, -1) 4 - (-3, 0, -4) = (3, 0, -4): <R, V> = -9 + 16 = 7, |R| |V| = 25 ->
  // cos = 0.28, 0.28^2 = 0.0784. I = 0.2 + 0.6 * (0.8 + 0.0784) = 0.72704.
  CHECK(illuminate(lights, {3, 0, 4}, {0, 0, -1}, {-3, 0, -4}, 2) == doctest::Approx(0.72704));
}

TEST_CASE("a light behind the surface adds nothing") {
  // Directional L = (0, -1, 0) under a surface facing +y: <N, L> = -1 -> no diffuse;
  // R = 2 N (-1) - L = (0, -1, 0), V = (0, 1, 0): <R, V> = -1 -> no specular.
  const CameraSpaceLights below = with_light(0.25, LightType::directional, 0.7, {0, -1, 0});
  CHECK(illuminate(below, kOrigin, kUp, {0, 1, 0}, 10) == doctest::Approx(0.25));
  // A point light under the surface, at (1, -3, 0), seen from above at V = (0, 2, 0):
  // L = (1, -3, 0), <N, L> = -3; R = (0, -6, 0) - (1, -3, 0) = (-1, -3, 0), <R, V> = -6.
  const CameraSpaceLights point_below = with_light(0.25, LightType::point, 0.7, {1, -3, 0});
  CHECK(illuminate(point_below, kOrigin, kUp, {0, 2, 0}, 10) == doctest::Approx(0.25));
  // Grazing light (<N, L> = 0) adds no diffuse either.
  const CameraSpaceLights grazing = with_light(0.25, LightType::directional, 0.7, {1, 0, 0});
  CHECK(illuminate(grazing, kOrigin, kUp, {0, 1, 0}, kMatte) == doctest::Approx(0.25));
}

TEST_CASE("the normal need not be unit length") {
  // Same as the s = 2 case above with N = (0, 5, 0): the equation divides by |N| and R is
  // built from the normalized N, so the result is again 1.2071068.
  const CameraSpaceLights lights = with_light(0, LightType::directional, 1.0, {1, 1, 0});
  CHECK(illuminate(lights, kOrigin, {0, 5, 0}, {0, 3, 0}, 2) == doctest::Approx(1.2071068));
  CHECK(illuminate(lights, kOrigin, {0, 0.01, 0}, {0, 3, 0}, 2) == doctest::Approx(1.2071068));
}

TEST_CASE("lights add up: ambient + point + directional") {
  // P = (0, 0, 0), N = (0, 1, 0), matte. Point 0.6 at (0, 2, 0): diffuse 1 -> 0.6.
  // Directional 0.2 toward (1, 1, 0): 0.2 / sqrt(2) = 0.1414214. Ambient 0.2.
  CameraSpaceLights lights = ambient(0.2);
  lights.lights.push_back({LightType::point, 0.6, {0, 2, 0}});
  lights.lights.push_back({LightType::directional, 0.2, {1, 1, 0}});
  CHECK(illuminate(lights, kOrigin, kUp, {0, 1, 0}, kMatte) == doctest::Approx(0.9414214));
}
