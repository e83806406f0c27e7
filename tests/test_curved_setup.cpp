// Curved frames' set-up in lanes (lib/geometry/curved_setup*, curved_lanes.hpp): every
// row's group kernel must give the scalar row's bits, lane by lane, for every result the
// geometry stage reads (the fit and patch outcomes and the curved fields always; the box
// and the patch block where the outcome is a patch). Triangles are random and adversarial:
// corners on spheres seen from outside and from inside, concave fits, noisy and creased
// normals, repeated corners, planes, corners behind the near plane and far off screen.
// And the outcomes themselves on cases whose answer is known.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include "facet/renderer.hpp"
#include "geometry/curved_lanes.hpp"
#include "geometry/curved_setup.hpp"
#include "kernels/kernels.hpp"

using namespace facet;
using namespace facet::pipeline;

namespace {

struct Rng {
  std::mt19937 gen{2026};
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(gen); }
};

void unit(double v[3]) {
  const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int a = 0; a < 3; ++a) v[a] /= l;
}

// Lane i: a triangle of kind `kind` (values rounded to float, as the stage stages them).
void fill(CurvedGroup& g, int i, int kind, Rng& rng) {
  double c[3] = {rng.uniform(-3, 3), rng.uniform(-2, 2), rng.uniform(2, 12)};
  double r = rng.uniform(0.2, 2.0);
  if (kind == 1) c[2] = rng.uniform(-0.5, 0.5), r = 3.0;  // the camera inside the sphere
  double dir[3] = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  unit(dir);
  const double spread = kind == 2 ? 1.2 : rng.uniform(0.02, 0.4);  // 2: wide (c near the plane)
  for (int k = 0; k < 3; ++k) {
    double u[3] = {dir[0] + spread * rng.uniform(-1, 1), dir[1] + spread * rng.uniform(-1, 1),
                   dir[2] + spread * rng.uniform(-1, 1)};
    unit(u);
    double n[3] = {u[0], u[1], u[2]};
    if (kind == 3) n[0] = -n[0], n[1] = -n[1], n[2] = -n[2];  // concave: normals toward c
    if (kind == 4) n[k % 3] += rng.uniform(-0.5, 0.5), unit(n);  // a crease
    if (kind == 5) n[0] += 1e-3 * rng.uniform(-1, 1), unit(n);  // noise within the residual
    if (kind == 6) n[0] = dir[0], n[1] = dir[1], n[2] = dir[2];  // a plane's normals
    double p[3] = {c[0] + r * u[0], c[1] + r * u[1], c[2] + r * u[2]};
    if (kind == 7) p[2] = rng.uniform(-2, 0.9);                   // behind the near plane
    if (kind == 8) p[0] *= 1e4;                                   // far beyond the guard band
    for (int a = 0; a < 3; ++a) {
      g.p[k][a][i] = double(float(p[a]));
      g.n[k][a][i] = double(float(n[a]));
    }
  }
  if (kind == 9)  // two corners equal: no triangle
    for (int a = 0; a < 3; ++a) g.p[1][a][i] = g.p[0][a][i], g.n[1][a][i] = g.n[0][a][i];
  g.front[i] = rng.pick(2) ? 1.0 : 0.0;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("every row's curved set-up gives the scalar row's bits") {
  Rng rng;
  int rows = 0, patches = 0, hidden = 0, off_screen = 0, outcomes[3] = {};
  for (int round = 0; round < 400; ++round) {
    CurvedGroup want;
    const int count = 1 + rng.pick(CurvedGroup::kSize);  // groups that end off lane boundaries
    for (int i = 0; i < CurvedGroup::kSize; ++i) fill(want, i, rng.pick(10), rng);
    const int width = 160 + rng.pick(800), height = 120 + rng.pick(600);
    CurvedGroup got = want;
    curved_setup_scalar(want, count, width, height);
    for (int i = 0; i < count; ++i) {
      ++outcomes[int(want.fit[i])];
      if (want.fit[i] != double(int(CurvedFit::sphere))) continue;
      patches += want.setup[i] == double(int(PatchSetup::patch));
      hidden += want.setup[i] == double(int(PatchSetup::hidden));
      off_screen += want.setup[i] == double(int(PatchSetup::off_screen));
    }
    for (Isa isa : {Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon}) {
      if (!isa_supported(isa)) continue;
      INFO(to_string(isa), ", round ", round);
      CurvedGroup g = got;
      kernels_for(isa).curved_setup(g, count, width, height);
      rows += round == 0;
      for (int i = 0; i < count; ++i) {
        INFO("lane ", i);
        REQUIRE(same_bits(g.fit[i], want.fit[i]));
        REQUIRE(same_bits(g.setup[i], want.setup[i]));
        for (int f = 0; f < ShadeStore::kCurvedFields; ++f) REQUIRE(same_bits(g.curved[f][i], want.curved[f][i]));
        if (want.fit[i] != double(int(CurvedFit::sphere)) || want.setup[i] != double(int(PatchSetup::patch))) continue;
        for (int b = 0; b < 4; ++b) REQUIRE(same_bits(g.box[b][i], want.box[b][i]));
        for (int f = 0; f < ShadeStore::kPatchMeshBox; ++f) REQUIRE(same_bits(g.block[f][i], want.block[f][i]));
      }
    }
  }
  MESSAGE(rows, " SIMD rows; fits ", outcomes[0], " sphere, ", outcomes[1], " planar, ", outcomes[2], " misfit; ",
          patches, " patches, ", hidden, " hidden, ", off_screen, " off screen");
  // Every outcome is exercised.
  CHECK(outcomes[0] > 100);
  CHECK(outcomes[1] > 100);
  CHECK(outcomes[2] > 100);
  CHECK(patches > 100);
  CHECK(hidden > 10);
  CHECK(off_screen > 10);
}

TEST_CASE("curved set-up outcomes on known cases") {
  using Lanes = CurvedLanes<ScalarLanes>;
  // Corners of the unit sphere at (0, 0, 5) near the point facing the camera, normals
  // outward: the sphere itself, a patch in front.
  const double c[3] = {0.0, 0.0, 5.0};
  double p[3][3], n[3][3];
  const double dirs[3][3] = {{0.1, 0.0, -1.0}, {-0.05, 0.09, -1.0}, {-0.05, -0.09, -1.0}};
  for (int k = 0; k < 3; ++k) {
    double u[3] = {dirs[k][0], dirs[k][1], dirs[k][2]};
    unit(u);
    for (int a = 0; a < 3; ++a) p[k][a] = c[a] + u[a], n[k][a] = u[a];
  }
  SphereLanes<ScalarLanes> s = Lanes::fit(p, n);
  REQUIRE(s.fit == double(int(CurvedFit::sphere)));
  CHECK(std::fabs(s.r - 1.0) < 1e-12);
  for (int a = 0; a < 3; ++a) CHECK(std::fabs(s.c[a] - c[a]) < 1e-12);
  PatchLanes<ScalarLanes> front = Lanes::patch(s, p, true, 600.0, 600.0);
  CHECK(front.setup == double(int(PatchSetup::patch)));
  CHECK(front.block[ShadeStore::kPatchQ] == doctest::Approx(24.0));
  // The patch holds the sphere's nearest point (0, 0, 4): its box holds the view's centre.
  CHECK(front.box[0] <= 300.0);
  CHECK(front.box[2] >= 299.0);
  CHECK(front.block[ShadeStore::kPatchMaxInvZ] >= 0.25);
  // The same corners facing away (the far side of the sphere): hidden.
  for (int k = 0; k < 3; ++k) p[k][2] = 2 * c[2] - p[k][2], n[k][2] = -n[k][2];
  s = Lanes::fit(p, n);
  REQUIRE(s.fit == double(int(CurvedFit::sphere)));
  CHECK(Lanes::patch(s, p, false, 600.0, 600.0).setup == double(int(PatchSetup::hidden)));
  // Normals that agree: planar.
  for (int k = 0; k < 3; ++k) n[k][0] = 0.0, n[k][1] = 0.0, n[k][2] = -1.0;
  CHECK(Lanes::fit(p, n).fit == double(int(CurvedFit::planar)));
  // One normal turned 30 degrees: a crease, misfit.
  n[0][0] = 0.5, n[0][2] = -std::sqrt(0.75);
  n[1][0] = -0.05, n[1][2] = -std::sqrt(1 - 0.0025);
  CHECK(Lanes::fit(p, n).fit == double(int(CurvedFit::misfit)));
}
