// Golden images, as hashes: for every built-in fast-path scene, shading mode and ISA this
// CPU supports, at two sizes, a 64-bit FNV-1a hash of the frame's color, 1/z and id
// planes must equal the one stored in tests/golden/fast_path.txt. "Pixels unchanged" is
// then a ctest result, not a hand comparison of PNGs: a refactoring that moves one bit of
// one pixel fails here, naming the cell.
//
// Each cell is rendered twice, from the Scene and from its PreparedScene (normals made unit
// once per scene instead of per frame): the two must give the same hashes.
//
// A deliberate change of output re-baselines the file in the same commit, with the reason
// in the commit message:
//   FACET_GOLDEN_UPDATE=1 build/test_golden      (rewrites tests/golden/fast_path.txt)
// Cells of an ISA the CPU lacks keep their stored hash. The SSE4.2 and AVX2 builds start
// 1/sqrt from the hardware estimate (rsqrtps), whose bits differ between CPU vendors
// (docs/design.md section 10), so on a vendor other than the one that recorded the
// file those cells are reported and skipped; scalar and AVX-512 (vrsqrt14ps is specified
// bit-exactly) are checked on any x86-64 CPU.
//
// Each cell stores three hashes, of the color, the 1/z and the id plane, so that a
// failure says which plane moved. To see which pixels and by how much, dump the planes of
// two builds and compare them:
//   FACET_GOLDEN_DUMP=dir build/test_golden      (raw planes, one file per cell and plane)
//
// The project builds with -ffp-contract=off (docs/design.md section 10): every fused
// multiply-add is written out, so the optimized and the sanitizer builds give the same
// bits and every cell is checked in both.
#include <doctest/doctest.h>

#if defined(__x86_64__)
#include <cpuid.h>
#endif

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "facet/renderer.hpp"
#include "support/build_flavor.hpp"
#include "support/describe.hpp"
#include "support/frame_buffers.hpp"
#include "support/scene_cache.hpp"

using namespace facet;

namespace {

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};
constexpr Isa kIsas[] = {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon};

struct GoldenSize {
  int width, height, divs;
};
// The book's canvas at the book's tessellation, and a wide frame with small triangles (the
// cull's small-box path, many tiles, the block level).
constexpr GoldenSize kSizes[] = {{600, 600, 15}, {1920, 1080, 120}};

std::string golden_path() { return FACET_SOURCE_DIR "/tests/golden/fast_path.txt"; }

// The x86 CPU vendor; "aarch64" on AArch64, where the scalar row checks the same cells as
// on x86-64 (bit-identical: at the default quality the scalar row uses no hardware
// estimate, the one thing that differs) and the neon row has cells of its own.
std::string cpu_vendor() {
#if !defined(__x86_64__)
  return "aarch64";
#else
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(0, &a, &b, &c, &d)) return "unknown";
  char v[13] = {};
  std::memcpy(v, &b, 4);
  std::memcpy(v + 4, &d, 4);
  std::memcpy(v + 8, &c, 4);
  return v;
#endif
}

// Whether an ISA's output depends on the CPU vendor (hardware reciprocal square root
// estimates: rsqrtps is not specified bit-exactly, vrsqrt14ps is).
bool vendor_specific(Isa isa) { return isa == Isa::sse4_2 || isa == Isa::avx2; }

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

constexpr std::uint64_t kFnvBasis = 0xcbf29ce484222325ull;

std::string hex(std::uint64_t h) {
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(h));
  return s;
}

// "color depth ids": the three planes' hashes, in that order.
std::string frame_hashes(const facet::test::FrameBuffers& fb) {
  return hex(fnv1a(kFnvBasis, fb.color.data(), fb.color.size())) + ' ' +
         hex(fnv1a(kFnvBasis, fb.depth.data(), fb.depth.size() * sizeof(float))) + ' ' +
         hex(fnv1a(kFnvBasis, fb.ids.data(), fb.ids.size() * sizeof(std::uint32_t)));
}

// Which of the three planes differ between two frame_hashes strings.
std::string planes_differing(const std::string& a, const std::string& b) {
  static const char* const kPlane[] = {"color", "1/z", "ids"};
  std::string out;
  for (int p = 0; p < 3; ++p)
    if (a.compare(std::size_t(p) * 17, 16, b, std::size_t(p) * 17, 16) != 0)
      out += out.empty() ? kPlane[p] : std::string(", ") + kPlane[p];
  return out;
}

void dump_planes(const std::string& dir, std::string key, const facet::test::FrameBuffers& fb) {
  for (char& c : key)
    if (c == ' ') c = '_';
  auto write = [&](const char* ext, const void* data, std::size_t bytes) {
    std::ofstream out(dir + "/" + key + ext, std::ios::binary | std::ios::trunc);
    out.write(static_cast<const char*>(data), std::streamsize(bytes));
    REQUIRE_MESSAGE(out.good(), "could not write ", dir, "/", key, ext);
  };
  write(".rgba", fb.color.data(), fb.color.size());
  write(".depth", fb.depth.data(), fb.depth.size() * sizeof(float));
  write(".ids", fb.ids.data(), fb.ids.size() * sizeof(std::uint32_t));
}

std::string cell_key(std::string_view scene, const GoldenSize& size, Shading mode, Isa isa) {
  std::ostringstream k;
  k << scene << ' ' << size.width << 'x' << size.height << ' ' << size.divs << ' ' << to_string(mode) << ' '
    << to_string(isa);
  return k.str();
}

struct GoldenFile {
  std::string vendor;
  std::map<std::string, std::string> hashes;  // cell key -> 16 hex digits
};

GoldenFile read_golden() {
  GoldenFile g;
  std::ifstream in(golden_path());
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("# vendor: ", 0) == 0) g.vendor = line.substr(10);
    if (line.empty() || line[0] == '#') continue;
    // "<key> <color> <depth> <ids>": the key is everything before the last three fields.
    const std::size_t fields = 3 * 17;
    if (line.size() > fields && line[line.size() - fields] == ' ')
      g.hashes[line.substr(0, line.size() - fields)] = line.substr(line.size() - fields + 1);
  }
  return g;
}

}  // namespace

TEST_CASE("the fast path's color, 1/z and ids match the golden hashes") {
  const bool update = std::getenv("FACET_GOLDEN_UPDATE") != nullptr;
  const char* dump_dir = std::getenv("FACET_GOLDEN_DUMP");
  REQUIRE_MESSAGE(!(update && facet::test::kSanitized), "re-baseline from the optimized build, not a sanitizer build");
  GoldenFile golden = read_golden();
  if (!update) REQUIRE_MESSAGE(!golden.hashes.empty(), "no golden hashes in ", golden_path());
  const std::string vendor = cpu_vendor();
  const bool same_vendor = golden.vendor == vendor;
  if (!update && !same_vendor)
    MESSAGE("golden hashes were recorded on ", golden.vendor, ", this CPU is ", vendor,
            ": sse4.2 and avx2 cells are skipped (vendor-specific rsqrt estimates)");

  int checked = 0;
  for (Isa isa : kIsas) {
    if (!isa_supported(isa)) {
      MESSAGE("this CPU lacks ", to_string(isa), ": its golden cells are not checked");
      continue;
    }
    if (!update && !same_vendor && vendor_specific(isa)) continue;
    RendererSettings settings;
    settings.max_width = 1920;
    settings.max_height = 1080;
    settings.threads = 2;
    settings.isa = isa;
    std::unique_ptr<Renderer> renderer;
    const Status created = Renderer::create(settings, renderer);
    REQUIRE_MESSAGE(created.ok(), facet::test::describe(created));
    for (const GoldenSize& size : kSizes) {
      for (std::string_view scene_name : facet::test::kFastPathScenes) {
        const Scene& scene = facet::test::builtin_scene(scene_name, size.divs);
        facet::PreparedScene prepared;  // its cached unit normals must give the same bits
        REQUIRE(facet::PreparedScene::prepare(scene, prepared).ok());
        for (Shading mode : kModes) {
          const std::string key = cell_key(scene_name, size, mode, isa);
          facet::test::FrameBuffers fb(size.width, size.height);
          fb.fill(0x5A, -7.0f, 0xDEADBEEF);  // a pixel left unwritten cannot pass for a cleared one
          const Status st = renderer->render(scene, mode, fb.color_view(), fb.depth_view(), fb.id_view());
          REQUIRE_MESSAGE(st.ok(), key, ": ", facet::test::describe(st));
          const std::string h = frame_hashes(fb);
          if (dump_dir) dump_planes(dump_dir, key, fb);
          fb.fill(0x5A, -7.0f, 0xDEADBEEF);
          const Status prepared_st =
              renderer->render(prepared, mode, fb.color_view(), fb.depth_view(), fb.id_view());
          REQUIRE_MESSAGE(prepared_st.ok(), key, " (prepared): ", facet::test::describe(prepared_st));
          CHECK_MESSAGE(frame_hashes(fb) == h, key, ": the prepared scene gives other pixels than the plain one");
          if (update) {
            golden.hashes[key] = h;
            continue;
          }
          const auto it = golden.hashes.find(key);
          CHECK_MESSAGE(it != golden.hashes.end(), "no golden hash for ", key);
          if (it != golden.hashes.end())
            CHECK_MESSAGE(it->second == h, key, ": ", planes_differing(it->second, h), " differ (hashes ", h,
                          ", golden ", it->second, ")");
          ++checked;
        }
      }
    }
  }
  if (update) {
    std::ofstream out(golden_path(), std::ios::trunc);
    out << "# Golden hashes of the fast path's output (tests/test_golden.cpp): FNV-1a 64 of the\n"
           "# RGBA8 color, of the 1/z floats and of the ids of one frame (in that order), per scene,\n"
           "# size, divs, mode, ISA.\n"
           "# Regenerate only for a deliberate change of output, and say why in the commit:\n"
           "#   FACET_GOLDEN_UPDATE=1 build/test_golden\n"
        << "# vendor: " << (vendor == "aarch64" ? golden.vendor : vendor) << "\n";  // the x86 cells' vendor
    for (const auto& [key, h] : golden.hashes) out << key << ' ' << h << '\n';
    REQUIRE_MESSAGE(out.good(), "could not write ", golden_path());
    MESSAGE("wrote ", golden.hashes.size(), " golden hashes to ", golden_path());
  } else {
    CHECK(checked > 0);
  }
}
