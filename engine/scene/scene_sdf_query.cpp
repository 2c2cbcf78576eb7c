#include "engine/scene/scene_sdf_query.h"

#include <stdexcept>

namespace engine {

SceneSdfQuery::SceneSdfQuery(std::shared_ptr<const SceneGeometry> geometry,
                             std::shared_ptr<const SdfGrid> grid,
                             std::shared_ptr<const Navmesh> walkable)
    : geometry_(std::move(geometry)), grid_(std::move(grid)), walkable_(std::move(walkable)) {
  if (!geometry_ || !grid_) throw std::runtime_error("SceneSdfQuery needs a geometry and a grid");
}

void SceneSdfQuery::BakedSdf(const float* points, size_t n, float* sdf, float* grad) const {
  grid_->Sample(points, n, sdf, grad);
}

void SceneSdfQuery::ExactSdf(const float* points, size_t n, float* sdf) const {
  // Metrics ask for whole motions (vertices x frames): large batches use every core.
  geometry_->SignedDistances(points, n, sdf, n >= 4096 ? 0 : 1);
}

float SceneSdfQuery::FloorHeight() const { return geometry_->FloorHeight(); }

bool SceneSdfQuery::InsideWalkable(float x, float y) const {
  return walkable_ && walkable_->InsideWalkable(x, y);
}

SceneRuntime BuildSceneRuntime(const Scene& scene, const SceneRuntimeOptions& options,
                               const std::string& cache_dir) {
  SceneRuntime rt;
  rt.geometry = std::make_shared<SceneGeometry>(scene, options.geometry);
  rt.grid = std::make_shared<SdfGrid>(LoadOrBakeSdf(*rt.geometry, options.sdf, cache_dir, &rt.sdf_from_cache));
  rt.planning = std::make_shared<Navmesh>(scene, options.planning);
  NavmeshOptions eval = options.planning;
  eval.agent_radius = options.evaluation_agent_radius;
  rt.evaluation = std::make_shared<Navmesh>(scene, eval);
  rt.query = std::make_shared<SceneSdfQuery>(rt.geometry, rt.grid, rt.evaluation);
  return rt;
}

}  // namespace engine
