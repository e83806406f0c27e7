#include "scene_draw.hpp"

#include <cmath>
#include <cstdint>
#include <map>
#include <tuple>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include "shaders.hpp"

namespace facet::peer {
namespace {

struct D3 {
  double x = 0, y = 0, z = 0;
};
D3 d3(Vec3 v) { return {v.x, v.y, v.z}; }
D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 operator*(double s, D3 a) { return {s * a.x, s * a.y, s * a.z}; }
D3 normalized(D3 a) { return (1.0 / std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z)) * a; }

using M3 = double[3][3];
void load(const Mat3& m, M3& out) {
  for (int r = 0; r < 3; ++r) out[r][0] = m.row[r].x, out[r][1] = m.row[r].y, out[r][2] = m.row[r].z;
}
// transpose(a) * b
void mul_transposed(const M3& a, const M3& b, M3& out) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[r][c] = a[0][r] * b[0][c] + a[1][r] * b[1][c] + a[2][r] * b[2][c];
}
D3 mul_transposed(const M3& a, D3 v) {
  return {a[0][0] * v.x + a[1][0] * v.y + a[2][0] * v.z, a[0][1] * v.x + a[1][1] * v.y + a[2][1] * v.z,
          a[0][2] * v.x + a[1][2] * v.y + a[2][2] * v.z};
}

void push(std::vector<float>& out, D3 v) { out.insert(out.end(), {float(v.x), float(v.y), float(v.z)}); }
void push(std::vector<float>& out, Color8 c) { out.insert(out.end(), {float(c.r), float(c.g), float(c.b)}); }

// Vertex data of one model: floats position, normal, color (and centroid when flat) side
// by side per vertex, and the indices when the model is drawn indexed.
struct VertexData {
  std::vector<float> floats;
  std::vector<std::uint32_t> indices;
};

VertexData flat_vertices(const Model& m) {
  VertexData out;
  out.floats.reserve(m.triangles.size() * 3 * 12);
  for (const Triangle& t : m.triangles) {
    D3 p[3], mean;
    for (int k = 0; k < 3; ++k) {
      p[k] = d3(m.positions[t.position[k]]);
      mean = mean + normalized(d3(m.normals[t.normal[k]]));
    }
    // The camera-space mean of section 2 equals the model-space one carried over: the
    // normal matrix is a rotation, which keeps lengths and means.
    const D3 normal = normalized(mean);
    const D3 centroid = (1.0 / 3.0) * (p[0] + p[1] + p[2]);
    for (int k = 0; k < 3; ++k) {
      push(out.floats, p[k]);
      push(out.floats, normal);
      push(out.floats, t.color);
      push(out.floats, centroid);
    }
  }
  return out;
}

VertexData shared_vertices(const Model& m) {
  VertexData out;
  std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, std::uint32_t> slot;
  out.indices.reserve(m.triangles.size() * 3);
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t rgb = std::uint32_t(t.color.r) << 16 | std::uint32_t(t.color.g) << 8 | t.color.b;
      const auto [it, added] = slot.try_emplace({t.position[k], t.normal[k], rgb}, std::uint32_t(slot.size()));
      if (added) {
        push(out.floats, d3(m.positions[t.position[k]]));
        push(out.floats, d3(m.normals[t.normal[k]]));
        push(out.floats, t.color);
      }
      out.indices.push_back(it->second);
    }
  return out;
}

// The same corners without the index buffer: each triangle's three vertices written out.
VertexData unrolled(const VertexData& shared, std::size_t floats_per_vertex) {
  VertexData out;
  out.floats.reserve(shared.indices.size() * floats_per_vertex);
  for (std::uint32_t i : shared.indices)
    out.floats.insert(out.floats.end(), shared.floats.begin() + std::ptrdiff_t(i * floats_per_vertex),
                      shared.floats.begin() + std::ptrdiff_t((i + 1) * floats_per_vertex));
  return out;
}

// A vertex array over `data` (and its index buffer when it has indices): `attributes`
// vec3 attributes side by side, `stride` bytes a vertex.
unsigned upload_vertices(const VertexData& data, unsigned attributes, GLsizei stride) {
  GLuint vertex_array = 0, vertex_buffer = 0, index_buffer = 0;
  glGenVertexArrays(1, &vertex_array);
  glBindVertexArray(vertex_array);
  glGenBuffers(1, &vertex_buffer);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.floats.size() * sizeof(float)), data.floats.data(), GL_STATIC_DRAW);
  for (unsigned a = 0; a < attributes; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(a * 3 * sizeof(float)));
  }
  if (!data.indices.empty()) {
    glGenBuffers(1, &index_buffer);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(data.indices.size() * sizeof(std::uint32_t)),
                 data.indices.data(), GL_STATIC_DRAW);
  }
  return vertex_array;
}

void set_matrix(float out[9], const M3& m) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = float(m[r][c]);
}

}  // namespace

Status SceneDraw::upload(const Scene& scene, Shading mode, int width, int height) {
  int points = 0, directionals = 0;
  for (const Light& light : scene.lights)
    points += light.type == LightType::point, directionals += light.type == LightType::directional;
  if (points > 16 || directionals > 16)
    return Status::error(StatusCode::capacity_exceeded, "the scene has " + std::to_string(points) + " point and " +
                                                            std::to_string(directionals) +
                                                            " directional lights; the shaders take at most 16 of each");
  unsigned program = 0;
  if (Status s = build_program(mode, points, directionals, program); !s.ok()) return s;
  program_ = program;
  glUseProgram(program);
  const bool flat = mode == Shading::flat;
  const GLsizei stride = GLsizei((flat ? 12 : 9) * sizeof(float));
  for (const Model& model : scene.models) {
    ModelBuffers buffers;
    if (flat) {
      buffers.arrays_vao = upload_vertices(flat_vertices(model), 4, stride);
      buffers.arrays_count = int(model.triangles.size() * 3);
    } else {
      const VertexData shared = shared_vertices(model);
      buffers.indexed_vao = upload_vertices(shared, 3, stride);
      buffers.indexed_count = int(shared.indices.size());
      buffers.arrays_vao = upload_vertices(unrolled(shared, 9), 3, stride);
      buffers.arrays_count = int(shared.indices.size());
    }
    models_.push_back(buffers);
  }
  glBindVertexArray(0);

  // World to camera is transpose(O) * translate(-C); model to world translate(p) * R * scale(s).
  M3 camera;
  load(scene.camera.orientation, camera);
  const D3 eye = d3(scene.camera.position);
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& instance = scene.instances[i];
    M3 rotation, normal;
    load(instance.orientation, rotation);
    mul_transposed(camera, rotation, normal);
    M3 position = {};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) position[r][c] = normal[r][c] * double(instance.scale);
    InstanceDraw draw;
    draw.model = int(instance.model);
    set_matrix(draw.position_matrix, position);
    set_matrix(draw.normal_matrix, normal);
    const D3 t = mul_transposed(camera, d3(instance.position) - eye);
    draw.translation[0] = float(t.x), draw.translation[1] = float(t.y), draw.translation[2] = float(t.z);
    draw.specular = instance.specular;
    // The PNG alpha convention of `facet render`: 255 - ((id - 1) mod 255), id = index + 1.
    draw.alpha = float(255 - i % 255) / 255.0f;
    instances_.push_back(draw);
  }

  float ambient = 0;
  std::vector<float> point_position, point_intensity, directional_vector, directional_intensity;
  for (const Light& light : scene.lights) {
    if (light.type == LightType::ambient) ambient += light.intensity;
    if (light.type == LightType::point) {
      push(point_position, mul_transposed(camera, d3(light.vector) - eye));
      point_intensity.push_back(light.intensity);
    }
    if (light.type == LightType::directional) {
      push(directional_vector, mul_transposed(camera, d3(light.vector)));
      directional_intensity.push_back(light.intensity);
    }
  }
  glUniform1f(glGetUniformLocation(program, "u_ambient"), ambient);
  if (points) {
    glUniform3fv(glGetUniformLocation(program, "u_point_position"), points, point_position.data());
    glUniform1fv(glGetUniformLocation(program, "u_point_intensity"), points, point_intensity.data());
  }
  if (directionals) {
    glUniform3fv(glGetUniformLocation(program, "u_directional_vector"), directionals, directional_vector.data());
    glUniform1fv(glGetUniformLocation(program, "u_directional_intensity"), directionals, directional_intensity.data());
  }
  glUniform1f(glGetUniformLocation(program, "u_h_over_w"), float(double(height) / double(width)));
  u_position_matrix_ = glGetUniformLocation(program, "u_position_matrix");
  u_normal_matrix_ = glGetUniformLocation(program, "u_normal_matrix");
  u_translation_ = glGetUniformLocation(program, "u_translation");
  u_specular_ = glGetUniformLocation(program, "u_specular");
  u_alpha_ = glGetUniformLocation(program, "u_alpha");
  background_[0] = scene.background.r / 255.0f;
  background_[1] = scene.background.g / 255.0f;
  background_[2] = scene.background.b / 255.0f;

  glViewport(0, 0, width, height);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);  // strict, as facet's: of two equal depths the first drawn stays
  // Section 1: a front face has positive (x1 - x0)(y2 - y0) - (y1 - y0)(x2 - x0) on the
  // y-down screen; GL's window y points up, which flips that sign, and GL counts positive
  // window area as counter-clockwise: facet's front faces are GL's clockwise ones.
  glEnable(GL_CULL_FACE);
  glFrontFace(GL_CW);
  glCullFace(GL_BACK);
  return Status::success();
}

void SceneDraw::draw_frame() const {
  glClearColor(background_[0], background_[1], background_[2], 0.0f);  // alpha 0: background
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(program_);
  for (const InstanceDraw& draw : instances_) {
    const ModelBuffers& model = models_[std::size_t(draw.model)];
    const bool indexed = indexed_ && model.indexed_vao != 0;
    if ((indexed ? model.indexed_count : model.arrays_count) == 0) continue;
    glUniformMatrix3fv(u_position_matrix_, 1, GL_TRUE, draw.position_matrix);  // row-major
    glUniformMatrix3fv(u_normal_matrix_, 1, GL_TRUE, draw.normal_matrix);
    glUniform3fv(u_translation_, 1, draw.translation);
    glUniform1f(u_specular_, draw.specular);
    glUniform1f(u_alpha_, draw.alpha);
    if (indexed) {
      glBindVertexArray(model.indexed_vao);
      glDrawElements(GL_TRIANGLES, model.indexed_count, GL_UNSIGNED_INT, nullptr);
    } else {
      glBindVertexArray(model.arrays_vao);
      glDrawArrays(GL_TRIANGLES, 0, model.arrays_count);
    }
  }
  glFinish();
}

}  // namespace facet::peer
