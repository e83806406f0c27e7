// Input to view changes (controls.hpp).
#include "controls.hpp"

#include <algorithm>
#include <cmath>

namespace facet::viewer {

const char kControlsHelp[] =
    "left drag / arrows: orbit; right drag: move the point light (W/S: away/closer); wheel: zoom; "
    "1 2 3 or F G P: flat, Gouraud, Phong; [ ]: divs; R: sphere mesh; Q or Esc: quit";

namespace {

constexpr double kRadiansPerPixel = 0.01;
constexpr double kRadiansPerKey = 5 * 3.14159265358979323846 / 180;

void step_divs(ViewState& s, int direction) {
  const int divs = s.tessellation.divs;
  int next = divs;
  if (direction > 0) {
    for (int d : kDivsSteps)
      if (d > divs) {
        next = d;
        break;
      }
  } else {
    for (int d : kDivsSteps)
      if (d < divs) next = d;
  }
  if (next != divs) s.tessellation.divs = next, s.scene_changed = true;
}

void next_rings(ViewState& s) {
  s.tessellation.rings = s.tessellation.rings == SphereRings::even_in_y       ? SphereRings::even_in_angle
                         : s.tessellation.rings == SphereRings::even_in_angle ? SphereRings::icosphere
                                                                              : SphereRings::even_in_y;
  s.scene_changed = true;
}

void move_light_along_view(ViewState& s, double amount) {
  const Camera c = camera_of(s.orbit);
  s.light = {s.light.x + amount * c.orientation.row[0].z, s.light.y + amount * c.orientation.row[1].z,
             s.light.z + amount * c.orientation.row[2].z};
}

}  // namespace

void handle_event(const SDL_Event& e, ViewState& s) {
  switch (e.type) {
    case SDL_QUIT: s.quit = true; break;
    case SDL_MOUSEMOTION:
      if (e.motion.state & SDL_BUTTON_LMASK)
        turn(s.orbit, e.motion.xrel * kRadiansPerPixel, -e.motion.yrel * kRadiansPerPixel);
      if (e.motion.state & SDL_BUTTON_RMASK) {
        // The book's viewport is 1 unit wide at depth 1 (design.md section 1), so at the
        // target's depth a pixel is distance / width world units: the light keeps pace with
        // the pointer there.
        const double scale = s.orbit.distance / std::max(s.width, 1);
        s.light = moved_in_view(s.orbit, s.light, e.motion.xrel * scale, -e.motion.yrel * scale);
      }
      break;
    case SDL_MOUSEWHEEL: s.orbit.distance = std::clamp(s.orbit.distance * std::pow(0.9, e.wheel.y), 1.5, 100.0); break;
    case SDL_KEYDOWN:
      switch (e.key.keysym.sym) {
        case SDLK_LEFT: turn(s.orbit, -kRadiansPerKey, 0); break;
        case SDLK_RIGHT: turn(s.orbit, kRadiansPerKey, 0); break;
        case SDLK_UP: turn(s.orbit, 0, -kRadiansPerKey); break;
        case SDLK_DOWN: turn(s.orbit, 0, kRadiansPerKey); break;
        case SDLK_1:
        case SDLK_f: s.shading = Shading::flat; break;
        case SDLK_2:
        case SDLK_g: s.shading = Shading::gouraud; break;
        case SDLK_3:
        case SDLK_p: s.shading = Shading::phong; break;
        case SDLK_LEFTBRACKET: step_divs(s, -1); break;
        case SDLK_RIGHTBRACKET: step_divs(s, +1); break;
        case SDLK_r: next_rings(s); break;
        case SDLK_w: move_light_along_view(s, 0.25); break;
        case SDLK_s: move_light_along_view(s, -0.25); break;
        case SDLK_q:
        case SDLK_ESCAPE: s.quit = true; break;
        default: break;
      }
      break;
    default: break;
  }
}

}  // namespace facet::viewer
