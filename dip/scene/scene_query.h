#pragma once
// What the method needs from a scene, as a small torch-free interface: engine implements
// it (Embree + baked voxel SDF), dip's rewards and metrics call it. Points are world
// coordinates (z up, metres), packed xyz.
#include <cstddef>

namespace dip {

class SceneQuery {
 public:
  virtual ~SceneQuery() = default;

  // Signed distance (negative inside objects) at n points, from the baked grid with
  // trilinear interpolation; grad (may be null) receives d(sdf)/d(point), 3 floats a point.
  virtual void BakedSdf(const float* points, size_t n, float* sdf, float* grad) const = 0;

  // Exact signed distance from the triangle geometry (slower; for metrics).
  virtual void ExactSdf(const float* points, size_t n, float* sdf) const = 0;

  // Height of the floor (world z) under the scene.
  virtual float FloorHeight() const = 0;

  // True where the 2-D point (x, y) lies inside the walkable area of the navmesh built
  // for evaluation; used by the locomotion penetration metric.
  virtual bool InsideWalkable(float x, float y) const = 0;
};

}  // namespace dip
