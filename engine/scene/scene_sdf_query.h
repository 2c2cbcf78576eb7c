#pragma once
// engine's implementation of dip::SceneQuery: the baked grid for the rewards, Embree for
// exact metrics, the floor height and the evaluation navmesh's walkable mask.
#include <memory>

#include "dip/scene/scene_query.h"
#include "engine/geometry/scene_geometry.h"
#include "engine/geometry/sdf_grid.h"
#include "engine/navigation/navmesh.h"

namespace engine {

class SceneSdfQuery : public dip::SceneQuery {
 public:
  // Shares the geometry, grid and navmesh (navmesh may be null: nothing is walkable).
  SceneSdfQuery(std::shared_ptr<const SceneGeometry> geometry, std::shared_ptr<const SdfGrid> grid,
                std::shared_ptr<const Navmesh> walkable);

  void BakedSdf(const float* points, size_t n, float* sdf, float* grad) const override;
  void ExactSdf(const float* points, size_t n, float* sdf) const override;
  float FloorHeight() const override;
  bool InsideWalkable(float x, float y) const override;

  const SceneGeometry& Geometry() const { return *geometry_; }
  const SdfGrid& Grid() const { return *grid_; }

 private:
  std::shared_ptr<const SceneGeometry> geometry_;
  std::shared_ptr<const SdfGrid> grid_;
  std::shared_ptr<const Navmesh> walkable_;
};

// Everything a loaded scene needs for synthesis, built in one call: the geometry, the
// baked SDF (cached under `cache_dir`; "" disables the cache), the planning navmesh
// (agent radius 0.2 m) and the evaluation navmesh (0.05 m).
struct SceneRuntime {
  std::shared_ptr<const SceneGeometry> geometry;
  std::shared_ptr<const SdfGrid> grid;
  std::shared_ptr<const Navmesh> planning;
  std::shared_ptr<const Navmesh> evaluation;
  std::shared_ptr<const SceneSdfQuery> query;
  bool sdf_from_cache = false;
};

struct SceneRuntimeOptions {
  SdfBakeOptions sdf;
  NavmeshOptions planning;                   // agent radius 0.2 m
  float evaluation_agent_radius = 0.05f;     // the metric's navmesh
  GeometryOptions geometry;
};

SceneRuntime BuildSceneRuntime(const Scene& scene, const SceneRuntimeOptions& options,
                               const std::string& cache_dir);

}  // namespace engine
