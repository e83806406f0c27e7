// facet: a C++20 software rasterizer for embedding. Umbrella header of the core library.
#pragma once

#include "facet/builtin_scenes.hpp"
#include "facet/compare.hpp"
#include "facet/framebuffer.hpp"
#include "facet/prepared_scene.hpp"
#include "facet/raytrace.hpp"
#include "facet/reference.hpp"
#include "facet/renderer.hpp"
#include "facet/scene.hpp"
#include "facet/shading.hpp"
#include "facet/status.hpp"
