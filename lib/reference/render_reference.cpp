// The reference rasterizer's frame: validation, clearing, and per triangle in submission
// order: camera-space transform, back-face cull, lighting setup, near clip, projection,
// coverage, depth test, shading. Written for clarity; see reference.hpp for the rules.
//
// ReferenceStats, exactly: triangles_in counts every model triangle of every instance;
// triangles_culled those rejected by the camera-space back-face / zero-area test;
// triangles_clipped those with a corner nearer than z = 1 of which a part survives;
// triangles_rasterized the screen triangles handed to coverage after clipping (a triangle
// split by the near plane counts twice, one wholly nearer than z = 1 not at all);
// fragments_shaded the pixels that passed the depth test, overdraw included; patches the
// curved triangles drawn as sphere patches (a back face among them is not in
// triangles_culled).
#include "facet/reference.hpp"

#include <string>
#include <new>
#include <vector>

#include "reference/camera_vertex.hpp"
#include "reference/clip_near.hpp"
#include "reference/curved_surface.hpp"
#include "reference/illumination.hpp"
#include "reference/projection.hpp"
#include "reference/raster_triangle.hpp"
#include "reference/shade.hpp"
#include "reference/sphere_patch.hpp"

namespace facet {
namespace {

using namespace reference;

void clear(const Scene& scene, const ColorView& color, const IdView& ids) {
  for (int y = 0; y < color.height; ++y) {
    std::uint8_t* row = color.row(y);
    for (int x = 0; x < color.width; ++x) {
      row[4 * x + 0] = scene.background.r;
      row[4 * x + 1] = scene.background.g;
      row[4 * x + 2] = scene.background.b;
      row[4 * x + 3] = 0;
    }
    if (ids.ids)
      for (int x = 0; x < ids.width; ++x) ids.row(y)[x] = 0;
  }
}

// One instance's positions and unit normals in camera space.
struct CameraSpaceModel {
  std::vector<glm::dvec3> positions, normals;
};

void transform_instance(const Scene& scene, const Instance& instance, CameraSpaceModel& out) {
  const Model& model = scene.models[instance.model];
  const glm::dmat4 world_to_cam = world_to_camera(scene.camera);
  const glm::dmat4 to_camera = world_to_cam * instance_to_world(instance);
  const glm::dmat3 normal_to_camera = glm::dmat3(world_to_cam) * normal_to_world(instance);
  out.positions.resize(model.positions.size());
  out.normals.resize(model.normals.size());
  for (std::size_t i = 0; i < model.positions.size(); ++i)
    out.positions[i] = glm::dvec3(to_camera * glm::dvec4(to_dvec3(model.positions[i]), 1.0));
  // Corner normals are made unit here, so that interpolation (Phong) and the flat mean
  // weight every corner equally whatever length the model stored.
  for (std::size_t i = 0; i < model.normals.size(); ++i)
    out.normals[i] = glm::normalize(normal_to_camera * to_dvec3(model.normals[i]));
}

// Back faces and zero-area triangles: the triangle faces along n = cross(v1 - v0, v2 - v0)
// and the viewer sits at the origin, so it is visible only if <n, v0 - 0> < 0. Exact
// degenerates (the sphere's pole triangles) give n = 0 and are rejected here too.
bool faces_away_or_degenerate(const CameraTriangle& t) {
  const glm::dvec3 n = glm::cross(t[1].position - t[0].position, t[2].position - t[0].position);
  return glm::dot(n, t[0].position) >= 0;
}

// Per-pixel state of a frame: the double 1/z buffer the depth test runs on, and the views.
struct Target {
  const ColorView& color;
  const IdView& ids;
  std::vector<double> inv_z;

  // The depth test: whether a fragment at 1/z = iz is strictly closer than what pixel
  // (px, py) holds (the first of equals wins); if so it takes the pixel's 1/z.
  bool closer(int px, int py, double iz) {
    double& stored = inv_z[std::size_t(py) * std::size_t(color.width) + std::size_t(px)];
    if (!(iz > stored)) return false;
    stored = iz;
    return true;
  }
  // The pixel's color (alpha 255) and id.
  void write(int px, int py, Color8 material, double illumination, std::uint32_t id) {
    const auto rgb = modulate(material, illumination);
    std::uint8_t* pixel = color.row(py) + 4 * px;
    pixel[0] = rgb[0], pixel[1] = rgb[1], pixel[2] = rgb[2], pixel[3] = 255;
    if (ids.ids) ids.row(py)[px] = id;
  }
};

Status render_reference_unguarded(const Scene& scene, Shading shading, const ColorView& color,
                                  const DepthView& depth, const IdView& ids, ReferenceStats* stats_out) {
  if (Status s = validate(scene); !s.ok()) return s;
  if (Status s = check_rgba8_views(color, depth, ids, "the reference renderer"); !s.ok()) return s;

  const int width = color.width, height = color.height;
  clear(scene, color, ids);
  Target target{color, ids, std::vector<double>(std::size_t(width) * std::size_t(height), 0.0)};
  const CameraSpaceLights lights = lights_in_camera_space(scene);
  ReferenceStats stats;
  CameraSpaceModel camera_model;

  for (std::size_t instance_index = 0; instance_index < scene.instances.size(); ++instance_index) {
    const Instance& instance = scene.instances[instance_index];
    const Model& model = scene.models[instance.model];
    const std::uint32_t id = std::uint32_t(instance_index + 1);
    const double specular = instance.specular;
    transform_instance(scene, instance, camera_model);

    for (const Triangle& triangle : model.triangles) {
      ++stats.triangles_in;
      CameraTriangle corners;
      for (int i = 0; i < 3; ++i)
        corners[i] = {camera_model.positions[triangle.position[i]], camera_model.normals[triangle.normal[i]], 0.0};
      CurvedSphere sphere;  // of the original triangle, shared by its clipped pieces
      SpherePatch patch;
      bool patched = false;
      if (shading == Shading::curved) {
        sphere = fit_sphere(corners);
        patched = make_sphere_patch(sphere, corners, width, height, patch);
      }
      // A sphere patch first, whichever way the triangle faces; then a front face's mesh,
      // as for any triangle (its chord lies inside the sphere: it wins no pixel the patch
      // covers, save for rounding, and covers any gap between patches).
      if (patched) {
        ++stats.patches;
        for (int py = patch.y0; py <= patch.y1; ++py)
          for (int px = patch.x0; px <= patch.x1; ++px) {
            glm::dvec3 point;
            if (!patch_hit(patch, px, py, width, height, point)) continue;
            if (!target.closer(px, py, 1.0 / point.z)) continue;
            ++stats.fragments_shaded;
            target.write(px, py, triangle.color,
                         phong_illumination(lights, point, (point - patch.center) / patch.radius, specular), id);
          }
      }
      if (faces_away_or_degenerate(corners)) {
        if (!patched) ++stats.triangles_culled;
        continue;
      }
      double flat = 0;
      if (shading == Shading::flat) flat = flat_illumination(lights, corners, specular);
      if (shading == Shading::gouraud) light_corners(lights, corners, specular);

      std::array<CameraTriangle, 2> pieces;
      const int piece_count = clip_near(corners, pieces);
      const bool crosses_near = corners[0].position.z < kNearZ || corners[1].position.z < kNearZ ||
                                corners[2].position.z < kNearZ;
      if (crosses_near && piece_count > 0) ++stats.triangles_clipped;

      for (int k = 0; k < piece_count; ++k) {
        const CameraTriangle& piece = pieces[k];
        ++stats.triangles_rasterized;
        const double inv_z_corner[3] = {1.0 / piece[0].position.z, 1.0 / piece[1].position.z,
                                        1.0 / piece[2].position.z};
        rasterize_triangle(project(piece, width, height), width, height,
                           [&](int px, int py, const Barycentric& b) {
          // 1/z is linear in screen space; attributes a interpolate as (sum l_i a_i / z_i) / (1/z).
          const double w[3] = {b.l[0] * inv_z_corner[0], b.l[1] * inv_z_corner[1], b.l[2] * inv_z_corner[2]};
          const double inv_z = w[0] + w[1] + w[2];
          if (!target.closer(px, py, inv_z)) return;
          ++stats.fragments_shaded;

          double illumination = flat;
          if (shading == Shading::gouraud) {
            illumination = (w[0] * piece[0].illumination + w[1] * piece[1].illumination +
                            w[2] * piece[2].illumination) / inv_z;
          } else if (shading == Shading::phong || shading == Shading::curved) {
            glm::dvec3 normal = (w[0] * piece[0].normal + w[1] * piece[1].normal + w[2] * piece[2].normal) / inv_z;
            glm::dvec3 point = point_at_pixel(px, py, inv_z, width, height);
            if (shading == Shading::curved) {
              glm::dvec3 surface_point, surface_normal;
              if (curved_point(sphere, point, surface_point, surface_normal))
                point = surface_point, normal = surface_normal;
            }
            illumination = phong_illumination(lights, point, normal, specular);
          }
          target.write(px, py, triangle.color, illumination, id);
        });
      }
    }
  }

  if (depth.inv_z)
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) depth.row(y)[x] = float(target.inv_z[std::size_t(y) * width + x]);
  if (stats_out) *stats_out = stats;
  return Status::success();
}

}  // namespace

Status render_reference(const Scene& scene, Shading shading, const ColorView& color,
                        const DepthView& depth, const IdView& ids, ReferenceStats* stats_out) {
  try {
    return render_reference_unguarded(scene, shading, color, depth, ids, stats_out);
  } catch (const std::bad_alloc&) {  // its 1/z buffer and one model's corners in camera space
    return Status::error(StatusCode::out_of_memory, "render_reference: out of memory");
  }
}

}  // namespace facet
