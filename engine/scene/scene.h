#pragma once
// A loaded scene: named objects, each a triangle mesh in world coordinates (z up, metres),
// with a category, a base colour and the rule its signed distance uses for "inside".
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/geometry/vec3.h"
#include "engine/scene/object_category.h"

namespace engine {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise seen from outside
  std::vector<Vec3> colors;                        // per vertex, linear RGB; may be empty
};

struct SceneObject {
  std::string name;
  ObjectCategory category = ObjectCategory::kOther;
  InsideRule inside_rule = InsideRule::kParity;
  Vec3 base_color{0.8f, 0.8f, 0.8f};
  TriangleMesh mesh;  // world coordinates
  Aabb bounds;        // of mesh.vertices, set by FinalizeScene
};

struct Scene {
  std::string source;  // file it came from ("" when built in code)
  std::vector<SceneObject> objects;
  Aabb bounds;              // of every object, set by FinalizeScene
  float floor_height = 0;   // world z of the floor, set by FinalizeScene (editable)

  size_t TriangleCount() const;
  size_t VertexCount() const;
  // Index of the object called `name`, or -1.
  int FindObject(const std::string& name) const;
  // 64-bit FNV-1a hash of everything the geometry depends on: vertices, triangles,
  // inside rules and floor height (the key of the SDF cache).
  uint64_t ContentHash() const;
};

// Limits that make a scene "huge" (an error, not a crash).
constexpr float kMaxSceneExtent = 1000.0f;       // metres
constexpr size_t kMaxSceneTriangles = 20000000;  // triangles

// Checks and completes a scene after loading or editing: drops degenerate triangles,
// rejects empty meshes, out-of-range indices, non-finite vertices and huge or degenerate
// scenes (std::runtime_error naming `what` and the object), computes the bounds and
// detects the floor height. Objects left with no triangle are removed; if none is left
// it throws.
void FinalizeScene(Scene& scene, const std::string& what);

// Sets an object's category and the inside rule that goes with it.
void SetCategory(SceneObject& object, ObjectCategory category);

}  // namespace engine
