// Recast/Detour: a path around an obstacle, unreachable goals and goals inside furniture,
// and the 2-D walkable-area test.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "engine/navigation/navmesh.h"
#include "engine/scene/scene_loader.h"
#include "scene_fixtures.h"

using engine::Vec3;
using enginetest::Box;
using enginetest::MakeScene;
using enginetest::Quad;

namespace {

// True if the segment a-b passes through the rectangle [lo, hi] (xy), sampled every 1 cm.
bool Crosses(const Vec3& a, const Vec3& b, Vec3 lo, Vec3 hi) {
  const int n = static_cast<int>(engine::Length(b - a) / 0.01f) + 1;
  for (int i = 0; i <= n; ++i) {
    const Vec3 p = a + (b - a) * (static_cast<float>(i) / n);
    if (p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("navmesh: the shortest path goes around an obstacle") {
  // A 6 x 6 m floor with a 1 x 3 m wall-like cabinet in the middle.
  const Vec3 lo{-0.5f, -1.5f, 0}, hi{0.5f, 1.5f, 1.0f};
  const engine::Scene s = MakeScene({Quad("floor", 3, 0), Box("cabinet", lo, hi)});
  const engine::Navmesh nav(s);
  CHECK(nav.Stats().polygons > 0);
  CHECK(nav.Stats().walkable_area_m2 > 20.0f);
  CHECK(nav.Stats().walkable_area_m2 < 36.0f - 3.0f);
  const engine::PathResult r = nav.FindPath({-2, 0, 0}, {2, 0, 0});
  REQUIRE(r.status == engine::PathStatus::kOk);
  REQUIRE(r.waypoints.size() >= 3);  // it has to turn round an end of the cabinet
  CHECK(engine::Length(r.waypoints.front() - Vec3{-2, 0, 0}) < 0.05f);
  CHECK(engine::Length(r.waypoints.back() - Vec3{2, 0, 0}) < 0.05f);
  // The detour: from (-2, 0) to a corner at about (-0.7, 1.7), along the cabinet to
  // (0.7, 1.7) (its ends grown by the 0.2 m agent radius), and on to (2, 0).
  const float detour = 2 * std::hypot(1.3f, 1.7f) + 1.4f;
  CHECK(r.length > 4.0f);
  CHECK(r.length == doctest::Approx(detour).epsilon(0.08));
  // No segment cuts through the cabinet grown by most of the agent radius.
  const Vec3 grow{0.15f, 0.15f, 0};
  for (size_t i = 1; i < r.waypoints.size(); ++i) CHECK_FALSE(Crosses(r.waypoints[i - 1], r.waypoints[i], lo - grow, hi + grow));
  for (const Vec3& w : r.waypoints) CHECK(w.z == doctest::Approx(s.floor_height));
}

TEST_CASE("navmesh: goals inside furniture and unreachable goals get the nearest reachable point") {
  // A pen closed on all four sides (walls 1.2 m high) in one corner of the room.
  const engine::Scene s = MakeScene({Quad("floor", 3, 0), Box("cabinet", {-0.5f, -0.5f, 0}, {0.5f, 0.5f, 1}),
                                     Box("wall_a", {1.5f, 1.5f, 0}, {2.9f, 1.6f, 1.2f}),
                                     Box("wall_b", {1.5f, 1.5f, 0}, {1.6f, 2.9f, 1.2f}),
                                     Box("wall_c", {1.5f, 2.8f, 0}, {2.9f, 2.9f, 1.2f}),
                                     Box("wall_d", {2.8f, 1.5f, 0}, {2.9f, 2.9f, 1.2f})});
  const engine::Navmesh nav(s);
  // Inside the cabinet: the nearest walkable point, about the agent radius off its side.
  const engine::PathResult in = nav.FindPath({-2, 0, 0}, {0, 0.3f, 0});
  CHECK(in.status == engine::PathStatus::kGoalOffMesh);
  CHECK(in.message.find("not walkable") != std::string::npos);
  REQUIRE_FALSE(in.waypoints.empty());
  CHECK(std::fabs(in.end.y) > 0.5f + 0.15f);  // outside the cabinet, off its long side
  CHECK(std::fabs(in.end.y) < 0.5f + 0.35f);
  CHECK(nav.InsideWalkable(in.end.x, in.end.y + std::copysign(0.05f, in.end.y)));  // just off the edge
  // Inside the pen: walkable, but not connected.
  Vec3 pen;
  REQUIRE(nav.NearestWalkable({2.2f, 2.2f, 0}, 0.2f, &pen));
  const engine::PathResult locked = nav.FindPath({-2, -2, 0}, {2.2f, 2.2f, 0});
  CHECK(locked.status == engine::PathStatus::kUnreachable);
  CHECK(locked.message.find("cannot be reached") != std::string::npos);
  CHECK(engine::Length(locked.end - Vec3{2.2f, 2.2f, 0}) > 0.5f);  // it stops outside the pen
  // A start far from any floor.
  CHECK(nav.FindPath({20, 20, 0}, {0, 2, 0}).status == engine::PathStatus::kStartOffMesh);
}

TEST_CASE("navmesh: the inside-walkable test and the agent radius") {
  const engine::Scene s = MakeScene({Quad("floor", 3, 0), Box("cabinet", {-0.5f, -0.5f, 0}, {0.5f, 0.5f, 1})});
  engine::NavmeshOptions planning;  // radius 0.2
  engine::NavmeshOptions eval;
  eval.agent_radius = 0.05f;
  const engine::Navmesh a(s, planning), b(s, eval);
  CHECK_FALSE(a.InsideWalkable(0, 0));     // in the cabinet
  CHECK(a.InsideWalkable(2.0f, 2.0f));     // open floor
  CHECK_FALSE(a.InsideWalkable(0.62f, 0)); // within 0.2 m of the cabinet
  CHECK(b.InsideWalkable(0.62f, 0));       // but not within 0.05 m
  CHECK_FALSE(a.InsideWalkable(2.95f, 0)); // near the floor's edge
  CHECK_FALSE(a.InsideWalkable(10, 10));   // off the scene
  CHECK(b.Stats().walkable_area_m2 > a.Stats().walkable_area_m2);
  // A bad option is an error, not a crash.
  engine::NavmeshOptions bad;
  bad.cell_size = 0;
  CHECK_THROWS_AS(engine::Navmesh(s, bad), std::runtime_error);
}
