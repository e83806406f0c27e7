// facet: a C++20 software rasterizer for embedding. Umbrella header of the core library
// (CMake target facet::facet): scenes and borrowed scene views, validation, framebuffer views
// and the fast renderer.
// The book's scenes, the reference rasterizer, the ray tracer and the image metrics are in
// facet::reference (facet/builtin_scenes.hpp, reference.hpp, raytrace.hpp, compare.hpp);
// files and PNG in facet::io (facet/io.hpp).
#pragma once

#include "facet/framebuffer.hpp"
#include "facet/isa.hpp"
#include "facet/prepared_scene.hpp"
#include "facet/renderer.hpp"
#include "facet/scene.hpp"
#include "facet/scene_view.hpp"
#include "facet/shading.hpp"
#include "facet/status.hpp"
#include "facet/tasking.hpp"
