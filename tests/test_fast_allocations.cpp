// The fast path makes no heap allocation after its first frame (docs/design.md section 4), and its
// memory stays fixed whatever the scene.
//
// This program replaces malloc and friends and every operator new/delete, forwarding to
// glibc's __libc_* entry points, and counts calls while `counting` is on (from any thread,
// TBB's workers included). Limit: oneTBB routes its own internal allocations through
// libtbbmalloc's scalable_malloc when that library is installed (it is on Debian 12), and
// libtbb.so calls it through a pointer obtained with dlsym, which no definition here can
// intercept; those are invisible to this count. Sanitizer builds own malloc: the counting
// test is skipped there and the replacements are not compiled.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <tuple>
#include <vector>

#include "facet/renderer.hpp"
#include "support/caller_pools.hpp"
#include "support/build_flavor.hpp"
#include "support/describe.hpp"
#include "support/frame_buffers.hpp"
#include "support/scene_cache.hpp"

#if !FACET_TEST_SANITIZED
#include <malloc.h>
#endif

using namespace facet;
using facet::test::describe;
using facet::test::FrameBuffers;
using facet::test::name;

namespace {
std::atomic<bool> counting{false};
std::atomic<std::uint64_t> allocations{0};
std::atomic<std::uint64_t> deallocations{0};
std::atomic<std::uint64_t> new_bytes{0};  // bytes asked of operator new while counting

inline void note_allocation() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
inline void note_deallocation(void* p) {
  if (p && counting.load(std::memory_order_relaxed)) deallocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if !FACET_TEST_SANITIZED
// glibc's own allocator entry points (exported by libc.so.6, not declared in its headers).
extern "C" {
void* __libc_malloc(std::size_t);
void __libc_free(void*);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_valloc(std::size_t);
void* __libc_pvalloc(std::size_t);

void* malloc(std::size_t n) noexcept {
  note_allocation();
  return __libc_malloc(n);
}
void free(void* p) noexcept {
  note_deallocation(p);
  __libc_free(p);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  note_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  note_allocation();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  note_allocation();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  note_allocation();
  return __libc_memalign(alignment, n);
}
void* valloc(std::size_t n) noexcept {
  note_allocation();
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) noexcept {
  note_allocation();
  return __libc_pvalloc(n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  note_allocation();
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"

namespace {
void* counted_new(std::size_t n) {
  note_allocation();
  if (counting.load(std::memory_order_relaxed)) new_bytes.fetch_add(n, std::memory_order_relaxed);
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* counted_new_aligned(std::size_t n, std::align_val_t al) {
  note_allocation();
  if (counting.load(std::memory_order_relaxed)) new_bytes.fetch_add(n, std::memory_order_relaxed);
  if (void* p = __libc_memalign(static_cast<std::size_t>(al), n ? n : 1)) return p;
  throw std::bad_alloc();
}
void counted_delete(void* p) noexcept {
  note_deallocation(p);
  __libc_free(p);
}
}  // namespace

void* operator new(std::size_t n) { return counted_new(n); }
void* operator new[](std::size_t n) { return counted_new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation();
  return __libc_malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation();
  return __libc_malloc(n ? n : 1);
}
void* operator new(std::size_t n, std::align_val_t al) { return counted_new_aligned(n, al); }
void* operator new[](std::size_t n, std::align_val_t al) { return counted_new_aligned(n, al); }
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  note_allocation();
  return __libc_memalign(static_cast<std::size_t>(al), n ? n : 1);
}
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  note_allocation();
  return __libc_memalign(static_cast<std::size_t>(al), n ? n : 1);
}
void operator delete(void* p) noexcept { counted_delete(p); }
void operator delete[](void* p) noexcept { counted_delete(p); }
void operator delete(void* p, std::size_t) noexcept { counted_delete(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_delete(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { counted_delete(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { counted_delete(p); }
void operator delete(void* p, std::align_val_t) noexcept { counted_delete(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_delete(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_delete(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { counted_delete(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { counted_delete(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { counted_delete(p); }
#endif  // !FACET_TEST_SANITIZED

namespace {

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong, Shading::curved};

struct Counts {
  std::uint64_t allocations = 0, deallocations = 0;
};

// Counts allocations made while `body` runs. The caller must not touch doctest inside it.
template <class Body>
Counts count_during(Body&& body) {
  allocations.store(0);
  deallocations.store(0);
  new_bytes.store(0);
  counting.store(true);
  body();
  counting.store(false);
  return {allocations.load(), deallocations.load()};
}

std::unique_ptr<Renderer> make_renderer(int max_width, int max_height, int threads,
                                        std::size_t budget = RendererSettings{}.bin_budget_bytes,
                                        facet::Tasking tasking = facet::Tasking::automatic,
                                        facet::CallerPool pool = {}) {
  RendererSettings s;
  s.tasking = tasking;
  s.caller_pool = pool;
  s.max_width = max_width;
  s.max_height = max_height;
  s.threads = threads;
  s.bin_budget_bytes = budget;
  std::unique_ptr<Renderer> r;
  const Status st = Renderer::create(s, r);
  REQUIRE_MESSAGE(st.ok(), "Renderer::create: ", describe(st));
  REQUIRE(r != nullptr);
  return r;
}

struct Frame {
  const Scene* scene;
  Shading mode;
};

struct Measured {
  Counts first, rest;
  std::vector<Counts> per_frame;  // frames 2..N, each on its own
  int failed_frames = 0;
  std::uint32_t max_flushes = 0;
};

// Frame 1 (counted on its own, for the record), then frames 2..N, each counted separately
// so a failure can name the frames that allocated; all with color, depth and ids into the
// same caller-owned buffers.
Measured measure_frames(Renderer& r, const std::vector<Frame>& frames, FrameBuffers& fb) {
  Measured m;
  m.per_frame.resize(frames.size() - 1);  // before counting starts
  const ColorView color = fb.color_view();
  const DepthView depth = fb.depth_view();
  const IdView ids = fb.id_view();
  FrameStats stats;
  int failed = 0;
  m.first = count_during([&] {
    failed += r.render(*frames[0].scene, frames[0].mode, color, depth, ids, &stats).ok() ? 0 : 1;
  });
  for (std::size_t i = 1; i < frames.size(); ++i) {
    m.per_frame[i - 1] = count_during([&] {
      failed += r.render(*frames[i].scene, frames[i].mode, color, depth, ids, &stats).ok() ? 0 : 1;
    });
    m.rest.allocations += m.per_frame[i - 1].allocations;
    m.rest.deallocations += m.per_frame[i - 1].deallocations;
    m.max_flushes = stats.flushes > m.max_flushes ? stats.flushes : m.max_flushes;
  }
  m.failed_frames = failed;
  return m;
}

std::string frame_label(const Frame& f) {
  return f.scene->name + " " + std::to_string(f.scene->instances.size()) + " instances, " +
         std::to_string([&] {
           std::size_t n = 0;
           for (const Instance& i : f.scene->instances) n += f.scene->models[i.model].triangles.size();
           return n;
         }()) +
         " triangles, " + name(f.mode);
}

}  // namespace

TEST_CASE("frames 2..N make no heap allocation") {
  if (facet::test::kSanitized) {
    MESSAGE("sanitizer build: the sanitizer owns malloc, allocation counting skipped");
    return;
  }
  {  // The counter itself must see allocations, or a zero below would prove nothing.
    const Counts probe = count_during([] {
      std::unique_ptr<std::vector<int>> v(new std::vector<int>(100));
      void* p = std::malloc(64);
      std::free(p);
    });
    REQUIRE(probe.allocations >= 3);
    REQUIRE(probe.deallocations >= 3);
  }

  constexpr int kFrames = 20;
  std::string report;
  auto record = [&](const std::string& label, const Measured& m, const std::vector<Frame>& frames) {
    report += label + ": frame 1: " + std::to_string(m.first.allocations) + " allocations, " +
              std::to_string(m.first.deallocations) + " frees; frames 2.." + std::to_string(frames.size()) +
              ": " + std::to_string(m.rest.allocations) + " allocations, " +
              std::to_string(m.rest.deallocations) + " frees; max flushes " + std::to_string(m.max_flushes) +
              "\n";
    for (std::size_t i = 0; i < m.per_frame.size(); ++i)
      if (m.per_frame[i].allocations || m.per_frame[i].deallocations)
        report += "    frame " + std::to_string(i + 2) + " (" + frame_label(frames[i + 1]) + "): " +
                  std::to_string(m.per_frame[i].allocations) + " allocations, " +
                  std::to_string(m.per_frame[i].deallocations) + " frees\n";
    INFO(label);
    CHECK(m.failed_frames == 0);
    CHECK(m.rest.allocations == 0);
    CHECK(m.rest.deallocations == 0);
  };

  // One scene and mode per renderer, threads 2.
  for (std::string_view scene_name : facet::test::kFastPathScenes)
    for (Shading mode : kModes) {
      const Scene& scene = facet::test::builtin_scene(scene_name, 15);
      auto r = make_renderer(600, 600, 2);
      FrameBuffers fb(600, 600);
      const std::vector<Frame> frames(kFrames, Frame{&scene, mode});
      record(std::string(scene_name) + " divs 15 " + name(mode) + " 600x600 threads 2",
             measure_frames(*r, frames, fb), frames);
    }

  // One renderer switching scenes, modes and triangle counts from frame to frame: a warm
  // renderer must not grow for a different (bigger) scene either.
  {
    auto r = make_renderer(1920, 1080, 2);
    FrameBuffers fb(1920, 1080);
    std::vector<Frame> frames;
    frames.push_back({&facet::test::builtin_scene("close-light", 15), Shading::flat});
    while (frames.size() < std::size_t(kFrames))
      for (std::string_view scene_name : facet::test::kFastPathScenes)
        for (int divs : {15, 150})
          for (Shading mode : kModes) frames.push_back({&facet::test::builtin_scene(scene_name, divs), mode});
    record("mixed scenes, divs 15 and 150, all modes, 1920x1080 threads 2 (" + std::to_string(frames.size()) +
               " frames)",
           measure_frames(*r, frames, fb), frames);
  }

  // A borrowed view (facet/scene_view.hpp) over separate arrays with uint16 indices: its
  // triangles are read a chunk at a time into the renderer's own buffer, and validation
  // reads through the strides; neither may allocate.
  {
    const Scene& scene = facet::test::builtin_scene("spheres", 150);
    std::vector<std::vector<std::uint16_t>> indices;
    std::vector<facet::MeshView> meshes;
    for (const facet::Model& m : scene.models) {
      REQUIRE(m.positions.size() <= 65536);
      std::vector<std::uint16_t>& ix = indices.emplace_back();
      for (const facet::Triangle& t : m.triangles) {
        for (int k = 0; k < 3; ++k) ix.push_back(std::uint16_t(t.position[k]));
        for (int k = 0; k < 3; ++k) ix.push_back(std::uint16_t(t.normal[k]));
      }
      facet::MeshView v = facet::view_of(m);
      v.index_type = facet::IndexType::uint16;
      v.indices = ix.data();
      v.index_stride = v.normal_index_stride = 12;
      v.normal_indices = ix.data() + 3;
      v.colors = nullptr;
      v.color = {200, 100, 50};
      meshes.push_back(v);
    }
    facet::SceneView view;
    view.meshes = meshes;
    view.instances = scene.instances;
    view.lights = scene.lights;
    view.camera = scene.camera;
    auto r = make_renderer(600, 600, 2);
    FrameBuffers fb(600, 600);
    const ColorView color = fb.color_view();
    const DepthView depth = fb.depth_view();
    const IdView ids = fb.id_view();
    int failed = 0;
    const Counts first = count_during([&] { failed += r->render(view, Shading::gouraud, color, depth, ids).ok() ? 0 : 1; });
    const Counts rest = count_during([&] {
      for (int i = 0; i < kFrames; ++i)
        failed += r->render(view, kModes[i % 3], color, depth, ids).ok() ? 0 : 1;
    });
    report += "SceneView over uint16 indices, spheres divs 150, all modes: frame 1: " +
              std::to_string(first.allocations) + " allocations; frames 2.." + std::to_string(kFrames + 1) + ": " +
              std::to_string(rest.allocations) + " allocations, " + std::to_string(rest.deallocations) + " frees\n";
    CHECK_MESSAGE(failed == 0, describe(validate(view)));
    CHECK(rest.allocations == 0);
    CHECK(rest.deallocations == 0);
  }

  // threads 1: no worker threads at all.
  {
    auto r = make_renderer(600, 600, 1);
    FrameBuffers fb(600, 600);
    const std::vector<Frame> frames(kFrames, Frame{&facet::test::builtin_scene("spheres", 150), Shading::phong});
    record("spheres divs 150 phong 600x600 threads 1", measure_frames(*r, frames, fb), frames);
  }

  // The other taskings: a std::thread pool of the renderer's own (in a build with threads),
  // and a caller's pool that runs the jobs serially (facet's part of a caller pool: no
  // allocation either).
  for (const auto& [tasking, pool, what] :
       {std::tuple{facet::Tasking::std_threads, facet::CallerPool{}, "std_threads"},
        std::tuple{facet::Tasking::caller, facet::testing::serial_pool(), "caller pool"}}) {
    if (tasking == facet::Tasking::std_threads && !FACET_HAS_THREADS) continue;  // FACET_TASKING=none
    auto r = make_renderer(600, 600, 2, RendererSettings{}.bin_budget_bytes, tasking, pool);
    FrameBuffers fb(600, 600);
    const std::vector<Frame> frames(kFrames, Frame{&facet::test::builtin_scene("spheres", 150), Shading::phong});
    record(std::string("spheres divs 150 phong 600x600 threads 2, ") + what, measure_frames(*r, frames, fb), frames);
  }

  // Unchanged tiles kept across frames (RendererSettings::keep_unchanged_tiles): hashing
  // tiles and keeping their history allocates nothing, whether a small sphere moves (some
  // tiles drawn), stays (none drawn) or the frame flushes (all drawn, no history kept).
  {
    RendererSettings s;
    s.max_width = s.max_height = 600;
    s.threads = 2;
    s.bin_budget_bytes = std::size_t(1) << 20;
    s.keep_unchanged_tiles = true;
    std::unique_ptr<Renderer> r;
    REQUIRE(Renderer::create(s, r).ok());
    std::vector<Scene> moving(8, facet::test::builtin_scene("spheres", 15));
    for (std::size_t i = 0; i < moving.size(); ++i) moving[i].instances.front().position.x += 0.05f * float(i);
    FrameBuffers fb(600, 600);
    std::vector<Frame> frames;
    for (const Scene& m : moving) frames.push_back({&m, Shading::phong});
    for (int i = 0; i < 8; ++i) frames.push_back({&moving.back(), Shading::phong});
    frames.push_back({&facet::test::builtin_scene("spheres", 150), Shading::phong});
    frames.push_back({&moving.back(), Shading::phong});
    const Measured m = measure_frames(*r, frames, fb);
    CHECK(m.max_flushes > 0);
    record("keep_unchanged_tiles, spheres divs 15 moving then still, a flushing frame, phong 600x600 threads 2", m,
           frames);
  }

  // A frame far over the bin budget: every flush must reuse the same memory.
  {
    auto r = make_renderer(600, 600, 2, std::size_t(1) << 20);
    FrameBuffers fb(600, 600);
    const std::vector<Frame> frames(4, Frame{&facet::test::builtin_scene("spheres", 700), Shading::phong});
    const Measured m = measure_frames(*r, frames, fb);
    CHECK(m.max_flushes > 10);
    record("spheres divs 700 phong 600x600 threads 2, 1 MiB bin budget", m, frames);
  }

  // The other pixel formats and 16-bit depth (docs/design.md, "Pixel formats and bands"):
  // drawing into the renderer's RGBA8 frame and converting it allocate nothing either, also
  // when the frame is flushed in parts.
  for (PixelFormat format : {PixelFormat::bgra8, PixelFormat::rgb565, PixelFormat::rgb565_dither}) {
    RendererSettings s;
    s.max_width = s.max_height = 600;
    s.threads = 2;
    s.bin_budget_bytes = std::size_t(1) << 20;
    s.any_pixel_format = true;
    std::unique_ptr<Renderer> r;
    REQUIRE(Renderer::create(s, r).ok());
    std::vector<std::uint8_t> pixels(std::size_t(600) * 600 * 4);
    std::vector<std::uint16_t> depth16(std::size_t(600) * 600);
    const ColorView color{pixels.data(), 600, 600, 600 * bytes_per_pixel(format), format};
    const DepthView depth{nullptr, 600, 600, 0, depth16.data(), 600};
    const Scene& scene = facet::test::builtin_scene("spheres", 150);
    int failed = 0;
    FrameStats stats;
    (void)count_during([&] { failed += r->render(scene, Shading::phong, color, depth, {}, &stats).ok() ? 0 : 1; });
    Counts rest;
    for (int i = 1; i < kFrames; ++i) {
      const Counts c =
          count_during([&] { failed += r->render(scene, Shading::phong, color, depth, {}, &stats).ok() ? 0 : 1; });
      rest.allocations += c.allocations;
      rest.deallocations += c.deallocations;
    }
    INFO(to_string(format));
    CHECK(failed == 0);
    CHECK(stats.flushes > 0);
    CHECK(rest.allocations == 0);
    CHECK(rest.deallocations == 0);
    report += std::string("spheres divs 150 phong 600x600 threads 2, 1 MiB bin budget, ") + to_string(format) +
              " + 16-bit depth: frames 2.." + std::to_string(kFrames) + ": " + std::to_string(rest.allocations) +
              " allocations\n";
  }
  // Bands (FrameRegion): a 600x600 frame drawn in strips of 64 rows by a renderer 600x64,
  // in rgb565 with 16-bit depth and ids, each strip a frame of its own.
  {
    RendererSettings s;
    s.max_width = 600;
    s.max_height = 64;
    s.threads = 2;
    s.any_pixel_format = true;
    std::unique_ptr<Renderer> r;
    REQUIRE(Renderer::create(s, r).ok());
    std::vector<std::uint8_t> pixels(std::size_t(600) * 64 * 2);
    std::vector<std::uint16_t> depth16(std::size_t(600) * 64);
    std::vector<std::uint32_t> id_plane(std::size_t(600) * 64);
    const Scene& scene = facet::test::builtin_scene("spheres", 150);
    int failed = 0;
    Counts rest;
    for (int pass = 0; pass < 3; ++pass) {
      for (int y = 0; y < 600; y += 64) {
        const int h = std::min(64, 600 - y);
        const ColorView color{pixels.data(), 600, h, 600 * 2, PixelFormat::rgb565};
        const DepthView depth{nullptr, 600, h, 0, depth16.data(), 600};
        const IdView ids{id_plane.data(), 600, h, 600};
        const FrameRegion band{600, 600, 0, y};
        const Counts c = count_during(
            [&] { failed += r->render(scene, Shading::phong, color, depth, ids, nullptr, &band).ok() ? 0 : 1; });
        if (pass == 0 && y == 0) continue;  // the renderer's first frame
        rest.allocations += c.allocations;
        rest.deallocations += c.deallocations;
      }
    }
    CHECK(failed == 0);
    CHECK(rest.allocations == 0);
    CHECK(rest.deallocations == 0);
    report += "spheres divs 150 phong, 600x600 in bands of 64 rows by a 600x64 renderer, rgb565 + 16-bit depth "
              "+ ids, 3 passes: frames 2..30: " +
              std::to_string(rest.allocations) + " allocations\n";
  }
  MESSAGE("heap allocations counted by malloc/operator new replacement:\n", report);
}

TEST_CASE("memory_bytes() does not change when a huge scene is flushed through a small budget") {
  const int divs = facet::test::kSanitized ? 150 : 700;
  const std::size_t budget = facet::test::kSanitized ? (std::size_t(256) << 10) : (std::size_t(1) << 20);
  auto r = make_renderer(600, 600, 2, budget);
  const std::size_t before = r->memory_bytes();
  CHECK(before > 0);
  FrameBuffers fb(600, 600);
  FrameStats stats;
  const Status st = r->render(facet::test::builtin_scene("spheres", divs), Shading::phong, fb.color_view(),
                              fb.depth_view(), fb.id_view(), &stats);
  REQUIRE_MESSAGE(st.ok(), describe(st));
  CHECK(stats.flushes > 0);
  const std::size_t after = r->memory_bytes();
  CHECK(after == before);
  MESSAGE("spheres divs ", divs, ", bin budget ", budget, " B: memory_bytes ", before, " before, ", after,
          " after, ", stats.flushes, " flushes, ", stats.triangles_binned, " triangles binned");

  // For the record (docs/design.md section 12): memory at each size of the speed matrix, default budget.
  std::string sizes;
  for (auto [w, h] : {std::pair{600, 600}, std::pair{1920, 1080}, std::pair{3840, 2160}}) {
    auto sized = make_renderer(w, h, 2);
    sizes += std::to_string(w) + "x" + std::to_string(h) + ": " + std::to_string(sized->memory_bytes()) + " B\n";
  }
  MESSAGE("memory_bytes with the default bin budget (", RendererSettings{}.bin_budget_bytes, " B), threads 2:\n",
          sizes);
}

// Renderer::memory_required(settings) is what memory_bytes() reports after create(), and,
// with threads = 1 (no oneTBB arena), exactly the bytes create() takes from operator new;
// with worker threads, oneTBB's arena allocates beyond it (reported, not counted by facet).
TEST_CASE("memory_required() is exact") {
  struct Sized {
    int width, height, threads;
    std::size_t budget;
    bool any_pixel_format = false;
    bool keep_unchanged_tiles = false;
  };
  const Sized cases[] = {{600, 600, 1, RendererSettings{}.bin_budget_bytes, true},
                         {1920, 1080, 1, RendererSettings{}.bin_budget_bytes, false, true},
                         {600, 600, 2, RendererSettings{}.bin_budget_bytes, true, true},
                         {1920, 1080, 2, RendererSettings{}.bin_budget_bytes, true},{600, 600, 1, RendererSettings{}.bin_budget_bytes},
                         {1920, 1080, 1, RendererSettings{}.bin_budget_bytes},
                         {3840, 2160, 1, std::size_t(16) << 20},
                         {64, 64, 1, std::size_t(8) << 10},
                         {600, 600, 2, RendererSettings{}.bin_budget_bytes},
                         {1920, 1080, 2, RendererSettings{}.bin_budget_bytes},
                         {3840, 2160, 2, RendererSettings{}.bin_budget_bytes},
                         {100, 30, 0, std::size_t(1) << 20}};
  std::string report;
  for (const Sized& c : cases) {
    RendererSettings s;
    s.max_width = c.width;
    s.max_height = c.height;
    s.threads = c.threads;
    s.bin_budget_bytes = c.budget;
    s.any_pixel_format = c.any_pixel_format;
    s.keep_unchanged_tiles = c.keep_unchanged_tiles;
    const std::string label = std::to_string(c.width) + "x" + std::to_string(c.height) + " threads " +
                              std::to_string(c.threads) + " budget " + std::to_string(c.budget) +
                              (c.any_pixel_format ? " any_pixel_format" : "") +
                              (c.keep_unchanged_tiles ? " keep_unchanged_tiles" : "");
    CAPTURE(label);
    std::size_t required = 0;
    const Status sized = Renderer::memory_required(s, required);
    REQUIRE_MESSAGE(sized.ok(), describe(sized));
    std::unique_ptr<Renderer> r;
    Status created;
    const Counts counts = count_during([&] { created = Renderer::create(s, r); });
    const std::uint64_t taken = new_bytes.load();
    REQUIRE_MESSAGE(created.ok(), describe(created));
    CHECK(r->memory_bytes() == required);
    if (!facet::test::kSanitized) {
      if (r->threads() == 1) CHECK(taken == required);
      else CHECK(taken >= required);
    }
    report += label + ": memory_required " + std::to_string(required) + " B; operator new during create " +
              std::to_string(taken) + " B in " + std::to_string(counts.allocations) + " allocations\n";
  }
  MESSAGE(report);
  std::size_t unused = 0;
  RendererSettings bad;
  bad.max_width = 0;
  CHECK(Renderer::memory_required(bad, unused).code == StatusCode::invalid_argument);
  bad = RendererSettings{};
  bad.bin_budget_bytes = 1000;
  CHECK(Renderer::memory_required(bad, unused).code == StatusCode::invalid_argument);
}

TEST_CASE("render(PreparedScene) makes no heap allocation after the first frame") {
  if (facet::test::kSanitized) return;
  auto r = make_renderer(600, 600, 2);
  PreparedScene prepared;
  REQUIRE(PreparedScene::prepare(facet::test::builtin_scene("spheres", 150), prepared).ok());
  FrameBuffers fb(600, 600);
  for (Shading mode : kModes) {
    REQUIRE(r->render(prepared, mode, fb.color_view(), fb.depth_view(), fb.id_view()).ok());
    const Counts c = count_during([&] {
      for (int i = 0; i < 5; ++i) (void)r->render(prepared, mode, fb.color_view(), fb.depth_view(), fb.id_view());
    });
    CHECK_MESSAGE(c.allocations == 0, name(mode));
  }
}

#if !FACET_TEST_SANITIZED
namespace {
// Callbacks that take memory straight from glibc, past the counting replacements, so that
// what the counters see during create/reserve/render is facet's own (and oneTBB's).
std::atomic<std::uint64_t> callback_bytes{0};
void* libc_allocate(std::size_t bytes, std::size_t alignment, void*) {
  callback_bytes.fetch_add(bytes);
  return __libc_memalign(alignment, bytes);
}
void libc_deallocate(void* p, std::size_t, void*) { __libc_free(p); }
}  // namespace
#endif

// With allocation callbacks given, facet calls neither operator new nor malloc: create()
// and reserve() with one thread, and every frame, count 0; with worker threads, what is
// counted during create() is oneTBB's arena and threads (reported).
TEST_CASE("with allocator callbacks, facet itself calls no global allocator") {
#if FACET_TEST_SANITIZED
  MESSAGE("sanitizer build: the sanitizer owns malloc, allocation counting skipped");
#else
  std::string report;
  for (int threads : {1, 2}) {
    CAPTURE(threads);
    RendererSettings s;
    s.max_width = 600;
    s.max_height = 600;
    s.threads = threads;
    s.allocator = {&libc_allocate, &libc_deallocate, nullptr};
    std::size_t required = 0;
    REQUIRE(Renderer::memory_required(s, required).ok());
    std::unique_ptr<Renderer> r;
    Status created;
    callback_bytes.store(0);
    const Counts create_counts = count_during([&] { created = Renderer::create(s, r); });
    REQUIRE_MESSAGE(created.ok(), describe(created));
    CHECK(callback_bytes.load() == required);
    if (threads == 1) CHECK(create_counts.allocations == 0);
    RendererSettings bigger = s;
    bigger.max_width = 1920;
    bigger.max_height = 1080;
    Status reserved;
    const Counts reserve_counts = count_during([&] { reserved = r->reserve(bigger); });
    REQUIRE_MESSAGE(reserved.ok(), describe(reserved));
    CHECK(reserve_counts.allocations == 0);
    CHECK(reserve_counts.deallocations == 0);
    FrameBuffers fb(1920, 1080);
    const Scene& scene = facet::test::builtin_scene("spheres", 150);
    REQUIRE(r->render(scene, Shading::phong, fb.color_view(), fb.depth_view(), fb.id_view()).ok());
    const Counts frames = count_during([&] {
      for (Shading mode : kModes) (void)r->render(scene, mode, fb.color_view(), fb.depth_view(), fb.id_view());
    });
    CHECK(frames.allocations == 0);
    const Counts destroy_counts = count_during([&] { r.reset(); });
    if (threads == 1) CHECK(destroy_counts.deallocations == 0);
    report += "threads " + std::to_string(threads) + ": operator new/malloc calls during create " +
              std::to_string(create_counts.allocations) + ", reserve " + std::to_string(reserve_counts.allocations) +
              ", 3 frames " + std::to_string(frames.allocations) + ", frees on destruction " +
              std::to_string(destroy_counts.deallocations) + "\n";
  }
  MESSAGE("with callbacks: ", report);
#endif
}

// A Status holds its message inline (include/facet/status.hpp), so an error is reported even
// when the heap cannot be used: the renderer's refusals make no allocation at all.
TEST_CASE("the renderer's error paths make no heap allocation") {
  if (facet::test::kSanitized) {
    MESSAGE("sanitizer build: the sanitizer owns malloc, allocation counting skipped");
    return;
  }
  auto r = make_renderer(64, 64, 1);
  FrameBuffers small(64, 64), large(80, 64);
  const Scene& good = facet::test::builtin_scene("spheres", 15);
  Scene bad_triangle = good;  // copied before counting
  bad_triangle.models[0].triangles[3].position[1] = 999999;
  REQUIRE(r->render(good, Shading::phong, small.color_view()).ok());  // warm: the first frame may allocate

  RendererSettings bad_threads, bad_size, bad_budget, bad_quality, bad_tasking;
  bad_threads.threads = -1;
  bad_size.max_width = 0;
  bad_budget.bin_budget_bytes = 1024;
  bad_quality.quality.recip = Recip::estimate;  // only at the fastest level
  bad_tasking.tasking = static_cast<Tasking>(99);
  const RendererSettings* bad_settings[] = {&bad_threads, &bad_size, &bad_budget, &bad_quality, &bad_tasking};
  RendererSettings bad_isa;  // a row this build or this CPU lacks, when there is one
  for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon})
    if (!isa_supported(isa)) bad_isa.isa = isa;
  const bool have_bad_isa = bad_isa.isa != Isa::automatic;

  Status no_pixels, too_large, wrong_depth, bad_scene, refused[5], refused_isa, reserve_refused, validated;
  std::unique_ptr<Renderer> created;
  DepthView mismatched = small.depth_view();
  mismatched.width = 32;
  const Counts counted = count_during([&] {
    no_pixels = r->render(good, Shading::phong, ColorView{});
    too_large = r->render(good, Shading::phong, large.color_view());
    wrong_depth = r->render(good, Shading::gouraud, small.color_view(), mismatched);
    bad_scene = r->render(bad_triangle, Shading::flat, small.color_view());
    validated = validate(bad_triangle);
    for (std::size_t i = 0; i < std::size(bad_settings); ++i) refused[i] = Renderer::create(*bad_settings[i], created);
    if (have_bad_isa) refused_isa = Renderer::create(bad_isa, created);
    reserve_refused = r->reserve(bad_threads);
  });
  CHECK(no_pixels.code == StatusCode::invalid_argument);
  CHECK(no_pixels.message == "color view has no pixels");
  CHECK(too_large.code == StatusCode::capacity_exceeded);
  CHECK(too_large.message == "view 80x64 exceeds the renderer's capacity max_width x max_height = 64x64");
  CHECK(wrong_depth.message == "depth view is 32x64, color view is 64x64");
  CHECK(bad_scene.code == StatusCode::invalid_scene);
  CHECK(bad_scene.message.starts_with("model 0 '"));
  CHECK(bad_scene.message.find("': triangle 3: position index 999999 out of range (model has ") != std::string::npos);
  CHECK(validated.message == bad_scene.message);
  CHECK(refused[0].message == "threads must be in [0, 256], got -1");
  CHECK(refused[1].message == "max_width and max_height must be in [1, 8192], got 0x1080");
  CHECK(refused[2].message.starts_with("bin_budget_bytes 1024 is too small: "));
  CHECK(refused[3].message.starts_with("quality: recip 1 with rate 0 has kernels only at the fastest and coarse levels"));
  CHECK(refused[4].message == "tasking must be a Tasking value, got 99");
  for (const Status& st : refused) CHECK(st.code == StatusCode::invalid_argument);
  if (have_bad_isa) CHECK(refused_isa.code == StatusCode::unsupported);
  CHECK(reserve_refused.code == StatusCode::invalid_argument);
  CHECK(created == nullptr);
  MESSAGE("error paths: ", counted.allocations, " allocations, ", counted.deallocations, " frees",
          std::string(have_bad_isa ? " (a forced ISA refused too)" : ""));
  CHECK(counted.allocations == 0);
  CHECK(counted.deallocations == 0);
}
