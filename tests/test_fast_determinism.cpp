// The fast path's determinism and limits (docs/design.md sections 10 and 12):
//   - color, 1/z and ids are bit-identical for 1, 2, 3 and 8 threads, on every run, and for
//     any bin budget (a budget that forces many flushes on sphere(700) against a big one);
//   - a view larger than the renderer's capacity is refused and nothing is written;
//   - framebuffers above kMaxFramebufferSize are refused at create();
//   - a forced ISA the CPU lacks is refused; every supported ISA is deterministic too;
//   - reserve() between frames changes the capacity.
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "support/tasking_flavor.hpp"
#if FACET_HAS_ONETBB
#include <tbb/global_control.h>
#include <tbb/info.h>
#endif

#include "facet/renderer.hpp"
#include "support/build_flavor.hpp"
#include "support/caller_pools.hpp"
#include "support/describe.hpp"
#include "support/frame_buffers.hpp"
#include "support/scene_cache.hpp"

using namespace facet;
using facet::test::describe;
using facet::test::FrameBuffers;
using facet::test::name;

namespace {

// A renderer runs no more threads than oneTBB lets the process run, by default its cores
// (Renderer::threads()): the limit is raised here so that 3 and 8 threads really run on a
// smaller machine too (oversubscribed), as they would on a bigger one.
#if FACET_HAS_ONETBB
const tbb::global_control kAllowEightThreads{tbb::global_control::max_allowed_parallelism,
                                             std::size_t(std::max(8, tbb::info::default_concurrency()))};
#endif

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong, Shading::curved};

RendererSettings settings_for(int max_width, int max_height, int threads) {
  RendererSettings s;
  s.max_width = max_width;
  s.max_height = max_height;
  s.threads = threads;
  return s;
}

std::unique_ptr<Renderer> make_renderer(const RendererSettings& settings) {
  std::unique_ptr<Renderer> r;
  const Status st = Renderer::create(settings, r);
  REQUIRE_MESSAGE(st.ok(), "Renderer::create(", settings.max_width, "x", settings.max_height, ", threads ",
                  settings.threads, ", budget ", settings.bin_budget_bytes, ", isa ", name(settings.isa),
                  "): ", describe(st));
  REQUIRE(r != nullptr);
  return r;
}

// Renders color, 1/z and ids into buffers pre-filled with a pattern, so that a pixel the
// renderer forgets to write cannot pass for a cleared one.
FrameBuffers render_frame(Renderer& r, const Scene& scene, Shading mode, int width, int height,
                          FrameStats* stats = nullptr) {
  FrameBuffers fb(width, height);
  fb.fill(0x5A, -7.0f, 0xDEADBEEF);
  const Status st = r.render(scene, mode, fb.color_view(), fb.depth_view(), fb.id_view(), stats);
  REQUIRE_MESSAGE(st.ok(), "render(", scene.name, ", ", name(mode), ", ", width, "x", height, "): ", describe(st));
  return fb;
}

}  // namespace

TEST_CASE("output is bit-identical for 1, 2, 3 and 8 threads and on every run") {
  const int threads_list[] = {1, 2, 3, 8};
  std::vector<std::unique_ptr<Renderer>> renderers;
  for (int t : threads_list) {
    renderers.push_back(make_renderer(settings_for(600, 600, t)));
    CHECK(renderers.back()->threads() == facet::test::threads_run(t));
  }

  std::vector<std::string_view> scene_names(std::begin(facet::test::kFastPathScenes),
                                            std::end(facet::test::kFastPathScenes));
  // Sanitizer builds (CI) run ~20x slower: one scene still crosses every thread count.
  if (facet::test::kSanitized) scene_names = {"spheres"};
  for (std::string_view scene_name : scene_names) {
    const Scene& scene = facet::test::builtin_scene(scene_name, 15);
    for (Shading mode : kModes) {
      INFO(std::string(scene_name), " ", name(mode));
      const FrameBuffers first = render_frame(*renderers[0], scene, mode, 600, 600);
      std::size_t covered = 0;
      for (std::size_t i = 0; i < first.ids.size(); ++i) covered += first.ids[i] != 0;
      CHECK(covered > 0);  // identical blank images would prove nothing
      for (std::size_t k = 0; k < renderers.size(); ++k) {
        INFO("threads ", threads_list[k]);
        // Two runs per renderer: the second frame reuses warm buffers and must not differ.
        for (int run = 0; run < 2; ++run) {
          INFO("run ", run);
          const FrameBuffers again = render_frame(*renderers[k], scene, mode, 600, 600);
          CHECK_MESSAGE(again.identical(first), again.differing_pixels(first), " pixels differ from threads 1");
        }
      }
    }
  }
}

TEST_CASE("output is bit-identical for every tasking: oneTBB, std::threads and caller pools") {
  struct Case {
    const char* name;
    facet::Tasking tasking;
    facet::CallerPool pool;
  };
  std::vector<Case> cases = {
      {"caller, serial", facet::Tasking::caller, facet::testing::serial_pool()},
      {"caller, a thread per job", facet::Tasking::caller, facet::testing::thread_per_job_pool()},
      {"caller, runs no job", facet::Tasking::caller, facet::testing::no_jobs_pool()},
      {"none", facet::Tasking::none, {}}};
  if (facet::test::kHasThreads) cases.push_back({"std_threads", facet::Tasking::std_threads, {}});
  // The one-thread images once; sanitizer builds (3-10x slower) check the spheres scene only.
  const std::unique_ptr<Renderer> one = make_renderer(settings_for(600, 600, 1));
  std::vector<std::string_view> scene_names(std::begin(facet::test::kFastPathScenes),
                                            std::end(facet::test::kFastPathScenes));
  if (facet::test::kSanitized) scene_names = {"spheres"};
  std::vector<FrameBuffers> firsts;
  for (std::string_view scene_name : scene_names)
    for (Shading mode : kModes)
      firsts.push_back(render_frame(*one, facet::test::builtin_scene(scene_name, 15), mode, 600, 600));
  for (const Case& c : cases)
    for (int threads : {2, 3}) {
      RendererSettings s = settings_for(600, 600, threads);
      s.tasking = c.tasking;
      s.caller_pool = c.pool;
      const std::unique_ptr<Renderer> r = make_renderer(s);
      CHECK(r->threads() == (c.tasking == facet::Tasking::none ? 1 : threads));
      std::size_t k = 0;
      for (std::string_view scene_name : scene_names) {
        const Scene& scene = facet::test::builtin_scene(scene_name, 15);
        for (Shading mode : kModes) {
          INFO(c.name, ", threads ", threads, ", ", std::string(scene_name), " ", name(mode));
          const FrameBuffers& first = firsts[k++];
          const FrameBuffers got = render_frame(*r, scene, mode, 600, 600);
          CHECK_MESSAGE(got.identical(first), got.differing_pixels(first), " pixels differ from threads 1");
        }
      }
    }
}

TEST_CASE("tasking settings are checked, and a renderer reports the tasking it runs") {
  RendererSettings s = settings_for(64, 64, 2);
  s.tasking = facet::Tasking::caller;  // without caller_pool.run
  std::unique_ptr<Renderer> r;
  Status st = Renderer::create(s, r);
  CHECK(st.code == facet::StatusCode::invalid_argument);
  CHECK(st.message.find("caller_pool.run") != std::string::npos);
  s.tasking = facet::Tasking(200);
  CHECK(Renderer::create(s, r).code == facet::StatusCode::invalid_argument);
  s.tasking = facet::Tasking(int(facet::Tasking::none) + 1);
  CHECK(Renderer::create(s, r).code == facet::StatusCode::invalid_argument);
  // none: one thread, whatever `threads` asks, in every build.
  s.tasking = facet::Tasking::none;
  REQUIRE(Renderer::create(s, r).ok());
  CHECK(r->tasking() == facet::Tasking::none);
  CHECK(r->threads() == 1);
  s.tasking = facet::Tasking::std_threads;
  if (facet::test::kHasThreads) {
    REQUIRE(Renderer::create(s, r).ok());
    CHECK(r->tasking() == facet::Tasking::std_threads);
  } else {  // FACET_TASKING=none: refused, never started
    std::unique_ptr<Renderer> refused;
    st = Renderer::create(s, refused);
    CHECK(st.code == facet::StatusCode::unsupported);
    CHECK(st.message.find("FACET_TASKING") != std::string::npos);
    CHECK(refused == nullptr);
  }
  if (!facet::test::kHasOneTbb) {
    s.tasking = facet::Tasking::onetbb;
    std::unique_ptr<Renderer> refused;
    st = Renderer::create(s, refused);
    CHECK(st.code == facet::StatusCode::unsupported);
    CHECK(st.message.find("oneTBB") != std::string::npos);
  }
  s.tasking = facet::Tasking::automatic;
  REQUIRE(r->reserve(s).ok());  // a new pool for a new tasking
#if defined(__SANITIZE_THREAD__)  // oneTBB is replaced by std::threads under TSan
  CHECK(r->tasking() == facet::Tasking::std_threads);
#else
  CHECK(r->tasking() == (facet::test::kHasOneTbb    ? facet::Tasking::onetbb
                         : facet::test::kHasThreads ? facet::Tasking::std_threads
                                                    : facet::Tasking::none));
#endif
  CHECK(r->threads() == facet::test::threads_run(2));
  CHECK(std::string(facet::to_string(facet::Tasking::caller)) == "caller");
  CHECK(std::string(facet::to_string(facet::Tasking::none)) == "none");
}

TEST_CASE("a bin budget that forces many flushes gives exactly the pixels of a big budget") {
  // Release: sphere(700), 2.9M triangles, the speed matrix's largest. Sanitizer builds (3-10x slower):
  // sphere(150) with a budget small enough to still flush many times. The test prints the flush
  // counts (earlier ones: docs/performance.md, "Flushes").
  const int divs = facet::test::kSanitized ? 150 : 700;
  const std::size_t small_budget = facet::test::kSanitized ? (std::size_t(256) << 10) : (std::size_t(1) << 20);
  const std::size_t big_budget = facet::test::kSanitized ? (std::size_t(64) << 20) : (std::size_t(1) << 30);
  if (facet::test::kSanitized) MESSAGE("sanitizer build: sphere(150) instead of sphere(700)");
  const Scene& scene = facet::test::builtin_scene("spheres", divs);

  RendererSettings small = settings_for(600, 600, 2);
  small.bin_budget_bytes = small_budget;
  RendererSettings big = settings_for(600, 600, 2);
  big.bin_budget_bytes = big_budget;
  auto small_r = make_renderer(small);
  auto big_r = make_renderer(big);

  // Curved: sphere patches test their depth against earlier flushes' like any record.
  for (Shading mode : {Shading::flat, Shading::phong, Shading::curved}) {
    INFO("spheres divs ", divs, " ", name(mode));
    FrameStats small_stats, big_stats;
    const auto t0 = std::chrono::steady_clock::now();
    const FrameBuffers a = render_frame(*small_r, scene, mode, 600, 600, &small_stats);
    const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const FrameBuffers b = render_frame(*big_r, scene, mode, 600, 600, &big_stats);
    MESSAGE("spheres divs ", divs, " ", name(mode), ": budget ", small_budget, " B -> ", small_stats.flushes,
            " flushes, budget ", big_budget, " B -> ", big_stats.flushes, " flushes; triangles binned ",
            small_stats.triangles_binned, " / ", big_stats.triangles_binned, ", fragments shaded ",
            small_stats.fragments_shaded, " / ", big_stats.fragments_shaded);
    CHECK(small_stats.flushes > 10);
    CHECK(small_stats.flushes > big_stats.flushes);
    // The stage split counts each flush's tile pass once, in tile_ms: the stages, timed
    // inside render(), add up to no more than the call around it.
    CHECK(small_stats.geometry_ms + small_stats.binning_ms + small_stats.tile_ms + small_stats.resolve_ms <= wall_ms);
    CHECK(small_stats.triangles_binned == big_stats.triangles_binned);
    // A pixel shaded in one flush may be covered by a closer triangle in a later one, so
    // flushing may shade more fragments, never fewer; the pixels must still be identical.
    CHECK(small_stats.fragments_shaded >= big_stats.fragments_shaded);
    CHECK_MESSAGE(a.identical(b), a.differing_pixels(b), " pixels differ");
  }
}

TEST_CASE("the store is laid out per mode: modes in turn on one renderer, flat holding the most") {
  // A budget that flushes sphere(150) at 600x600 in every mode; one renderer renders the
  // modes in turn (its store re-laid out each time) and must match a renderer with a big
  // budget. Flat records are the smallest (88 B against Gouraud's 108 and Phong's 140), so
  // the same budget holds more of them: fewer flushes, one triangle at a time binned alike.
  const Scene& scene = facet::test::builtin_scene("spheres", 150);
  RendererSettings small = settings_for(600, 600, 2);
  small.bin_budget_bytes = std::size_t(512) << 10;
  auto small_r = make_renderer(small);
  auto big_r = make_renderer(settings_for(600, 600, 2));
  std::uint64_t flushes[3] = {};
  for (int round = 0; round < 2; ++round) {
    for (int k : {2, 0, 1}) {  // Phong first, so each later mode re-lays the store out
      const Shading mode = kModes[k];
      INFO(name(mode), " round ", round);
      FrameStats stats;
      const FrameBuffers a = render_frame(*small_r, scene, mode, 600, 600, &stats);
      const FrameBuffers b = render_frame(*big_r, scene, mode, 600, 600);
      CHECK_MESSAGE(a.identical(b), a.differing_pixels(b), " pixels differ");
      flushes[k] = stats.flushes;
    }
  }
  MESSAGE("sphere(150) 600x600, 512 KiB: flushes flat ", flushes[0], ", Gouraud ", flushes[1], ", Phong ", flushes[2]);
  CHECK(flushes[2] > 2);
  CHECK(flushes[0] < flushes[1]);
  CHECK(flushes[1] < flushes[2]);
}

// Small triangles first, then triangles covering the whole view: the first chunks of a
// wave bin within the pool, a later one finds it dry.
Scene small_then_huge_triangles() {
  Scene scene;
  scene.name = "small-then-huge";
  Model m;
  m.name = "layers";
  m.normals.push_back({0, 0, -1});
  auto add = [&](float cx, float cy, float z, float half, std::uint8_t shade) {
    const std::uint32_t p = std::uint32_t(m.positions.size());
    m.positions.push_back({cx - half, cy - half, z});
    m.positions.push_back({cx, cy + half, z});
    m.positions.push_back({cx + half, cy - half, z});
    m.triangles.push_back({{p, p + 1, p + 2}, {0, 0, 0}, {shade, std::uint8_t(255 - shade), 128}});
  };
  for (int k = 0; k < 1200; ++k)  // ~4 px each at 2160 rows, scattered over the view
    add(-1.5f + 3.0f * float(k % 40) / 40.0f, -0.8f + 1.6f * float(k / 40) / 30.0f, 5.0f - 0.0001f * float(k), 0.01f,
        std::uint8_t(k * 7));
  for (int k = 0; k < 400; ++k)  // each covers every tile; nearer ones win
    add(0.0f, 0.0f, 6.0f - 0.001f * float(k), 20.0f, std::uint8_t(k * 13));
  compute_bounds(m);
  scene.models.push_back(std::move(m));
  scene.instances.push_back(facet::Instance{});
  scene.instances.back().specular = 50;
  scene.lights.push_back({facet::LightType::ambient, 0.2f, {}});
  scene.lights.push_back({facet::LightType::point, 0.8f, {1, 1, 0}});
  return scene;
}

TEST_CASE("a bin pool that runs dry while chunks bin in parallel gives the pixels of a big budget") {
  // Geometry chunks bin their own records into local chains in parallel; when the shared
  // block pool runs dry mid-wave the renderer splices what was binned, flushes, and bins
  // the rest of the wave serially (the dry chunk's remaining records, then every later
  // chunk's). At 3840x2160 (2040 tiles) a 1 MiB budget holds 2041 blocks, at 1920x1080
  // (510 tiles, sanitizer builds) 512 KiB holds 511: ~62 whole-view triangles fill either.
  const int width = facet::test::kSanitized ? 1920 : 3840, height = facet::test::kSanitized ? 1080 : 2160;
  const std::size_t budget = facet::test::kSanitized ? std::size_t(512) << 10 : std::size_t(1) << 20;
  const Scene scene = small_then_huge_triangles();
  REQUIRE(facet::validate(scene).ok());
  RendererSettings big = settings_for(width, height, 1);
  auto big_r = make_renderer(big);
  FrameStats big_stats;
  const FrameBuffers reference = render_frame(*big_r, scene, Shading::phong, width, height, &big_stats);
  CHECK(big_stats.flushes == 0);
  for (int threads : {1, 2, 3, 8}) {
    RendererSettings s = settings_for(width, height, threads);
    s.bin_budget_bytes = budget;
    auto r = make_renderer(s);
    for (int run = 0; run < 2; ++run) {
      FrameStats stats;
      const FrameBuffers fb = render_frame(*r, scene, Shading::phong, width, height, &stats);
      INFO("threads ", threads, " run ", run, ": ", stats.flushes, " flushes");
      CHECK(stats.flushes > 5);
      CHECK(stats.triangles_binned == big_stats.triangles_binned);
      CHECK_MESSAGE(fb.identical(reference), fb.differing_pixels(reference), " pixels differ");
    }
  }
}

// Instances of walls that cross the near plane, each triangle with one corner behind it
// and two in front, so that clipping makes it a quad, two records: a chunk at its worst
// case plans for one such triangle only, so with a small budget chunks stop early (out of
// store) and the frame resumes in the middle of a wave. Waves take chunks from several
// instances, so the resume point can be in any of them; between the visible instances are
// instances culled whole (behind the camera).
Scene clipped_instances() {
  Scene scene;
  scene.name = "clipped-instances";
  Model wall;
  wall.name = "near-walls";
  wall.normals.push_back({-1, 0, 0});
  for (int k = 0; k < 60; ++k) {
    const std::uint32_t p = std::uint32_t(wall.positions.size());
    const float x = 0.3f + 0.0025f * float(k), y = -0.2f + 0.0065f * float(k);
    wall.positions.push_back({x, y, 0.5f});          // behind the near plane z = 1
    wall.positions.push_back({x, y + 0.3f, 3.0f});
    wall.positions.push_back({x, y - 0.3f, 3.0f});
    // Facing the camera, which sees the wall's -x side (design.md section 1).
    wall.triangles.push_back({{p, p + 2, p + 1}, {0, 0, 0}, {std::uint8_t(k * 7), std::uint8_t(255 - k), 90}});
  }
  compute_bounds(wall);
  Model speck;
  speck.name = "speck";
  speck.normals.push_back({0, 0, -1});
  speck.positions = {{-0.1f, -0.1f, 0.0f}, {0.0f, 0.1f, 0.0f}, {0.1f, -0.1f, 0.0f}};
  speck.triangles.push_back({{0, 1, 2}, {0, 0, 0}, {255, 255, 255}});
  compute_bounds(speck);
  scene.models.push_back(std::move(wall));
  scene.models.push_back(std::move(speck));
  for (int i = 0; i < 25; ++i) {
    facet::Instance in;
    if (i % 2 == 1) {  // behind the camera: culled whole
      in.model = 1;
      in.position = {0.0f, 0.0f, -10.0f};
    } else {
      in.position = {-0.004f * float(i), 0.002f * float(i), 0.0f};
    }
    in.specular = 50;
    scene.instances.push_back(in);
  }
  scene.lights.push_back({facet::LightType::ambient, 0.2f, {}});
  scene.lights.push_back({facet::LightType::point, 0.8f, {0, 0, 1}});
  return scene;
}

TEST_CASE("chunks that stop early resume at the right instance: the pixels and counts of a big budget") {
  const Scene scene = clipped_instances();
  REQUIRE(facet::validate(scene).ok());
  auto big_r = make_renderer(settings_for(600, 600, 1));
  FrameStats big_stats;
  const FrameBuffers reference = render_frame(*big_r, scene, Shading::gouraud, 600, 600, &big_stats);
  CHECK(big_stats.instances_culled == 12);
  CHECK(big_stats.triangles_in == 13 * 60);
  CHECK(big_stats.triangles_binned == 2 * big_stats.triangles_in);  // each triangle two records
  for (int threads : {1, 2, 3}) {
    RendererSettings s = settings_for(600, 600, threads);
    s.bin_budget_bytes = std::size_t(96) << 10;
    auto r = make_renderer(s);
    FrameStats stats;
    const FrameBuffers fb = render_frame(*r, scene, Shading::gouraud, 600, 600, &stats);
    INFO("threads ", threads, ": ", stats.flushes, " flushes");
    CHECK(stats.flushes > 3);
    CHECK(stats.instances_culled == big_stats.instances_culled);
    CHECK(stats.triangles_in == big_stats.triangles_in);
    CHECK(stats.triangles_culled == big_stats.triangles_culled);
    CHECK(stats.triangles_binned == big_stats.triangles_binned);
    CHECK_MESSAGE(fb.identical(reference), fb.differing_pixels(reference), " pixels differ");
  }
}

TEST_CASE("a view larger than the capacity is refused and nothing is written") {
  auto r = make_renderer(settings_for(600, 400, 2));
  const Scene& scene = facet::test::builtin_scene("spheres", 15);
  for (auto [w, h] : {std::pair{601, 400}, std::pair{600, 401}, std::pair{1920, 1080}}) {
    INFO(w, "x", h, " into a 600x400 renderer");
    FrameBuffers fb(w, h);
    fb.fill(0x5A, -7.0f, 0xDEADBEEF);
    const FrameBuffers before = fb;
    const Status st = r->render(scene, Shading::phong, fb.color_view(), fb.depth_view(), fb.id_view());
    CHECK(st.code == StatusCode::capacity_exceeded);
    INFO("message: ", st.message);
    // The message names the capacity the view exceeded.
    CHECK((st.message.find("600") != std::string::npos && st.message.find("400") != std::string::npos));
    CHECK(fb.identical(before));
  }
  // The renderer is still usable after a refused frame.
  const FrameBuffers ok = render_frame(*r, scene, Shading::phong, 600, 400);
  CHECK(ok.ids != std::vector<std::uint32_t>(ok.ids.size(), 0xDEADBEEF));
}

TEST_CASE("framebuffers above kMaxFramebufferSize are refused at create()") {
  for (auto [w, h] : {std::pair{kMaxFramebufferSize + 1, 600}, std::pair{600, kMaxFramebufferSize + 1},
                      std::pair{0, 600}, std::pair{600, -1}}) {
    INFO(w, "x", h);
    std::unique_ptr<Renderer> r;
    const Status st = Renderer::create(settings_for(w, h, 1), r);
    CHECK(st.code == StatusCode::invalid_argument);
    CHECK(!st.message.empty());
    CHECK(r == nullptr);
  }
  // And at reserve(), which leaves the renderer as it was.
  auto r = make_renderer(settings_for(600, 600, 1));
  CHECK(r->reserve(settings_for(kMaxFramebufferSize + 1, 600, 1)).code == StatusCode::invalid_argument);
  CHECK(r->settings().max_width == 600);
  const FrameBuffers fb = render_frame(*r, facet::test::builtin_scene("spheres", 15), Shading::flat, 600, 600);
  CHECK(fb.ids != std::vector<std::uint32_t>(fb.ids.size(), 0xDEADBEEF));
}

TEST_CASE("ISA: automatic and scalar always exist; a forced ISA the CPU lacks is unsupported") {
  CHECK(isa_supported(Isa::automatic));
  CHECK(isa_supported(Isa::scalar));
  int lacking = 0;
  for (Isa isa : {Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon}) {
    RendererSettings s = settings_for(600, 600, 1);
    s.isa = isa;
    std::unique_ptr<Renderer> r;
    const Status st = Renderer::create(s, r);
    INFO("isa ", name(isa), ": ", describe(st));
    if (isa_supported(isa)) {
      CHECK(st.ok());
      if (r) CHECK(r->isa() == isa);
    } else {
      ++lacking;
      CHECK(st.code == StatusCode::unsupported);
      CHECK(r == nullptr);
    }
  }
  if (lacking == 0) MESSAGE("this CPU supports every ISA: the 'unsupported' path is not exercised here");
  // automatic picks the best one the CPU has.
  auto best = make_renderer(settings_for(600, 600, 1));
  Isa expected = Isa::scalar;
  for (Isa isa : {Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon})
    if (isa_supported(isa)) expected = isa;
  CHECK(best->isa() == expected);
  MESSAGE("automatic ISA on this CPU: ", name(best->isa()));
}

TEST_CASE("every supported ISA is deterministic across thread counts") {
  const Scene& scene = facet::test::builtin_scene("shading", 15);
  for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon}) {
    if (!isa_supported(isa)) continue;
    RendererSettings one = settings_for(600, 600, 1), two = settings_for(600, 600, 2);
    one.isa = two.isa = isa;
    auto r1 = make_renderer(one);
    auto r2 = make_renderer(two);
    for (Shading mode : kModes) {
      INFO("isa ", name(isa), " ", name(mode));
      const FrameBuffers a = render_frame(*r1, scene, mode, 600, 600);
      const FrameBuffers b = render_frame(*r2, scene, mode, 600, 600);
      CHECK_MESSAGE(a.identical(b), a.differing_pixels(b), " pixels differ");
    }
  }
}

TEST_CASE("reserve() between frames changes the capacity") {
  const Scene& scene = facet::test::builtin_scene("spheres", 15);
  auto r = make_renderer(settings_for(600, 600, 2));
  const FrameBuffers small_before = render_frame(*r, scene, Shading::phong, 600, 600);
  {
    FrameBuffers big(1920, 1080);
    CHECK(r->render(scene, Shading::phong, big.color_view()).code == StatusCode::capacity_exceeded);
  }

  REQUIRE_MESSAGE(r->reserve(settings_for(1920, 1080, 2)).ok(), "reserve to 1920x1080");
  CHECK(r->settings().max_width == 1920);
  CHECK(r->settings().max_height == 1080);
  const FrameBuffers big = render_frame(*r, scene, Shading::phong, 1920, 1080);
  auto fresh = make_renderer(settings_for(1920, 1080, 2));
  const FrameBuffers big_fresh = render_frame(*fresh, scene, Shading::phong, 1920, 1080);
  CHECK_MESSAGE(big.identical(big_fresh), big.differing_pixels(big_fresh),
                " pixels differ from a renderer created at 1920x1080");
  // Smaller views still work after growing.
  const FrameBuffers small_after = render_frame(*r, scene, Shading::phong, 600, 600);
  CHECK(small_after.identical(small_before));

  // Shrinking (and changing the thread count) works too, and the old capacity is gone.
  REQUIRE_MESSAGE(r->reserve(settings_for(600, 600, 1)).ok(), "reserve back to 600x600");
  CHECK(r->render(scene, Shading::phong, FrameBuffers(1920, 1080).color_view()).code ==
        StatusCode::capacity_exceeded);
  const FrameBuffers small_again = render_frame(*r, scene, Shading::phong, 600, 600);
  CHECK(small_again.identical(small_before));
}

TEST_CASE("every shading quality setting is deterministic across thread counts and is applied") {
  const Scene& scene = facet::test::builtin_scene("spheres", 15);
  std::vector<ShadingQuality> qualities;
  for (SpecularPow p : {SpecularPow::exact, SpecularPow::polynomial, SpecularPow::fast})
    for (InvSqrt q : {InvSqrt::exact, InvSqrt::newton, InvSqrt::estimate}) qualities.push_back({p, q});
  qualities.push_back(kQualityFastest);  // the one setting with Recip::estimate
  // Sanitizer builds (CI): the named levels only, which hold every kernel variant there is.
  if (facet::test::kSanitized) qualities = {kQualityExact, kQualityStandard, kQualityFast, kQualityFastest};
  {
    for (const ShadingQuality& quality : qualities) {
      RendererSettings one = settings_for(600, 600, 1), three = settings_for(600, 600, 3);
      one.quality = three.quality = quality;
      auto r1 = make_renderer(one);
      auto r3 = make_renderer(three);
      auto standard = make_renderer(settings_for(600, 600, 2));
      for (Shading mode : kModes) {
        INFO("quality ", to_string(quality), " ", name(mode));
        const FrameBuffers a = render_frame(*r1, scene, mode, 600, 600);
        const FrameBuffers b = render_frame(*r3, scene, mode, 600, 600);
        CHECK_MESSAGE(a.identical(b), a.differing_pixels(b), " pixels differ between 1 and 3 threads");
        CHECK(render_frame(*r3, scene, mode, 600, 600).identical(b));  // and on every run
        // The cheap levels really run other kernels: Phong's highlights move.
        if (mode == Shading::phong && (quality == kQualityFast || quality == kQualityFastest))
          CHECK(!a.identical(render_frame(*standard, scene, mode, 600, 600)));
      }
    }
  }
}

TEST_CASE("reserve() switches the shading quality; a quality outside its enums is refused") {
  const Scene& scene = facet::test::builtin_scene("spheres", 15);
  auto r = make_renderer(settings_for(600, 600, 2));
  RendererSettings fastest = settings_for(600, 600, 2);
  fastest.quality = kQualityFastest;
  REQUIRE(r->reserve(fastest).ok());
  CHECK(r->settings().quality == kQualityFastest);
  auto fresh = make_renderer(fastest);
  CHECK(render_frame(*r, scene, Shading::phong, 600, 600)
            .identical(render_frame(*fresh, scene, Shading::phong, 600, 600)));

  RendererSettings bad = settings_for(600, 600, 2);
  bad.quality.pow = SpecularPow(7);
  std::unique_ptr<Renderer> none;
  const Status st = Renderer::create(bad, none);
  CHECK(st.code == StatusCode::invalid_argument);
  CHECK(st.message.find("quality") != std::string::npos);
  CHECK(none == nullptr);
  CHECK(r->reserve(bad).code == StatusCode::invalid_argument);
  CHECK(r->settings().quality == kQualityFastest);  // left as it was
}
