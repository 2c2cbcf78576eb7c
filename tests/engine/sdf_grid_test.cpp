// The baked voxel SDF: against the exact one, its gradient against finite differences,
// and the content-hash cache on disk.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <filesystem>
#include <fstream>
#include <random>

#include "engine/geometry/sdf_grid.h"
#include "engine/scene/scene_loader.h"
#include "scene_fixtures.h"

using engine::Vec3;

namespace {

engine::Scene ChairOnFloor() {
  engine::Scene chair = engine::LoadScene(enginetest::DataPath("chair_aws_ChairA_01.glb"));
  engine::Scene s;
  s.objects = {chair.objects[0], enginetest::Quad("floor", 0.6f, 0.0f)};
  engine::FinalizeScene(s, "chair on floor");
  return s;
}

std::string TempCacheDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("dip_engine_test_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

}  // namespace

TEST_CASE("baked grid matches the exact SDF within a voxel away from surfaces") {
  const engine::Scene s = ChairOnFloor();
  const engine::SceneGeometry g(s);
  engine::SdfBakeOptions opt;
  opt.resolution = 48;
  const engine::SdfGrid grid = engine::SdfGrid::Bake(g, opt);
  REQUIRE_FALSE(grid.Empty());
  // The box reaches 2 m above the floor (a standing body): z is its longest side.
  CHECK(grid.Dim(2) == 48);
  CHECK(grid.Origin().z + (grid.Dim(2) - 1) * grid.Spacing() >= 2.0f);
  const float h = grid.Spacing();
  // Nodes hold the exact value.
  const Vec3 node = grid.Origin() + Vec3{10 * h, 20 * h, 5 * h};
  CHECK(grid.Sample(node) == doctest::Approx(g.SignedDistance(node)).epsilon(1e-4).scale(1));
  std::mt19937 rng(3);
  const engine::Aabb b = s.bounds;
  std::uniform_real_distribution<float> ux(b.lo.x, b.hi.x), uy(b.lo.y, b.hi.y), uz(-0.1f, b.hi.z);
  const int n = 2000;
  std::vector<float> pts(3 * n), baked(n), exact(n);
  for (int i = 0; i < n; ++i) {
    pts[3 * i] = ux(rng);
    pts[3 * i + 1] = uy(rng);
    pts[3 * i + 2] = uz(rng);
  }
  grid.Sample(pts.data(), n, baked.data(), nullptr);
  g.SignedDistances(pts.data(), n, exact.data(), 2);
  int far = 0, near_ok = 0, near = 0;
  for (int i = 0; i < n; ++i) {
    const float err = std::fabs(baked[i] - exact[i]);
    if (std::fabs(exact[i]) > 1.75f * h) {  // the voxel around the point is surface-free
      ++far;
      CHECK(err < 0.5f * h);
    } else {
      ++near;
      near_ok += err < 1.0f * h;
    }
  }
  CHECK(far > 1000);
  CHECK(near_ok >= 0.95 * near);
  // Outside the box: the value at the nearest box point plus the distance to it, an upper
  // bound of the exact value.
  const Vec3 out{grid.Origin().x + (grid.Dim(0) - 1) * h + 2.0f, 0, 0.5f};
  const Vec3 edge{out.x - 2.0f, 0, 0.5f};
  CHECK(grid.Sample(out) == doctest::Approx(grid.Sample(edge) + 2.0f).epsilon(1e-4));
  CHECK(grid.Sample(out) >= g.SignedDistance(out));
}

TEST_CASE("baked gradient matches finite differences and points away from surfaces") {
  const engine::Vec3 lo{-0.5f, -0.5f, 0.0f}, hi{0.5f, 0.5f, 0.6f};
  const engine::Scene s = enginetest::MakeScene({enginetest::Quad("floor", 1.5f, 0), enginetest::Box("cabinet", lo, hi)});
  const engine::SceneGeometry g(s);
  engine::SdfBakeOptions opt;
  opt.resolution = 40;
  const engine::SdfGrid grid = engine::SdfGrid::Bake(g, opt);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.4f, 1.4f), uz(-0.2f, 1.5f);
  const float eps = 1e-3f;
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p{u(rng), u(rng), uz(rng)};
    Vec3 grad;
    grid.Sample(p, &grad);
    for (int a = 0; a < 3; ++a) {
      Vec3 pp = p, pm = p;
      pp[a] += eps;
      pm[a] -= eps;
      // Skip the rare points whose finite difference straddles a cell face (kinks).
      const float cell_pos = (p[a] - grid.Origin()[a]) / grid.Spacing();
      if (std::fabs(cell_pos - std::round(cell_pos)) < 2 * eps / grid.Spacing()) continue;
      const float fd = (grid.Sample(pp) - grid.Sample(pm)) / (2 * eps);
      CHECK(grad[a] == doctest::Approx(fd).epsilon(1e-2).scale(1));
      ++checked;
    }
  }
  CHECK(checked > 800);
  // Beside the cabinet the gradient is the face normal, unit length.
  Vec3 grad;
  grid.Sample({0.8f, 0.0f, 0.5f}, &grad);  // 0.3 from the side, 0.5 above the floor
  CHECK(grad.x == doctest::Approx(1.0).epsilon(0.05));
  CHECK(std::fabs(grad.y) < 0.05f);
  // The batch entry point agrees with the single-point one.
  const float pts[6] = {0.8f, 0.0f, 0.5f, 0.0f, 0.0f, 0.4f};
  float sdf[2], g6[6];
  grid.Sample(pts, 2, sdf, g6);
  CHECK(g6[0] == doctest::Approx(grad.x));
  CHECK(sdf[1] < 0);  // inside the cabinet
  CHECK(g6[3 * 1 + 2] == doctest::Approx(1.0).epsilon(0.1));  // nearest face is the top (0.2 away)
}

TEST_CASE("SDF cache: keyed by content, reused, rebuilt when damaged") {
  const engine::Scene s = enginetest::MakeScene({enginetest::Quad("floor", 1, 0), enginetest::Box("cabinet", {0, 0, 0}, {0.5f, 0.5f, 0.5f})});
  const engine::SceneGeometry g(s);
  engine::SdfBakeOptions opt;
  opt.resolution = 24;
  const std::string dir = TempCacheDir("sdf_cache");
  bool cached = true;
  const engine::SdfGrid a = engine::LoadOrBakeSdf(g, opt, dir, &cached);
  CHECK_FALSE(cached);
  const engine::SdfGrid b = engine::LoadOrBakeSdf(g, opt, dir, &cached);
  CHECK(cached);
  CHECK(a.Values() == b.Values());
  CHECK(a.Spacing() == b.Spacing());
  // Another resolution or another scene is another key.
  engine::SdfBakeOptions other = opt;
  other.resolution = 20;
  engine::LoadOrBakeSdf(g, other, dir, &cached);
  CHECK_FALSE(cached);
  const engine::Scene moved = enginetest::MakeScene({enginetest::Quad("floor", 1, 0), enginetest::Box("cabinet", {0, 0, 0}, {0.5f, 0.5f, 0.6f})});
  const engine::SceneGeometry g2(moved);
  CHECK(engine::SdfCacheKey(g2, opt) != engine::SdfCacheKey(g, opt));
  // A damaged file is ignored and replaced.
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(dir) / "sdf")) {
    std::ofstream(e.path(), std::ios::binary | std::ios::trunc) << "garbage";
  }
  const engine::SdfGrid c = engine::LoadOrBakeSdf(g, opt, dir, &cached);
  CHECK_FALSE(cached);
  CHECK(c.Values() == a.Values());
  engine::LoadOrBakeSdf(g, opt, dir, &cached);
  CHECK(cached);
  std::filesystem::remove_all(dir);
  // No cache directory: always bake.
  engine::LoadOrBakeSdf(g, opt, "", &cached);
  CHECK_FALSE(cached);
  engine::SdfBakeOptions bad;
  bad.resolution = 1;
  CHECK_THROWS_AS(engine::SdfGrid::Bake(g, bad), std::runtime_error);
}
