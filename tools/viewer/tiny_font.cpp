// The 3x5 font (tiny_font.hpp).
#include "tiny_font.hpp"

#include <algorithm>

namespace facet::viewer {

namespace {

// 15 bits a glyph, five rows of three from the top, the leftmost pixel the high bit of
// its row (so the binary literal reads as the picture).
struct Glyph {
  char c;
  std::uint16_t bits;
};

constexpr Glyph kGlyphs[] = {
    {'0', 0b111'101'101'101'111}, {'1', 0b010'110'010'010'111}, {'2', 0b111'001'111'100'111},
    {'3', 0b111'001'111'001'111}, {'4', 0b101'101'111'001'001}, {'5', 0b111'100'111'001'111},
    {'6', 0b111'100'111'101'111}, {'7', 0b111'001'001'001'001}, {'8', 0b111'101'111'101'111},
    {'9', 0b111'101'111'001'111}, {'.', 0b000'000'000'000'010}, {'-', 0b000'000'111'000'000},
    {':', 0b000'010'000'010'000}, {'A', 0b010'101'111'101'101}, {'C', 0b111'100'100'100'111},
    {'D', 0b110'101'101'101'110}, {'E', 0b111'100'110'100'111}, {'F', 0b111'100'110'100'100},
    {'G', 0b111'100'101'101'111}, {'H', 0b101'101'111'101'101}, {'I', 0b111'010'010'010'111},
    {'L', 0b100'100'100'100'111}, {'M', 0b101'111'111'101'101}, {'N', 0b110'101'101'101'101},
    {'O', 0b111'101'101'101'111}, {'P', 0b111'101'111'100'100}, {'R', 0b110'101'110'101'101},
    {'S', 0b111'100'111'001'111}, {'T', 0b111'010'010'010'010}, {'U', 0b101'101'101'101'111},
    {'V', 0b101'101'101'101'010}, {'Y', 0b101'101'010'010'010},
};

std::uint16_t bits_of(char c) {
  for (const Glyph& g : kGlyphs)
    if (g.c == c) return g.bits;
  return 0;
}

}  // namespace

int text_width(std::string_view text, int scale) {
  return text.empty() ? 0 : int(text.size()) * (kGlyphWidth + 1) * scale - scale;
}

void draw_text(const ColorView& color, int x, int y, int scale, std::string_view text, std::uint8_t r, std::uint8_t g,
               std::uint8_t b) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::uint16_t bits = bits_of(text[i]);
    const int left = x + int(i) * (kGlyphWidth + 1) * scale;
    for (int row = 0; row < kGlyphHeight; ++row)
      for (int col = 0; col < kGlyphWidth; ++col) {
        if (((bits >> (14 - (row * kGlyphWidth + col))) & 1) == 0) continue;
        for (int py = y + row * scale; py < y + (row + 1) * scale; ++py) {
          if (py < 0 || py >= color.height) continue;
          for (int px = left + col * scale; px < left + (col + 1) * scale; ++px) {
            if (px < 0 || px >= color.width) continue;
            std::uint8_t* p = color.row(py) + 4 * px;
            p[0] = r, p[1] = g, p[2] = b, p[3] = 255;
          }
        }
      }
  }
}

void darken(const ColorView& color, int x0, int y0, int x1, int y1) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, color.width), y1 = std::min(y1, color.height);
  for (int py = y0; py < y1; ++py)
    for (int px = x0; px < x1; ++px) {
      std::uint8_t* p = color.row(py) + 4 * px;
      p[0] = std::uint8_t(p[0] / 4), p[1] = std::uint8_t(p[1] / 4), p[2] = std::uint8_t(p[2] / 4), p[3] = 255;
    }
}

}  // namespace facet::viewer
