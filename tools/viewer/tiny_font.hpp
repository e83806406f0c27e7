// Text on the framebuffer for a program without a font library: a 3x5 pixel font of the
// digits, '.', '-', ':' and the capitals the viewer's status line uses.
#pragma once

#include <cstdint>
#include <string_view>

#include "facet/framebuffer.hpp"

namespace facet::viewer {

constexpr int kGlyphWidth = 3, kGlyphHeight = 5;

// Width and height in pixels of `text` drawn at `scale` (each font pixel a scale x scale
// square, one font pixel between characters).
int text_width(std::string_view text, int scale);
constexpr int text_height(int scale) { return kGlyphHeight * scale; }

// Draws `text` into the RGBA8 view `color` in (r, g, b), its top-left corner at (x, y).
// Characters the font lacks are blank; whatever falls outside the view is clipped.
void draw_text(const ColorView& color, int x, int y, int scale, std::string_view text, std::uint8_t r, std::uint8_t g,
               std::uint8_t b);

// Darkens the rectangle [x0, x1) x [y0, y1) to a quarter (a backdrop that keeps text
// legible on any image), clipped to the view.
void darken(const ColorView& color, int x0, int y0, int x1, int y1);

}  // namespace facet::viewer
