// RendererSettings::allocator (docs/design.md section 11): with callbacks given, every byte
// a renderer holds comes from them and goes back to them (memory_required() bytes in all),
// reserve() moves to the new callbacks, and a callback that fails at any one allocation
// makes create() or reserve() return out_of_memory with everything taken so far given back
// and the output (or the renderer) untouched. Runs under ASan too, which would report a
// block given back twice or not at all. Whether facet itself still calls operator new or
// malloc with callbacks given is counted in tests/test_fast_allocations.cpp.
#include <doctest/doctest.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>

#include "base/worker_pool.hpp"
#include "facet/builtin_scenes.hpp"
#include "facet/renderer.hpp"
#include "support/describe.hpp"
#include "support/frame_buffers.hpp"

using namespace facet;
using facet::test::describe;
using facet::test::FrameBuffers;

namespace {

// The caller's allocator: counts what it hands out, checks what comes back, and fails the
// `fail_at`-th call (1-based; 0 never).
struct Arena {
  std::uint64_t calls = 0, fail_at = 0;
  std::int64_t live_blocks = 0, live_bytes = 0;
  bool misuse = false;  // a bad alignment, or a block given back with another size
  static constexpr std::size_t kHeader = 64;

  static void* allocate(std::size_t bytes, std::size_t alignment, void* user) {
    Arena& a = *static_cast<Arena*>(user);
    ++a.calls;
    if (alignment == 0 || (alignment & (alignment - 1)) != 0 || alignment > kHeader || bytes == 0) a.misuse = true;
    if (a.fail_at != 0 && a.calls == a.fail_at) return nullptr;
    // The size in a header before the block, to check it comes back with the same one.
    auto* raw = static_cast<std::byte*>(::operator new(bytes + kHeader, std::align_val_t(kHeader)));
    *reinterpret_cast<std::size_t*>(raw) = bytes;
    ++a.live_blocks;
    a.live_bytes += std::int64_t(bytes);
    return raw + kHeader;
  }
  static void deallocate(void* p, std::size_t bytes, void* user) {
    Arena& a = *static_cast<Arena*>(user);
    std::byte* raw = static_cast<std::byte*>(p) - kHeader;
    if (*reinterpret_cast<std::size_t*>(raw) != bytes) a.misuse = true;
    --a.live_blocks;
    a.live_bytes -= std::int64_t(bytes);
    ::operator delete(raw, std::align_val_t(kHeader));
  }
  AllocatorCallbacks callbacks() { return {&Arena::allocate, &Arena::deallocate, this}; }
};

RendererSettings settings_with(Arena& arena, int width, int height, int threads) {
  RendererSettings s;
  s.max_width = width;
  s.max_height = height;
  s.threads = threads;
  s.bin_budget_bytes = std::size_t(1) << 20;
  s.allocator = arena.callbacks();
  return s;
}

std::size_t required(const RendererSettings& s) {
  std::size_t bytes = 0;
  const Status st = Renderer::memory_required(s, bytes);
  REQUIRE_MESSAGE(st.ok(), describe(st));
  return bytes;
}

void render_spheres(Renderer& r, FrameBuffers& fb) {
  static const Scene scene = [] {
    Scene s;
    REQUIRE(make_builtin_scene("spheres", 15, s).ok());
    return s;
  }();
  const Status st = r.render(scene, Shading::phong, fb.color_view(), fb.depth_view(), fb.id_view());
  REQUIRE_MESSAGE(st.ok(), describe(st));
}

}  // namespace

TEST_CASE("every byte comes from the callbacks and goes back to them") {
  for (int threads : {1, 2}) {
    CAPTURE(threads);
    Arena arena, other;
    const RendererSettings s = settings_with(arena, 200, 150, threads);
    std::unique_ptr<Renderer> r;
    REQUIRE(Renderer::create(s, r).ok());
    CHECK(arena.live_bytes == std::int64_t(required(s)));
    CHECK(r->memory_bytes() == required(s));
    FrameBuffers fb(200, 150);
    render_spheres(*r, fb);
    CHECK(arena.live_bytes == std::int64_t(required(s)));  // a frame takes nothing

    // reserve() onto other callbacks: the new buffers from them, the old ones given back.
    const RendererSettings bigger = settings_with(other, 640, 480, threads);
    REQUIRE(r->reserve(bigger).ok());
    CHECK(r->memory_bytes() == required(bigger));
    // The renderer object stays where create() put it (from `arena`), and so does the
    // worker pool, handed over since the threads stay (its per-thread state is inline:
    // kMaxPoolThreads ranges and thread handles); the rest moved.
    const std::int64_t object_bytes = arena.live_bytes;
    CHECK(object_bytes > 0);
    CHECK(object_bytes < std::int64_t(1024 + sizeof(facet::pipeline::WorkerPool)));
    CHECK(other.live_bytes + object_bytes == std::int64_t(r->memory_bytes()));
    FrameBuffers big(640, 480);
    render_spheres(*r, big);

    r.reset();
    CHECK(arena.live_blocks == 0);
    CHECK(other.live_blocks == 0);
    CHECK(arena.live_bytes == 0);
    CHECK(other.live_bytes == 0);
    CHECK_FALSE(arena.misuse);
    CHECK_FALSE(other.misuse);
  }
}

TEST_CASE("a callback failing at each allocation in turn: out_of_memory, nothing kept") {
  for (int threads : {1, 2}) {
    CAPTURE(threads);
    // create(): the k-th allocation fails, k = 1, 2, ... until create() runs through.
    std::uint64_t k = 1;
    for (;; ++k) {
      CAPTURE(k);
      Arena arena;
      arena.fail_at = k;
      std::unique_ptr<Renderer> r;
      const Status st = Renderer::create(settings_with(arena, 200, 150, threads), r);
      if (st.ok()) {
        CHECK(arena.calls < k);  // every allocation went through, none failed
        break;
      }
      CHECK_MESSAGE(st.code == StatusCode::out_of_memory, describe(st));
      CHECK(r == nullptr);
      CHECK(arena.live_blocks == 0);
      CHECK(arena.live_bytes == 0);
      CHECK_FALSE(arena.misuse);
      REQUIRE(k < 1000);
    }
    MESSAGE("threads ", threads, ": create() makes ", k - 1, " allocations, each failed once");
    CHECK(k > 10);

    // reserve(): the renderer keeps working, unchanged, after each failure.
    Arena base;
    const RendererSettings s = settings_with(base, 200, 150, threads);
    std::unique_ptr<Renderer> r;
    REQUIRE(Renderer::create(s, r).ok());
    FrameBuffers before(200, 150);
    render_spheres(*r, before);
    std::uint64_t j = 1;
    Arena next;  // outlives the renderer, which ends up holding its memory
    for (;; ++j) {
      CAPTURE(j);
      next = Arena{};
      next.fail_at = j;
      const Status st = r->reserve(settings_with(next, 300, 200, threads));
      if (st.ok()) {
        CHECK(next.live_bytes > 0);
        break;
      }
      CHECK_MESSAGE(st.code == StatusCode::out_of_memory, describe(st));
      CHECK(next.live_blocks == 0);
      CHECK(r->settings().max_width == 200);
      CHECK(r->memory_bytes() == required(s));
      CHECK(base.live_bytes == std::int64_t(required(s)));
      FrameBuffers after(200, 150);
      render_spheres(*r, after);
      CHECK(after.identical(before));
      REQUIRE(j < 1000);
    }
    r.reset();
    CHECK(base.live_blocks == 0);
  }
}
