// What the libFuzzer targets share: a private folder for the files the loaders read, a
// reader of typed values from the input bytes, and small fast renderers, one per ISA this
// CPU has, made once per process. Plain C++ (no clang header), so that the targets also
// build with GCC as corpus replayers (tests/fuzz/replay_main.cpp).
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "facet/isa.hpp"
#include "facet/reference.hpp"
#include "facet/renderer.hpp"

namespace facet::fuzz {

// The canvas every target renders at: small, so that an execution stays well under a
// millisecond and a fuzzing minute runs tens of thousands of them.
constexpr int kCanvas = 40;

// A fresh folder under TMPDIR (or /tmp) for this process's input files, removed at exit.
inline const std::string& work_dir() {
  struct Dir {
    std::string path;
    Dir() {
      const char* tmp = std::getenv("TMPDIR");
      path = std::string(tmp && *tmp ? tmp : "/tmp") + "/facet-fuzz-XXXXXX";
      if (!mkdtemp(path.data())) std::abort();
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

inline std::string write_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = work_dir() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

// Typed values taken from the front of the input; 0 once it is used up.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  template <class T>
  T integral() {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T) && size_ > 0; ++i, ++data_, --size_) v |= std::uint64_t(*data_) << (8 * i);
    return T(v);
  }
  // A value in [lo, hi], from as few bytes as the range needs.
  template <class T>
  T in_range(T lo, T hi) {
    const std::uint64_t span = std::uint64_t(hi) - std::uint64_t(lo);
    std::uint64_t v = 0;
    for (std::uint64_t reach = 0; reach < span && size_ > 0; reach = (reach << 8) | 0xff, ++data_, --size_)
      v = (v << 8) | *data_;
    return T(std::uint64_t(lo) + (span == ~std::uint64_t(0) ? v : v % (span + 1)));
  }
  bool boolean() { return integral<std::uint8_t>() & 1; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

// One renderer per supported ISA, 1 MiB of budget (so that bigger inputs flush), one
// thread (libFuzzer runs one input at a time; threads would only add noise).
inline Renderer& renderer_for(std::uint8_t choice) {
  static const std::vector<std::unique_ptr<Renderer>> renderers = [] {
    std::vector<std::unique_ptr<Renderer>> r;
    for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon}) {
      if (!isa_supported(isa)) continue;
      RendererSettings s;
      s.max_width = s.max_height = kCanvas;
      s.threads = 1;
      s.bin_budget_bytes = std::size_t(1) << 20;
      s.isa = isa;
      std::unique_ptr<Renderer> one;
      if (!Renderer::create(s, one).ok()) std::abort();
      r.push_back(std::move(one));
    }
    return r;
  }();
  return *renderers[choice % renderers.size()];
}

// Renders a validated scene at (at most) kCanvas x kCanvas with the fast renderer and the
// reference. Their statuses may be errors (e.g. more lights than the fast path takes);
// what is tested is that neither crashes nor trips a sanitizer.
inline void render_both(Scene& scene, std::uint8_t choice) {
  scene.width = std::min(scene.width, kCanvas);
  scene.height = std::min(scene.height, kCanvas);
  if (!validate(scene).ok()) return;
  const Shading mode = Shading(choice % 3);
  std::vector<std::uint8_t> rgba(std::size_t(scene.width) * scene.height * 4);
  std::vector<float> depth(std::size_t(scene.width) * scene.height);
  std::vector<std::uint32_t> ids(std::size_t(scene.width) * scene.height);
  const ColorView color{rgba.data(), scene.width, scene.height, std::ptrdiff_t(scene.width) * 4};
  const DepthView depth_view{depth.data(), scene.width, scene.height, scene.width};
  const IdView id_view{ids.data(), scene.width, scene.height, scene.width};
  (void)renderer_for(choice / 3).render(scene, mode, color, depth_view, id_view);
  (void)render_reference(scene, mode, color, depth_view, id_view);
}

}  // namespace facet::fuzz
