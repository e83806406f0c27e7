// Allocation failures are statuses, never exceptions across the API (docs/design.md
// section 11): each call below is run again and again with its 1st, 2nd, 3rd, ...
// operator new made to throw std::bad_alloc, until a run needs no more allocations than
// the one that failed. Every run must end in ok (the failed allocation was one the call
// could do without) or out_of_memory with a message, with the output untouched.
//
// This program replaces the global operator new and delete (forwarding to malloc and
// free, which sanitizers intercept as usual). Only operator new is failed: oneTBB's own
// allocations go through libtbbmalloc and are not seen (tests/test_fast_allocations.cpp
// says why). One allocation fails at a time, as when a single large request cannot be
// met; building an error message after it needs memory of its own.
#include <doctest/doctest.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <memory>
#include <new>
#include <string>

#include "facet/builtin_scenes.hpp"
#include "facet/io.hpp"
#include "facet/renderer.hpp"
#include "support/frame_buffers.hpp"

using namespace facet;

namespace {

// Allocations left before the one that fails; negative: none fails.
std::atomic<std::int64_t> countdown{-1};
std::atomic<bool> failed{false};

void* allocate(std::size_t n, std::size_t alignment) {
  if (countdown.load(std::memory_order_relaxed) >= 0 && countdown.fetch_sub(1) == 0) {
    failed = true;
    throw std::bad_alloc();
  }
  if (n == 0) n = 1;
  void* p = alignment <= alignof(std::max_align_t) ? std::malloc(n)
                                                   : std::aligned_alloc(alignment, (n + alignment - 1) / alignment * alignment);
  if (!p) throw std::bad_alloc();
  return p;
}

void* allocate_nothrow(std::size_t n, std::size_t alignment) noexcept {
  try {
    return allocate(n, alignment);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}

}  // namespace

void* operator new(std::size_t n) { return allocate(n, 0); }
void* operator new[](std::size_t n) { return allocate(n, 0); }
void* operator new(std::size_t n, std::align_val_t a) { return allocate(n, std::size_t(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return allocate(n, std::size_t(a)); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return allocate_nothrow(n, 0); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return allocate_nothrow(n, 0); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate_nothrow(n, std::size_t(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate_nothrow(n, std::size_t(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace {

// No allocation fails while it lives (setting up what a swept call works on).
struct Unarmed {
  std::int64_t saved = countdown.exchange(-1);
  ~Unarmed() { countdown = saved; }
};

struct Sweep {
  int runs = 0;          // calls made, the last one without a failure
  int out_of_memory = 0; // of which ended in out_of_memory
};

// oneTBB's one-time set-up of its thread pool (at the first arena) spins forever when an
// allocation in it fails: the process is then out of memory before facet can answer.
// Every sweep starts after that set-up, so what fails is facet's own memory.
void set_up_onetbb_once() {
  static const bool done = [] {
    std::unique_ptr<Renderer> r;
    RendererSettings s;
    s.max_width = s.max_height = 64, s.threads = 2, s.bin_budget_bytes = std::size_t(1) << 20;
    REQUIRE(Renderer::create(s, r).ok());
    Scene scene;
    REQUIRE(make_builtin_scene("spheres", 5, scene).ok());
    scene.width = scene.height = 64;
    test::FrameBuffers fb(64, 64);
    REQUIRE(r->render(scene, Shading::phong, fb.color_view()).ok());
    return true;
  }();
  (void)done;
}

// Runs `call` with its nth allocation failing, n = 0, 1, 2, ..., until no allocation
// failed. `call` returns the status; `untouched` checks the output after a failure.
Sweep sweep(const char* what, const std::function<Status()>& call, const std::function<bool()>& untouched) {
  set_up_onetbb_once();
  Sweep s;
  for (std::int64_t n = 0;; ++n) {
    REQUIRE_MESSAGE(n < 100000, what, ": still allocating after 100000 failures");
    failed = false;
    Status st;
    bool escaped = false;
    countdown = n;
    try {
      st = call();
    } catch (const std::bad_alloc&) {
      escaped = true;
    }
    countdown = -1;
    ++s.runs;
    INFO(what, ": allocation ", n, " failed");
    REQUIRE_FALSE_MESSAGE(escaped, "std::bad_alloc escaped");
    if (!failed) {
      REQUIRE_MESSAGE(st.ok(), st.message);
      return s;
    }
    if (st.ok()) continue;
    ++s.out_of_memory;
    CHECK_MESSAGE(st.code == StatusCode::out_of_memory, to_string(st.code), ": ", st.message);
    CHECK_FALSE(st.message.empty());
    CHECK(untouched());
  }
}

RendererSettings small_settings() {
  RendererSettings s;
  s.max_width = 128;
  s.max_height = 96;
  s.threads = 2;
  s.bin_budget_bytes = std::size_t(1) << 20;
  return s;
}

}  // namespace

TEST_CASE("Renderer::create: every allocation that fails is out_of_memory, no renderer made") {
  std::unique_ptr<Renderer> r;
  const Sweep s = sweep("Renderer::create", [&] { return Renderer::create(small_settings(), r); },
                        [&] { return r == nullptr; });
  MESSAGE("Renderer::create: ", s.runs, " runs, ", s.out_of_memory, " out_of_memory");
  CHECK(s.out_of_memory > 10);
  CHECK(r != nullptr);
}

TEST_CASE("Renderer::reserve: a failed allocation leaves the renderer as it was and rendering") {
  Scene scene;
  REQUIRE(make_builtin_scene("spheres", 5, scene).ok());
  scene.width = 128, scene.height = 96;
  RendererSettings bigger = small_settings();
  bigger.max_width = 640, bigger.max_height = 480, bigger.threads = 1;
  std::unique_ptr<Renderer> r;
  test::FrameBuffers before(128, 96);
  std::size_t memory = 0;
  const Sweep s = sweep("Renderer::reserve", [&] {
    {
      const Unarmed unarmed;  // a fresh renderer that has rendered a frame
      REQUIRE(Renderer::create(small_settings(), r).ok());
      REQUIRE(r->render(scene, Shading::phong, before.color_view(), before.depth_view(), before.id_view()).ok());
      memory = r->memory_bytes();
    }
    return r->reserve(bigger);
  }, [&] {
    // As it was: the same settings, memory and pixels.
    test::FrameBuffers after(128, 96);
    const Status again = r->render(scene, Shading::phong, after.color_view(), after.depth_view(), after.id_view());
    return again.ok() && after.identical(before) && r->settings().max_width == 128 && r->memory_bytes() == memory;
  });
  MESSAGE("Renderer::reserve: ", s.runs, " runs, ", s.out_of_memory, " out_of_memory");
  CHECK(s.out_of_memory > 10);
  CHECK(r->settings().max_width == 640);
}

TEST_CASE("Renderer::render: a failed allocation in the first frame is out_of_memory") {
  Scene scene;
  REQUIRE(make_builtin_scene("spheres", 5, scene).ok());
  scene.width = 128, scene.height = 96;
  test::FrameBuffers fb(128, 96);
  std::unique_ptr<Renderer> r;
  const Sweep s = sweep("Renderer::render", [&] {
    {
      const Unarmed unarmed;
      REQUIRE(Renderer::create(small_settings(), r).ok());
    }
    return r->render(scene, Shading::phong, fb.color_view(), fb.depth_view(), fb.id_view());
  }, [] { return true; });
  MESSAGE("Renderer::render: ", s.runs, " runs, ", s.out_of_memory, " out_of_memory");
}

TEST_CASE("make_builtin_scene, load_scene_file and load_obj: out_of_memory, output untouched") {
  Scene scene;
  scene.name = "untouched";
  // Each run starts from the marked output again: a run that did without its failed
  // allocation has written it.
  const Sweep builtin = sweep("make_builtin_scene", [&] {
    scene.name = "untouched";
    return make_builtin_scene("shading", 4, scene);
  },
                              [&] { return scene.name == "untouched"; });
  MESSAGE("make_builtin_scene: ", builtin.runs, " runs, ", builtin.out_of_memory, " out_of_memory");
  CHECK(builtin.out_of_memory > 5);

  Scene loaded;
  loaded.name = "untouched";
  const std::string scene_path = FACET_SOURCE_DIR "/scenes/pyramid.json";  // made outside the sweep
  const Sweep file = sweep("load_scene_file", [&] {
    loaded.name = "untouched";
    return io::load_scene_file(scene_path, loaded);
  }, [&] { return loaded.name == "untouched"; });
  MESSAGE("load_scene_file: ", file.runs, " runs, ", file.out_of_memory, " out_of_memory");
  CHECK(file.out_of_memory > 50);

  Model model;
  model.name = "untouched";
  const std::string obj_path = FACET_SOURCE_DIR "/scenes/models/pyramid.obj";
  const Sweep obj = sweep("load_obj", [&] {
    model.name = "untouched";
    return io::load_obj(obj_path, io::ObjNormals::smooth, {200, 100, 50}, model);
  }, [&] { return model.name == "untouched"; });
  MESSAGE("load_obj: ", obj.runs, " runs, ", obj.out_of_memory, " out_of_memory");
  CHECK(obj.out_of_memory > 20);
}

TEST_CASE("Renderer::create refuses a bin budget above kMaxBinBudgetBytes and threads above kMaxThreads") {
  RendererSettings s = small_settings();
  std::unique_ptr<Renderer> r;
  s.bin_budget_bytes = kMaxBinBudgetBytes + 1;
  Status st = Renderer::create(s, r);
  CHECK(st.code == StatusCode::invalid_argument);
  CHECK(st.message.find("bin_budget_bytes must be at most") != std::string::npos);
  s = small_settings();
  s.threads = kMaxThreads + 1;
  st = Renderer::create(s, r);
  CHECK(st.code == StatusCode::invalid_argument);
  CHECK(r == nullptr);
}
