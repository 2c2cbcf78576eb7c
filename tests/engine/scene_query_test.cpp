// engine::SceneSdfQuery through dip's torch-free interface, as the rewards will use it.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "dip/scene/scene_query.h"
#include "engine/scene/scene_sdf_query.h"
#include "scene_fixtures.h"

TEST_CASE("SceneSdfQuery implements dip::SceneQuery") {
  const engine::Scene s = enginetest::MakeScene({enginetest::Quad("floor", 2, 0.1f),
                                                 enginetest::Box("cabinet", {-0.5f, -0.5f, 0.1f}, {0.5f, 0.5f, 0.9f})});
  engine::SceneRuntimeOptions opt;
  opt.sdf.resolution = 40;
  const auto dir = (std::filesystem::temp_directory_path() / "dip_engine_test_runtime").string();
  std::filesystem::remove_all(dir);
  const engine::SceneRuntime rt = engine::BuildSceneRuntime(s, opt, dir);
  CHECK_FALSE(rt.sdf_from_cache);
  CHECK(engine::BuildSceneRuntime(s, opt, dir).sdf_from_cache);
  std::filesystem::remove_all(dir);
  const dip::SceneQuery& q = *rt.query;
  CHECK(q.FloorHeight() == doctest::Approx(0.1f));
  const float pts[9] = {0, 0, 0.5f, 0.8f, 0, 0.6f, 0, 0, 1.4f};
  float baked[3], exact[3], grad[9];
  q.BakedSdf(pts, 3, baked, grad);
  q.ExactSdf(pts, 3, exact);
  CHECK(exact[0] == doctest::Approx(-0.4f).epsilon(1e-3));
  CHECK(exact[1] == doctest::Approx(0.3f).epsilon(1e-3));
  CHECK(exact[2] == doctest::Approx(0.5f).epsilon(1e-3));
  for (int i = 0; i < 3; ++i) CHECK(baked[i] == doctest::Approx(exact[i]).epsilon(0.05).scale(1));
  CHECK(grad[3] == doctest::Approx(1.0f).epsilon(0.05));  // beside the cabinet: +x
  CHECK(grad[8] == doctest::Approx(1.0f).epsilon(0.05));  // above it: +z
  q.BakedSdf(pts, 3, baked, nullptr);                     // the gradient is optional
  // The evaluation navmesh (agent radius 0.05 m) answers the 2-D walkable test.
  CHECK_FALSE(q.InsideWalkable(0, 0));
  CHECK(q.InsideWalkable(0.65f, 0));
  CHECK(q.InsideWalkable(1.5f, 1.5f));
  CHECK_FALSE(rt.planning->InsideWalkable(0.65f, 0));  // the planning radius is 0.2 m
}
