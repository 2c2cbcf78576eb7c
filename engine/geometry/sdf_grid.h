#pragma once
// A baked voxel signed distance field over the scene and its differentiable trilinear
// lookup: the fast path for the rewards' penetration and contact terms (paper eqs. 8-10).
#include <cstdint>
#include <string>
#include <vector>

#include "engine/geometry/scene_geometry.h"

namespace engine {

struct SdfBakeOptions {
  int resolution = 128;  // nodes along the longest side of the box; voxels are cubes
  float padding = 0.1f;  // metres added around the scene bounds on every side
  float cover_height = 2.0f;  // the box reaches at least this far above the floor (a body)
  int threads = 0;       // 0: hardware concurrency
};

class SdfGrid {
 public:
  SdfGrid() = default;

  // Exact signed distance (SceneGeometry::SignedDistance) at every node, on several
  // threads. Throws std::runtime_error for a resolution outside [2, 1024].
  static SdfGrid Bake(const SceneGeometry& geometry, const SdfBakeOptions& options);

  // Trilinear value and gradient (d sdf / d point, exact derivative of the interpolant)
  // at n packed xyz points; grad may be null. Outside the box: the value at the nearest
  // box point plus the distance to it.
  void Sample(const float* points, size_t n, float* sdf, float* grad) const;
  float Sample(const Vec3& p, Vec3* grad = nullptr) const;

  bool Empty() const { return values_.empty(); }
  int Dim(int axis) const { return dims_[axis]; }
  const Vec3& Origin() const { return origin_; }  // position of node (0, 0, 0)
  float Spacing() const { return spacing_; }      // voxel edge, metres
  // Node values, x fastest: index = i + nx * (j + ny * k).
  const std::vector<float>& Values() const { return values_; }
  double BakeMilliseconds() const { return bake_ms_; }

  // Binary file with a header carrying `key`; Load returns false (and leaves *this
  // untouched) if the file is missing, damaged or was written for another key.
  void Save(const std::string& path, uint64_t key) const;
  bool Load(const std::string& path, uint64_t key);

 private:
  int dims_[3] = {0, 0, 0};
  Vec3 origin_;
  float spacing_ = 0;
  std::vector<float> values_;
  double bake_ms_ = 0;
};

// Cache key of a bake: the scene's content hash, the bake and geometry options.
uint64_t SdfCacheKey(const SceneGeometry& geometry, const SdfBakeOptions& options);

// Loads the grid from `cache_dir`/sdf/<key>.sdf when present and valid, else bakes and
// writes it there (best effort: a cache that cannot be written is skipped). An empty
// cache_dir disables the cache. *from_cache (may be null) says which happened.
SdfGrid LoadOrBakeSdf(const SceneGeometry& geometry, const SdfBakeOptions& options,
                      const std::string& cache_dir, bool* from_cache = nullptr);

}  // namespace engine
