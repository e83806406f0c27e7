// What the viewer shows and how input changes it: SDL events in, a ViewState out. The
// interactive loop and the scripted one (script.hpp) both go through handle_event.
#pragma once

#include <SDL.h>

#include "facet/builtin_scenes.hpp"
#include "facet/shading.hpp"
#include "orbit.hpp"

namespace facet::viewer {

// The tessellations the divs keys step through (those of facet sweep).
constexpr int kDivsSteps[] = {4, 8, 15, 30, 60, 120, 240, 480};

struct ViewState {
  Orbit orbit;
  Vec3d light;  // the scene's first point light, in world space
  Shading shading = Shading::phong;
  BuiltinSceneOptions tessellation;
  int width = 600;             // the canvas in pixels, for mouse-to-world scales
  bool scene_changed = false;  // divs or rings changed: rebuild the scene before the next frame
  bool quit = false;
};

// Mouse: left drag orbits (dragging down or the Up key raises the camera over the target),
// right drag moves the light in the view plane, the wheel zooms. Keys: arrows orbit; 1 / 2 / 3 or F / G / P pick flat /
// Gouraud / Phong; [ and ] step divs through kDivsSteps; R cycles the sphere mesh (rings even in y, in angle,
// icosphere); W / S move the light away / toward the camera; Escape or Q quits.
void handle_event(const SDL_Event& event, ViewState& state);

// One line of the key help, for --help and the README.
extern const char kControlsHelp[];

}  // namespace facet::viewer
