// load_obj: Wavefront OBJ through tinyobjloader, mapped into facet's left-handed space.
//
// OBJ is right-handed with the viewer on +z. Negating z mirrors the model into facet's
// camera convention (viewer on -z looking toward +z); a mirror reverses orientation,
// cross(Ma, Mb) = -M cross(a, b) for M = diag(1, 1, -1), so each face's winding is
// reversed too, and a face that pointed at the OBJ viewer points at the facet camera.
#include <tiny_obj_loader.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "base/message_text.hpp"
#include "facet/io.hpp"
#include "io/file_bytes.hpp"

namespace facet::io {
namespace {

struct Vec3d {
  double x, y, z;
};

Vec3d sub(const Vec3& a, const Vec3& b) { return {double(a.x) - b.x, double(a.y) - b.y, double(a.z) - b.z}; }
Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// Unnormalized geometric normal of a triangle: its length is twice the area, which is
// the weight of the area-weighted smooth normal.
Vec3d area_normal(const Model& m, const Triangle& t) {
  const Vec3& a = m.positions[t.position[0]];
  return cross(sub(m.positions[t.position[1]], a), sub(m.positions[t.position[2]], a));
}

// Degenerate (zero-area) triangles have no direction; they are rejected by every
// renderer, so any unit normal keeps the model valid.
constexpr Vec3 kFallbackNormal{0, 1, 0};

Vec3 normalized(const Vec3d& v) {
  const double len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  if (!(len > 0) || !std::isfinite(len)) return kFallbackNormal;
  return {float(v.x / len), float(v.y / len), float(v.z / len)};
}

// 1-based line numbers of the face records tinyobjloader keeps (3 or more corners), in
// file order, so that our own index checks can name a line.
std::vector<std::size_t> face_lines(const std::string& text) {
  std::vector<std::size_t> lines;
  std::istringstream in(text);
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    std::size_t i = line.find_first_not_of(" \t");
    if (i == std::string::npos || line[i] != 'f' || i + 1 >= line.size() ||
        (line[i + 1] != ' ' && line[i + 1] != '\t'))
      continue;
    std::istringstream corners(line.substr(i + 2));
    std::string corner;
    int count = 0;
    while (corners >> corner) ++count;
    if (count >= 3) lines.push_back(number);
  }
  return lines;
}

// tinyobjloader reports "... line 12.)": lead with "path:12: " like a compiler.
std::string tinyobj_error(const std::string& path, const std::string& err) {
  const std::string first = abbreviated(err.substr(0, err.find('\n')));  // it may quote the line
  const std::size_t at = first.rfind("line ");
  std::size_t end = at == std::string::npos ? at : at + 5;
  while (end != std::string::npos && end < first.size() && first[end] >= '0' && first[end] <= '9') ++end;
  if (at != std::string::npos && end > at + 5)
    return path + ":" + first.substr(at + 5, end - at - 5) + ": " + first;
  return path + ": " + (first.empty() ? "cannot parse OBJ" : first);
}

}  // namespace

Status load_obj(const std::string& path, ObjNormals normals, Color8 color, Model& out) {
  try {
    std::string text;
    if (Status st = read_file_bytes(path, text); !st.ok()) return st;
    std::istringstream stream(text);
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    // No material reader: colors come from the caller. Fans are built below, so
    // tinyobjloader's own triangulation is off.
    if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &stream, nullptr,
                          /*triangulate=*/false, /*default_vcols_fallback=*/false))
      return Status::error(StatusCode::parse_error, tinyobj_error(path, err));

    Model m;
    m.name = std::filesystem::path(path).stem().string();
    const std::size_t position_count = attrib.vertices.size() / 3;
    const std::size_t file_normal_count = attrib.normals.size() / 3;
    for (std::size_t i = 0; i < position_count; ++i)
      m.positions.push_back({attrib.vertices[3 * i], attrib.vertices[3 * i + 1], -attrib.vertices[3 * i + 2]});
    if (normals == ObjNormals::from_file)
      for (std::size_t i = 0; i < file_normal_count; ++i)
        m.normals.push_back({attrib.normals[3 * i], attrib.normals[3 * i + 1], -attrib.normals[3 * i + 2]});

    const std::vector<std::size_t> lines = face_lines(text);
    std::size_t face_total = 0;
    for (const auto& s : shapes) face_total += s.mesh.num_face_vertices.size();
    const bool lines_known = face_total == lines.size();

    std::size_t face = 0;
    for (const auto& shape : shapes) {
      std::size_t offset = 0;
      for (const unsigned char corners : shape.mesh.num_face_vertices) {
        const auto where = [&] {
          return lines_known ? path + ":" + std::to_string(lines[face]) + ": "
                             : path + ": face " + std::to_string(face + 1) + ": ";
        };
        const tinyobj::index_t* idx = &shape.mesh.indices[offset];
        bool has_normals = normals == ObjNormals::from_file;
        for (unsigned k = 0; k < corners; ++k) {
          if (idx[k].vertex_index < 0 || std::size_t(idx[k].vertex_index) >= position_count)
            return Status::error(StatusCode::parse_error,
                                 where() + "vertex index " + std::to_string(idx[k].vertex_index + 1) +
                                     " out of range (file has " + std::to_string(position_count) +
                                     " vertices)");
          if (idx[k].normal_index >= 0 && std::size_t(idx[k].normal_index) >= file_normal_count)
            return Status::error(StatusCode::parse_error,
                                 where() + "normal index " + std::to_string(idx[k].normal_index + 1) +
                                     " out of range (file has " + std::to_string(file_normal_count) +
                                     " normals)");
          has_normals = has_normals && idx[k].normal_index >= 0;
        }
        // Fan (c0, ck, ck+1), reversed to (c0, ck+1, ck) by the mirror above.
        for (unsigned k = 1; k + 1 < corners; ++k) {
          Triangle t{};
          const tinyobj::index_t* c[3] = {&idx[0], &idx[k + 1], &idx[k]};
          for (int j = 0; j < 3; ++j) {
            t.position[j] = std::uint32_t(c[j]->vertex_index);
            t.normal[j] = has_normals ? std::uint32_t(c[j]->normal_index) : 0;
          }
          t.color = color;
          if (normals == ObjNormals::from_file && !has_normals) {  // this face lacks normals: flat
            m.normals.push_back(normalized(area_normal(m, t)));
            t.normal[0] = t.normal[1] = t.normal[2] = std::uint32_t(m.normals.size() - 1);
          }
          m.triangles.push_back(t);
        }
        offset += corners;
        ++face;
      }
    }
    if (m.triangles.empty()) return Status::error(StatusCode::parse_error, path + ": no faces");

    if (normals == ObjNormals::flat) {
      m.normals.clear();
      for (Triangle& t : m.triangles) {
        m.normals.push_back(normalized(area_normal(m, t)));
        t.normal[0] = t.normal[1] = t.normal[2] = std::uint32_t(m.normals.size() - 1);
      }
    } else if (normals == ObjNormals::smooth) {
      // Area-weighted vertex normals: the sum of the adjacent faces' cross products.
      std::vector<Vec3d> sum(position_count, Vec3d{0, 0, 0});
      for (const Triangle& t : m.triangles) {
        const Vec3d n = area_normal(m, t);
        for (std::uint32_t p : t.position) sum[p] = {sum[p].x + n.x, sum[p].y + n.y, sum[p].z + n.z};
      }
      m.normals.clear();
      for (const Vec3d& s : sum) m.normals.push_back(normalized(s));
      for (Triangle& t : m.triangles)
        for (int j = 0; j < 3; ++j) t.normal[j] = t.position[j];
    }
    compute_bounds(m);
    out = std::move(m);
    return Status::success();
  } catch (const std::bad_alloc&) {
    return Status::error(StatusCode::out_of_memory, path + ": out of memory while loading the OBJ file");
  }
}

}  // namespace facet::io
