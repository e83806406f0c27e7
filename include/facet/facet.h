/* facet: the C API (C99) over the fast renderer (docs/design.md, "The C API").
 *
 * An opaque renderer made from settings, a scene made from plain arrays (copied and
 * validated once, when the scene is made), and frames rendered into caller-owned pixels
 * in any of the pixel formats of facet/framebuffer.hpp. Every function that can fail
 * returns a facet_status_code and, when `status` is not NULL, fills it with the code and
 * a message (what, where, why), truncated to fit. No function lets a C++ exception out.
 * Rendering makes no heap allocation after a renderer's first frame.
 *
 * Conventions are those of the C++ API (facet/scene.hpp): camera space x right, y up,
 * looking down +z; row-major 3x3 matrices applied to column vectors; triangles facing
 * along cross(v1 - v0, v2 - v0); normals per corner, indexed like OBJ. */
#ifndef FACET_H
#define FACET_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The codes of facet::StatusCode, in its order. */
typedef enum facet_status_code {
  FACET_OK = 0,
  FACET_INVALID_SCENE,     /* the scene failed validation; the message names model/triangle/light */
  FACET_INVALID_ARGUMENT,  /* a parameter is out of its documented range, or NULL */
  FACET_CAPACITY_EXCEEDED, /* a view or scene larger than the renderer was made for */
  FACET_UNSUPPORTED,       /* e.g. a tasking this build lacks */
  FACET_IO_ERROR,          /* not returned by this API (facet_io only) */
  FACET_PARSE_ERROR,       /* not returned by this API (facet_io only) */
  FACET_OUT_OF_MEMORY      /* an allocation failed */
} facet_status_code;

#define FACET_STATUS_MESSAGE_SIZE 256

/* A status: `message` is "" for FACET_OK, else NUL-terminated and at most
 * FACET_STATUS_MESSAGE_SIZE - 1 characters, ending in "..." when cut. */
typedef struct facet_status {
  facet_status_code code;
  char message[FACET_STATUS_MESSAGE_SIZE];
} facet_status;

/* The code's name, e.g. "invalid scene" (a static string). */
const char* facet_status_code_name(facet_status_code code);

/* ---- scenes ---------------------------------------------------------------------- */

typedef struct facet_vec3 {
  float x, y, z;
} facet_vec3;

typedef struct facet_color8 {
  uint8_t r, g, b;
} facet_color8;

typedef struct facet_triangle {
  uint32_t position[3]; /* indices into the model's positions */
  uint32_t normal[3];   /* indices into the model's normals */
  facet_color8 color;
} facet_triangle;

typedef struct facet_model {
  const char* name; /* may be NULL; shown in validation messages */
  const facet_vec3* positions;
  size_t position_count;
  const facet_vec3* normals;
  size_t normal_count;
  const facet_triangle* triangles;
  size_t triangle_count;
} facet_model;

/* Specular exponent meaning "no specular term" (facet::kMatte). */
#define FACET_MATTE (-1.0f)

typedef struct facet_instance {
  uint32_t model; /* index into the scene's models */
  facet_vec3 position;
  float orientation[3][3]; /* row-major rotation, model to world */
  float scale;             /* uniform, > 0 */
  float specular;          /* exponent s, or FACET_MATTE */
} facet_instance;

typedef enum facet_light_type {
  FACET_LIGHT_AMBIENT = 0,
  FACET_LIGHT_POINT,
  FACET_LIGHT_DIRECTIONAL,
  FACET_LIGHT_TYPE_MAX_ENUM = 0x7FFFFFFF /* not a type: see FACET_SHADING_MAX_ENUM */
} facet_light_type;

typedef struct facet_light {
  facet_light_type type;
  float intensity;
  facet_vec3 vector; /* position for point lights, direction toward the light for directional */
} facet_light;

typedef struct facet_camera {
  facet_vec3 position;
  float orientation[3][3]; /* world to camera is transpose(orientation) * translate(-position) */
} facet_camera;

/* A scene as plain arrays, all borrowed for the duration of facet_scene_create only. */
typedef struct facet_scene_desc {
  const facet_model* models;
  size_t model_count;
  const facet_instance* instances;
  size_t instance_count;
  const facet_light* lights;
  size_t light_count;
  facet_camera camera;
  facet_color8 background;
} facet_scene_desc;

typedef struct facet_scene facet_scene;

/* Copies `desc` into a new scene and validates it as facet::validate does (bounds per
 * model computed here). Errors: FACET_INVALID_ARGUMENT (NULL pointers, an array pointer
 * NULL with a non-zero count), FACET_INVALID_SCENE, FACET_OUT_OF_MEMORY. On error *out is
 * NULL. */
facet_status_code facet_scene_create(const facet_scene_desc* desc, facet_scene** out, facet_status* status);
void facet_scene_destroy(facet_scene* scene); /* NULL is a no-op */

/* ---- renderers ------------------------------------------------------------------- */

typedef struct facet_renderer_settings {
  int max_width, max_height; /* largest view facet_render accepts */
  int threads;               /* 0 = all cores; 1 = no worker threads */
  size_t bin_budget_bytes;   /* facet::RendererSettings::bin_budget_bytes */
  int any_pixel_format;      /* non-zero: views of every facet_pixel_format, not only RGBA8 */
} facet_renderer_settings;

/* The defaults of facet::RendererSettings. */
void facet_renderer_settings_default(facet_renderer_settings* settings);

typedef struct facet_renderer facet_renderer;

/* Errors: those of facet::Renderer::create. On error *out is NULL. */
facet_status_code facet_renderer_create(const facet_renderer_settings* settings, facet_renderer** out,
                                        facet_status* status);
void facet_renderer_destroy(facet_renderer* renderer); /* NULL is a no-op */
/* The bytes a renderer made with `settings` holds: facet::Renderer::memory_required plus
 * the C handle (a few bytes from operator new; the C API takes no allocator callbacks). */
facet_status_code facet_memory_required(const facet_renderer_settings* settings, size_t* bytes, facet_status* status);

/* ---- frames ---------------------------------------------------------------------- */

/* facet::Shading (facet/shading.hpp); FACET_CURVED is Shading::curved, Phong lit on the sphere
 * fitted to each triangle's corners and normals, a convex fit drawn as that sphere's patch
 * (docs/design.md section 2). */
typedef enum facet_shading {
  FACET_FLAT = 0,
  FACET_GOURAUD,
  FACET_PHONG,
  FACET_CURVED,
  /* Not a mode. It makes every value 0..INT_MAX one of the type, as Vulkan's *_MAX_ENUM do,
   * so that such a value from a C caller is refused (FACET_INVALID_ARGUMENT) rather than
   * undefined once C++ reads it: an enum without it holds only 0..3. */
  FACET_SHADING_MAX_ENUM = 0x7FFFFFFF
} facet_shading;

/* facet::PixelFormat, with its formulas (facet/framebuffer.hpp). */
typedef enum facet_pixel_format {
  FACET_RGBA8 = 0,
  FACET_BGRA8,
  FACET_RGB565,
  FACET_RGB565_DITHER,
  FACET_PIXEL_FORMAT_MAX_ENUM = 0x7FFFFFFF /* not a format: see FACET_SHADING_MAX_ENUM */
} facet_pixel_format;

typedef struct facet_color_view {
  void* pixels;
  int width, height;
  ptrdiff_t pitch_bytes; /* >= bytes per pixel * width */
  facet_pixel_format format;
} facet_color_view;

/* Optional depth planes: either pointer may be NULL (facet::DepthView). */
typedef struct facet_depth_view {
  float* inv_z; /* 1/z, 0 where nothing is drawn */
  ptrdiff_t pitch_floats;
  uint16_t* unorm16; /* round(65535 * min(1, 1/z)) */
  ptrdiff_t pitch_unorm16;
} facet_depth_view;

/* Renders `scene` into `color` (and `depth` when not NULL; the color view's size).
 * Errors: those of facet::Renderer::render, FACET_INVALID_ARGUMENT for a NULL renderer,
 * scene or color view. */
facet_status_code facet_render(facet_renderer* renderer, const facet_scene* scene, facet_shading shading,
                               const facet_color_view* color, const facet_depth_view* depth, facet_status* status);

/* One band of a larger frame (facet::FrameRegion): the views are the band's size and
 * receive columns [x, x + width) and rows [y, y + height) of a frame_width x frame_height
 * frame, the pixels facet_render of the whole frame gives there. x must be a multiple of
 * 64; the renderer's max_width x max_height bound the band, not the frame. */
typedef struct facet_band {
  int frame_width, frame_height;
  int x, y;
} facet_band;

/* facet_render of `band` (NULL: the whole frame, as facet_render). Errors: those of
 * facet_render, and facet::Renderer::render's for a bad band. */
facet_status_code facet_render_band(facet_renderer* renderer, const facet_scene* scene, facet_shading shading,
                                    const facet_color_view* color, const facet_depth_view* depth,
                                    const facet_band* band, facet_status* status);

#ifdef __cplusplus
}
#endif

#endif /* FACET_H */
