#include "tile/tile_hash.hpp"

#include <cstring>

namespace facet::pipeline {

namespace {

// wyhash's folded multiply (the 128-bit product's halves xored): one multiplication mixes
// 16 bytes into the state. Treated as a random function of its input, two different
// inputs hash alike with probability 2^-64 (docs/design.md, "Unchanged tiles").
__extension__ typedef unsigned __int128 Wide;

constexpr std::uint64_t kP0 = 0xa0761d6478bd642full, kP1 = 0xe7037ed1a0b428dbull, kP2 = 0x8ebc6af09c88c6e3ull;

inline std::uint64_t fold(std::uint64_t a, std::uint64_t b) {
  const Wide r = Wide(a) * Wide(b);
  return std::uint64_t(r) ^ std::uint64_t(r >> 64);
}

class Hasher {
 public:
  explicit Hasher(std::uint64_t seed) : h_(seed) {}
  // `n` bytes, n a multiple of 4; a 4-byte tail is zero-extended (the length is hashed
  // by the caller where it varies).
  void bytes(const void* p, std::size_t n) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (; n >= 16; c += 16, n -= 16) {
      std::uint64_t a, b;
      std::memcpy(&a, c, 8);
      std::memcpy(&b, c + 8, 8);
      h_ = fold(a ^ kP0, b ^ h_ ^ kP1);
    }
    if (n) {
      std::uint64_t w[2] = {0, 0};
      std::memcpy(w, c, n);
      h_ = fold(w[0] ^ kP0 ^ n, w[1] ^ h_ ^ kP1);
    }
  }
  void word(std::uint64_t w) { h_ = fold(w ^ kP0, h_ ^ kP2); }
  std::uint64_t finish() const { return fold(h_ ^ kP1, h_ ^ kP2 ^ kP0); }

 private:
  std::uint64_t h_;
};

}  // namespace

std::uint64_t tile_frame_seed(const TileFrame& f, const simd::LightKey& key) {
  const simd::LightSet& l = *f.lights;
  Hasher h(kP2);
  h.word(std::uint64_t(f.shading) | std::uint64_t(f.background) << 8 | std::uint64_t(std::uint8_t(key.points)) << 40 |
         std::uint64_t(std::uint8_t(key.directionals)) << 48 | std::uint64_t(key.specular) << 56);
  h.word(std::uint64_t(std::uint32_t(l.points)) | std::uint64_t(std::uint32_t(l.directionals)) << 32);
  h.bytes(&l.ambient, sizeof l.ambient);
  h.bytes(l.point_pos, sizeof(float) * 3 * std::size_t(l.points));
  h.bytes(l.point_intensity, sizeof(float) * std::size_t(l.points));
  h.bytes(l.dir_vec, sizeof(float) * 3 * std::size_t(l.directionals));
  h.bytes(l.dir_intensity, sizeof(float) * std::size_t(l.directionals));
  return h.finish();
}

std::uint64_t tile_input_hash(const TileFrame& f, int tile, std::uint64_t seed) {
  static_assert(sizeof(RasterRecord) % 16 == 0, "raster records hash in whole 16-byte steps");
  Hasher h(seed);
  const ShadeStore& s = f.store;
  const std::size_t plane_bytes = s.planes ? sizeof(float) * std::size_t(s.plane_stride) : 0;
  std::uint64_t count = 0;
  for (std::uint32_t b = f.bins->head(tile); b != TileBins::kNone; b = f.bins->block(b).next) {
    const BinBlock& block = f.bins->block(b);
    for (std::uint32_t k = 0; k < block.count; ++k) {
      const std::uint32_t t = block.entry[k];
      h.bytes(&f.raster[t], sizeof(RasterRecord));
      if (plane_bytes) h.bytes(s.plane_block(t), plane_bytes);
      if (s.curved) {  // the sphere and its patch (a patch's raster record does not hold them)
        float sphere[ShadeStore::kCurvedFields];
        for (int k = 0; k < ShadeStore::kCurvedFields; ++k) sphere[k] = s.curved_field(k)[t];
        h.bytes(sphere, sizeof sphere);
        h.bytes(s.patch_block(t), sizeof(float) * ShadeStore::kPatchFloats);
      }
      const float spec = s.specular ? s.specular[t] : 0.0f, cut = s.specular_cut ? s.specular_cut[t] : 0.0f;
      std::uint32_t rest[4] = {s.rgba[t], s.id[t], 0, 0};
      std::memcpy(&rest[2], &spec, 4);
      std::memcpy(&rest[3], &cut, 4);
      h.bytes(rest, sizeof rest);
    }
    count += block.count;
  }
  h.word(count);
  return h.finish();
}

}  // namespace facet::pipeline
