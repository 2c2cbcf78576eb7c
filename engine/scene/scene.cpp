#include "engine/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "engine/scene/floor_detection.h"

namespace engine {
namespace {

struct Fnv1a {
  uint64_t h = 1469598103934665603ull;
  void Bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  }
  template <typename T>
  void Value(const T& v) { Bytes(&v, sizeof(v)); }
};

}  // namespace

size_t Scene::TriangleCount() const {
  size_t n = 0;
  for (const auto& o : objects) n += o.mesh.triangles.size();
  return n;
}

size_t Scene::VertexCount() const {
  size_t n = 0;
  for (const auto& o : objects) n += o.mesh.vertices.size();
  return n;
}

int Scene::FindObject(const std::string& name) const {
  for (size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == name) return static_cast<int>(i);
  return -1;
}

uint64_t Scene::ContentHash() const {
  Fnv1a f;
  f.Value(objects.size());
  for (const auto& o : objects) {
    f.Value(static_cast<int>(o.inside_rule));
    f.Value(o.mesh.vertices.size());
    for (const Vec3& v : o.mesh.vertices)
      for (int a = 0; a < 3; ++a) f.Value(v[a] + 0.0f);  // -0.0 and 0.0 hash alike
    f.Value(o.mesh.triangles.size());
    if (!o.mesh.triangles.empty())
      f.Bytes(o.mesh.triangles.data(), o.mesh.triangles.size() * sizeof(o.mesh.triangles[0]));
  }
  f.Value(floor_height);
  return f.h;
}

void SetCategory(SceneObject& object, ObjectCategory category) {
  object.category = category;
  object.inside_rule = DefaultInsideRule(category);
}

void FinalizeScene(Scene& scene, const std::string& what) {
  size_t kept_objects = 0;
  size_t total_triangles = 0;
  for (auto& obj : scene.objects) {
    auto& mesh = obj.mesh;
    const size_t nv = mesh.vertices.size();
    for (size_t i = 0; i < nv; ++i)
      if (!IsFinite(mesh.vertices[i]))
        throw std::runtime_error(what + ": object '" + obj.name + "': vertex " +
                                 std::to_string(i) + " is not finite");
    if (!mesh.colors.empty() && mesh.colors.size() != nv)
      throw std::runtime_error(what + ": object '" + obj.name +
                               "': colour count does not match the vertex count");
    std::vector<std::array<uint32_t, 3>> kept;
    kept.reserve(mesh.triangles.size());
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& tri = mesh.triangles[t];
      for (uint32_t idx : tri)
        if (idx >= nv)
          throw std::runtime_error(what + ": object '" + obj.name + "': triangle " +
                                   std::to_string(t) + " uses vertex " + std::to_string(idx) +
                                   " of " + std::to_string(nv));
      const Vec3& a = mesh.vertices[tri[0]];
      const Vec3 n = Cross(mesh.vertices[tri[1]] - a, mesh.vertices[tri[2]] - a);
      if (Length2(n) > 1e-20f) kept.push_back(tri);  // drop zero-area triangles
    }
    mesh.triangles.swap(kept);
    obj.bounds = Aabb{};
    for (const auto& t : mesh.triangles)
      for (uint32_t idx : t) obj.bounds.Add(mesh.vertices[idx]);
    total_triangles += mesh.triangles.size();
    if (!mesh.triangles.empty()) ++kept_objects;
  }
  if (kept_objects == 0)
    throw std::runtime_error(what + ": the scene has no triangles (empty or degenerate mesh)");
  if (total_triangles > kMaxSceneTriangles)
    throw std::runtime_error(what + ": the scene is too large (" +
                             std::to_string(total_triangles) + " triangles, limit " +
                             std::to_string(kMaxSceneTriangles) + ")");
  // Remove objects that lost every triangle.
  std::vector<SceneObject> objects;
  objects.reserve(kept_objects);
  for (auto& obj : scene.objects)
    if (!obj.mesh.triangles.empty()) objects.push_back(std::move(obj));
  scene.objects.swap(objects);

  scene.bounds = Aabb{};
  for (const auto& obj : scene.objects) scene.bounds.Add(obj.bounds);
  const Vec3 size = scene.bounds.Size();
  const float extent = std::max({size.x, size.y, size.z});
  if (!(extent <= kMaxSceneExtent))
    throw std::runtime_error(what + ": the scene is too large (" + std::to_string(extent) +
                             " m across, limit " + std::to_string(kMaxSceneExtent) +
                             " m): wrong units?");
  if (extent < 1e-3f)
    throw std::runtime_error(what + ": the scene is degenerate (less than 1 mm across)");
  scene.floor_height = DetectFloorHeight(scene);
}

}  // namespace engine
