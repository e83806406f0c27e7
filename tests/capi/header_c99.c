/* facet/facet.h compiled alone as strict C99 (ctest test_capi_header_c99: -std=c99
 * -pedantic -Werror): every type used once, so a C++-only construct anywhere fails. */
#include "facet/facet.h"

int facet_header_c99_check(void);

int facet_header_c99_check(void) {
  facet_status status;
  facet_renderer_settings settings;
  facet_scene_desc desc;
  facet_color_view color;
  facet_depth_view depth;
  facet_triangle triangle = {{0, 1, 2}, {0, 0, 0}, {255, 0, 0}};
  facet_light light = {FACET_LIGHT_POINT, 0.5f, {1, 2, 3}};
  facet_instance instance;
  facet_model model;
  facet_shading shading = FACET_PHONG;
  facet_pixel_format format = FACET_RGB565_DITHER;
  facet_renderer* renderer = 0;
  facet_scene* scene = 0;
  (void)status;
  (void)settings;
  (void)desc;
  (void)color;
  (void)depth;
  (void)triangle;
  (void)light;
  (void)instance;
  (void)model;
  (void)renderer;
  (void)scene;
  return (int)shading + (int)format + FACET_STATUS_MESSAGE_SIZE + (int)FACET_MATTE;
}
