// The scripted input (script.hpp).
#include "script.hpp"

#include <SDL.h>

namespace facet::viewer {

namespace {

bool key(SDL_Keycode sym) {
  SDL_Event e{};
  e.type = SDL_KEYDOWN;
  e.key.state = SDL_PRESSED;
  e.key.keysym.sym = sym;
  return SDL_PushEvent(&e) == 1;
}

bool drag(Uint32 buttons, int dx, int dy) {
  SDL_Event e{};
  e.type = SDL_MOUSEMOTION;
  e.motion.state = buttons;
  e.motion.xrel = dx;
  e.motion.yrel = dy;
  return SDL_PushEvent(&e) == 1;
}

}  // namespace

bool push_scripted_events(int frame) {
  switch (frame) {
    case 1: return key(SDLK_g);
    case 2: return key(SDLK_RIGHTBRACKET);
    case 3: return drag(SDL_BUTTON_LMASK, 40, 12);
    case 4: return key(SDLK_RIGHT);
    case 5: return drag(SDL_BUTTON_RMASK, -80, 40);
    case 6: return key(SDLK_p);
    default: return true;
  }
}

}  // namespace facet::viewer
