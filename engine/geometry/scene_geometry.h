#pragma once
// Embree 3 over a loaded scene: ray picking, closest points and an exact signed distance
// that stays right for real, non-watertight furniture. No Embree type leaves this file.
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "engine/geometry/vec3.h"
#include "engine/scene/scene.h"

namespace engine {

struct Ray {
  Vec3 origin;
  Vec3 direction;  // need not be unit length
  float max_distance = std::numeric_limits<float>::infinity();
};

struct RayHit {
  bool hit = false;
  int object = -1;        // index into Scene::objects
  uint32_t triangle = 0;  // index into the object's triangles
  float distance = 0;     // along the normalised direction, metres
  Vec3 point;
  Vec3 normal;  // unit geometric normal from the winding (may face either way)
};

struct ClosestPoint {
  bool found = false;  // false when nothing lies within the search radius
  int object = -1;
  uint32_t triangle = 0;
  Vec3 point;
  float distance = std::numeric_limits<float>::infinity();
};

struct GeometryOptions {
  bool floor_slab = true;     // everything below the floor height is solid (a half-space)
  int inside_directions = 9;  // rays per inside vote (odd)
};

class SceneGeometry {
 public:
  // Copies the scene's triangles into one Embree scene (for picking and distances) and
  // one per object (for inside votes). Throws std::runtime_error if Embree fails.
  explicit SceneGeometry(const Scene& scene, const GeometryOptions& options = {});
  ~SceneGeometry();
  SceneGeometry(const SceneGeometry&) = delete;
  SceneGeometry& operator=(const SceneGeometry&) = delete;

  // First surface along the ray (ray picking: what object and point is under the mouse).
  RayHit Intersect(const Ray& ray) const;
  // The same against one object only.
  RayHit IntersectObject(int object, const Ray& ray) const;
  // Closest surface point within max_distance of p.
  ClosestPoint Closest(const Vec3& p,
                       float max_distance = std::numeric_limits<float>::infinity()) const;
  // True if p is inside a solid object (by its inside rule) or below the floor.
  bool Inside(const Vec3& p) const;
  // True if p is inside object `object` by its inside rule (false outside its bounds).
  bool InsideObject(int object, const Vec3& p) const;

  // Exact signed distance, negative inside: distance to the closest triangle, signed by
  // Inside(), combined with the floor half-space (min(d, z - floor)).
  float SignedDistance(const Vec3& p) const;
  // Batch of n packed xyz points on `threads` threads (0: hardware concurrency).
  void SignedDistances(const float* points, size_t n, float* out, int threads = 1) const;
  // Signed distance when the unsigned distance to the triangles is already known.
  float SignWithDistance(const Vec3& p, float unsigned_distance) const;

  size_t ObjectCount() const;
  const Aabb& Bounds() const;
  float FloorHeight() const;
  uint64_t ContentHash() const;  // of the scene it was built from
  const GeometryOptions& Options() const;
  // Bounds of one object (empty for an index out of range).
  Aabb ObjectBounds(int object) const;
  double BuildMilliseconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace engine
