#include "shaders.hpp"

#include <string>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

namespace facet::peer {
namespace {

// Shared by every stage: instance-to-camera transform, lights in camera space, and the
// equation itself. N must be unit length; V = -P (the camera is the origin).
//   I = ambient + sum_i I_i <N,L>/|L|          where <N,L> > 0
//               + I_i (<R,V>/(|R||V|))^s       where <R,V> > 0 and s != -1, R = 2N<N,L> - L
// Projection (section 1): x_s = W/2 + (x/z) H, y_s = H/2 - (y/z) H, so clip
// (2 x H/W, 2 y, z - 2, z): NDC x = 2 (x/z) H/W, y = 2 y/z (GL's window y points up; the
// image is flipped on read-back), and z_ndc = 1 - 2/z is -1 at the near plane z = 1 and
// below 1 for every z beyond it: the near plane clips, there is no far plane, and depth
// 1 - 1/z orders like facet's 1/z (GL_LESS keeps the first of two equal depths).
// The light counts are compile-time constants (kPrelude's #defines), as an application
// specializes its shaders for a scene's lights, so the loops unroll.
const char* const kCommon = R"(
uniform mat3 u_position_matrix;  // model to camera, scale included
uniform vec3 u_translation;
uniform mat3 u_normal_matrix;    // model to camera for normals (rotations only)
uniform float u_h_over_w;
uniform float u_specular;        // -1: matte
uniform float u_ambient;
uniform vec3 u_point_position[POINT_ARRAY];
uniform float u_point_intensity[POINT_ARRAY];
uniform vec3 u_directional_vector[DIRECTIONAL_ARRAY];
uniform float u_directional_intensity[DIRECTIONAL_ARRAY];

float light_one(vec3 N, vec3 L, vec3 V, float intensity) {
  float I = 0.0;
  float n_dot_l = dot(N, L);
  if (n_dot_l > 0.0) I += intensity * n_dot_l / length(L);
  if (u_specular != -1.0) {
    vec3 R = 2.0 * N * n_dot_l - L;
    float r_dot_v = dot(R, V);
    if (r_dot_v > 0.0) I += intensity * pow(r_dot_v / (length(R) * length(V)), u_specular);
  }
  return I;
}

float illuminate(vec3 P, vec3 N) {
  float I = u_ambient;
  vec3 V = -P;
  for (int i = 0; i < POINTS; ++i) I += light_one(N, u_point_position[i] - P, V, u_point_intensity[i]);
  for (int i = 0; i < DIRECTIONALS; ++i) I += light_one(N, u_directional_vector[i], V, u_directional_intensity[i]);
  return I;
}

vec4 project(vec3 P) { return vec4(2.0 * P.x * u_h_over_w, 2.0 * P.y, P.z - 2.0, P.z); }

// Section 1's color rule, min(255, floor(c I + 0.5)); GL's conversion to 8 bits then
// rounds an exact level to itself.
vec3 shade(vec3 color, float I) { return min(floor(color * I + 0.5), vec3(255.0)) / 255.0; }
)";

// Flat: lit once per triangle, at its centroid with the normalized mean of its
// normalized corner normals (computed on upload); all three corners carry the same
// values, so the provoking vertex does not matter.
const char* const kFlatVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
layout(location = 3) in vec3 a_centroid;
flat out vec3 v_color;
void main() {
  vec3 P = u_position_matrix * a_position + u_translation;
  vec3 C = u_position_matrix * a_centroid + u_translation;
  v_color = shade(a_color, illuminate(C, normalize(u_normal_matrix * a_normal)));
  gl_Position = project(P);
}
)";
const char* const kFlatFragment = R"(
uniform float u_alpha;
flat in vec3 v_color;
out vec4 o_color;
void main() { o_color = vec4(v_color, u_alpha); }
)";

// Gouraud: the equation per corner, its illumination interpolated perspective-correctly.
const char* const kGouraudVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
flat out vec3 v_color;
out float v_intensity;
void main() {
  vec3 P = u_position_matrix * a_position + u_translation;
  v_intensity = illuminate(P, normalize(u_normal_matrix * a_normal));
  v_color = a_color;
  gl_Position = project(P);
}
)";
const char* const kGouraudFragment = R"(
uniform float u_alpha;
flat in vec3 v_color;
in float v_intensity;
out vec4 o_color;
void main() { o_color = vec4(shade(v_color, v_intensity), u_alpha); }
)";

// Phong: camera-space position and normal interpolated perspective-correctly, the normal
// re-normalized and the equation evaluated per pixel.
const char* const kPhongVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
flat out vec3 v_color;
out vec3 v_position;
out vec3 v_normal;
void main() {
  vec3 P = u_position_matrix * a_position + u_translation;
  v_position = P;
  v_normal = normalize(u_normal_matrix * a_normal);
  v_color = a_color;
  gl_Position = project(P);
}
)";
const char* const kPhongFragment = R"(
uniform float u_alpha;
flat in vec3 v_color;
in vec3 v_position;
in vec3 v_normal;
out vec4 o_color;
void main() { o_color = vec4(shade(v_color, illuminate(v_position, normalize(v_normal))), u_alpha); }
)";

Status compile(GLenum kind, const std::string& prelude, const char* body, GLuint& shader) {
  shader = glCreateShader(kind);
  const char* sources[] = {prelude.c_str(), kCommon, body};
  glShaderSource(shader, 3, sources, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok) return Status::success();
  char log[2048] = {};
  glGetShaderInfoLog(shader, sizeof log, nullptr, log);
  return Status::error(StatusCode::io_error, std::string("GLSL ") + (kind == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                                                 " shader does not compile: " + log);
}

}  // namespace

Status build_program(Shading mode, int points, int directionals, unsigned& program) {
  // GLSL arrays cannot be empty: a scene without lights of a kind keeps one unused slot.
  const std::string prelude = "#version 330 core\n#define POINTS " + std::to_string(points) +
                              "\n#define DIRECTIONALS " + std::to_string(directionals) + "\n#define POINT_ARRAY " +
                              std::to_string(points > 0 ? points : 1) + "\n#define DIRECTIONAL_ARRAY " +
                              std::to_string(directionals > 0 ? directionals : 1) + "\n";
  const char* vertex = mode == Shading::flat ? kFlatVertex : mode == Shading::gouraud ? kGouraudVertex : kPhongVertex;
  const char* fragment = mode == Shading::flat      ? kFlatFragment
                         : mode == Shading::gouraud ? kGouraudFragment
                                                    : kPhongFragment;
  GLuint vs = 0, fs = 0;
  if (Status s = compile(GL_VERTEX_SHADER, prelude, vertex, vs); !s.ok()) return s;
  if (Status s = compile(GL_FRAGMENT_SHADER, prelude, fragment, fs); !s.ok()) return s;
  program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok) return Status::success();
  char log[2048] = {};
  glGetProgramInfoLog(program, sizeof log, nullptr, log);
  return Status::error(StatusCode::io_error, std::string("GLSL program does not link: ") + log);
}

}  // namespace facet::peer
