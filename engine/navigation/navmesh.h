#pragma once
// The walkable area as a Recast/Detour navigation mesh: shortest paths between floor
// points and the 2-D "inside the walkable area" test of the locomotion metric.
#include <memory>
#include <string>
#include <vector>

#include "engine/geometry/vec3.h"
#include "engine/scene/scene.h"

namespace engine {

struct NavmeshOptions {
  float cell_size = 0.05f;      // metres (xy)
  float cell_height = 0.02f;    // metres (z)
  float agent_radius = 0.2f;    // metres: 0.2 for planning, 0.05 for evaluation
  float agent_height = 1.6f;    // clearance a standing person needs, metres
  float max_climb = 0.1f;       // step height, metres
  float max_slope_deg = 30.0f;  // steepest walkable floor
  float mask_cell = 0.025f;     // resolution of the walkable-area mask, metres
};

struct NavmeshStats {
  int polygons = 0;
  int vertices = 0;
  int grid_width = 0, grid_height = 0;  // Recast cells
  float walkable_area_m2 = 0;           // floor-level walkable area (from the mask)
  double build_ms = 0;
};

enum class PathStatus {
  kOk,            // a path from start to goal
  kStartOffMesh,  // the start is not on the walkable area (nothing near it either)
  kGoalOffMesh,   // the goal is inside furniture or off the floor: path to the nearest walkable point
  kUnreachable,   // the goal is walkable but not connected: path to the nearest reachable point
};

struct PathResult {
  PathStatus status = PathStatus::kStartOffMesh;
  std::string message;          // one line for the UI / CLI
  std::vector<Vec3> waypoints;  // world points on the floor, start first (empty if none)
  Vec3 end;                     // where the path ends: the goal, or the point offered instead
  float length = 0;             // horizontal length of the path, metres
};

class Navmesh {
 public:
  // Builds from every triangle of the scene plus a floor quad over its bounds at the floor
  // height. Throws std::runtime_error when Recast fails or the scene is too large for one
  // tile.
  Navmesh(const Scene& scene, const NavmeshOptions& options = {});
  ~Navmesh();
  Navmesh(const Navmesh&) = delete;
  Navmesh& operator=(const Navmesh&) = delete;

  // Shortest path between two floor points (their z is a height hint; use the floor).
  PathResult FindPath(const Vec3& start, const Vec3& goal) const;
  // The walkable point nearest to p within search_radius (horizontal); false if none.
  bool NearestWalkable(const Vec3& p, float search_radius, Vec3* out) const;
  // True where (x, y) lies inside the floor-level walkable area (a mask lookup; thread-safe).
  bool InsideWalkable(float x, float y) const;

  const NavmeshStats& Stats() const;
  const NavmeshOptions& Options() const;
  // The walkable polygons' outlines at floor level, for drawing: one loop per polygon.
  std::vector<std::vector<Vec3>> PolygonOutlines() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

const char* PathStatusName(PathStatus status);

}  // namespace engine
