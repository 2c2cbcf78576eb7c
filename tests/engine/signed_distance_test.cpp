// The exact signed distance (Embree): sign and value on a box, on a chair standing on the
// floor (checked against a brute-force winding number and distance) and on open meshes.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "engine/geometry/scene_geometry.h"
#include "engine/geometry/triangle_math.h"
#include "engine/scene/scene_loader.h"
#include "scene_fixtures.h"

using engine::Vec3;
using enginetest::Box;
using enginetest::BoxSdf;
using enginetest::MakeScene;
using enginetest::Quad;

namespace {

// Generalised winding number of a triangle soup at p: sum of signed solid angles / 4 pi
// (1 inside a closed outward mesh, 0 outside), brute force over every triangle.
double WindingNumber(const engine::SceneObject& o, const Vec3& p) {
  double total = 0;
  for (const auto& t : o.mesh.triangles) {
    const Vec3 a = o.mesh.vertices[t[0]] - p, b = o.mesh.vertices[t[1]] - p, c = o.mesh.vertices[t[2]] - p;
    const double la = engine::Length(a), lb = engine::Length(b), lc = engine::Length(c);
    const double det = engine::Dot(a, engine::Cross(b, c));
    const double den = la * lb * lc + engine::Dot(a, b) * lc + engine::Dot(b, c) * la + engine::Dot(c, a) * lb;
    total += 2 * std::atan2(det, den);
  }
  return total / (4 * M_PI);
}

float BruteDistance(const engine::Scene& s, const Vec3& p) {
  float best = 1e30f;
  for (const auto& o : s.objects)
    for (const auto& t : o.mesh.triangles) {
      const Vec3 q = engine::ClosestPointOnTriangle(p, o.mesh.vertices[t[0]], o.mesh.vertices[t[1]], o.mesh.vertices[t[2]]);
      best = std::min(best, engine::Length(q - p));
    }
  return best;
}

}  // namespace

TEST_CASE("signed distance of a box: sign and value") {
  const Vec3 lo{-0.5f, -0.4f, 0.0f}, hi{0.5f, 0.4f, 0.6f};
  engine::GeometryOptions opt;
  opt.floor_slab = false;  // the box alone, no floor half-space
  const engine::Scene s = MakeScene({Box("cabinet", lo, hi)});
  const engine::SceneGeometry g(s, opt);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p{u(rng), u(rng), 0.3f + u(rng)};
    CHECK(g.SignedDistance(p) == doctest::Approx(BoxSdf(p, lo, hi)).epsilon(1e-4).scale(1));
  }
  CHECK(g.SignedDistance({0, 0, 0.3f}) == doctest::Approx(-0.3f));
  CHECK(g.SignedDistance({0, 0, 1.0f}) == doctest::Approx(0.4f));
  CHECK(g.Inside({0.49f, 0.39f, 0.59f}));
  CHECK_FALSE(g.Inside({0.51f, 0.0f, 0.3f}));
}

TEST_CASE("signed distance of a chair standing on the floor (the sign trap)") {
  // ChairA is a closed mesh: the winding number is the ground truth for "inside". Its legs
  // touch the floor quad, where the closest-triangle normal gives wrong signs.
  engine::Scene chair = engine::LoadScene(enginetest::DataPath("chair_aws_ChairA_01.glb"));
  engine::Scene s;
  s.objects = {chair.objects[0], Quad("floor", 1.0f, 0.0f)};
  engine::FinalizeScene(s, "chair on floor");
  REQUIRE(s.floor_height == doctest::Approx(0.0).epsilon(1e-3));
  const engine::SceneGeometry g(s);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> ux(-0.3f, 0.3f), uz(-0.05f, 1.0f);
  int inside = 0, checked = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p{ux(rng), ux(rng), uz(rng)};
    const float d = BruteDistance(s, p);
    if (d < 2e-3f) continue;  // on the surface the sign is moot
    const bool truth = p.z < 0 || WindingNumber(s.objects[0], p) > 0.5;
    const float sd = g.SignedDistance(p);
    INFO("p = (" << p.x << ", " << p.y << ", " << p.z << ")");
    CHECK((sd < 0) == truth);
    CHECK(std::fabs(sd) == doctest::Approx(p.z < 0 ? std::max(d, -p.z) : d).epsilon(1e-3).scale(1));
    inside += truth && p.z > 0;
    ++checked;
  }
  CHECK(checked > 350);
  CHECK(inside > 5);  // the sample does reach into the legs, seat and back
  // Right above the floor, where the legs meet it: a dense grid over the footprint.
  const engine::Aabb b = chair.objects[0].bounds;
  int in_legs = 0;
  for (float z : {0.005f, 0.03f})
    for (float x = b.lo.x; x <= b.hi.x; x += 0.005f)
      for (float y = b.lo.y; y <= b.hi.y; y += 0.005f) {
        const Vec3 p{x, y, z};
        if (BruteDistance(s, p) < 2e-3f) continue;
        const bool truth = WindingNumber(s.objects[0], p) > 0.5;
        CHECK((g.SignedDistance(p) < 0) == truth);
        in_legs += truth;
      }
  CHECK(in_legs > 10);
}

TEST_CASE("signed distance of open meshes") {
  SUBCASE("a box without its bottom, standing on the floor (furniture is often open there)") {
    const Vec3 lo{-0.5f, -0.5f, 0.0f}, hi{0.5f, 0.5f, 0.8f};
    const engine::Scene s = MakeScene({Quad("floor", 3, 0), Box("cabinet", lo, hi, /*skip_face=*/0)});
    const engine::SceneGeometry g(s);
    for (float z : {0.1f, 0.4f, 0.7f}) CHECK(g.SignedDistance({0.1f, -0.2f, z}) < 0);
    CHECK(g.SignedDistance({0, 0, 0.4f}) == doctest::Approx(-0.4f).epsilon(1e-3));
    CHECK(g.SignedDistance({0.8f, 0, 0.4f}) == doctest::Approx(0.3f).epsilon(1e-3));
    CHECK(g.SignedDistance({0, 0, -0.2f}) == doctest::Approx(-0.2f).epsilon(1e-3));  // floor slab
  }
  SUBCASE("a box with one side missing") {
    const Vec3 lo{-0.5f, -0.5f, 0.2f}, hi{0.5f, 0.5f, 1.2f};
    const engine::Scene s = MakeScene({Quad("floor", 3, 0), Box("crate", lo, hi, /*skip_face=*/3)});
    const engine::SceneGeometry g(s);
    CHECK(g.SignedDistance({-0.1f, 0, 0.7f}) < 0);
    CHECK(g.SignedDistance({-0.1f, 0, 0.7f}) == doctest::Approx(-0.4f).epsilon(1e-3));
  }
  SUBCASE("a single open plane (a thin panel): positive on both sides") {
    engine::SceneObject panel = Quad("panel", 0.5f, 1.0f);
    const engine::Scene s = MakeScene({Quad("floor", 3, 0), panel});
    const engine::SceneGeometry g(s);
    CHECK(g.SignedDistance({0.1f, 0.1f, 1.05f}) == doctest::Approx(0.05f).epsilon(1e-3));
    CHECK(g.SignedDistance({0.1f, 0.1f, 0.95f}) == doctest::Approx(0.05f).epsilon(1e-3));
  }
  SUBCASE("walls of a room shell are surfaces: the room's inside is free space") {
    // A closed shell (like the living room's walls) named as a wall: never "inside".
    const engine::Scene s = MakeScene({Box("living_room", {-3, -3, 0}, {3, 3, 3})});
    const engine::SceneGeometry g(s);
    CHECK(g.SignedDistance({0, 0, 1.5f}) == doctest::Approx(1.5f).epsilon(1e-3));
    CHECK(g.SignedDistance({2.5f, 0, 1.5f}) == doctest::Approx(0.5f).epsilon(1e-3));
  }
}

TEST_CASE("oriented scans use the facing rule") {
  // A closed box loaded as a scan (kFacing): inside where the first hits are back faces.
  engine::SceneObject scan = Box("scan", {0, 0, 0}, {1, 1, 1});
  scan.inside_rule = engine::InsideRule::kFacing;
  engine::GeometryOptions opt;
  opt.floor_slab = false;
  const engine::SceneGeometry g(MakeScene({scan}), opt);
  CHECK(g.SignedDistance({0.5f, 0.5f, 0.5f}) == doctest::Approx(-0.5f).epsilon(1e-3));
  CHECK(g.SignedDistance({1.5f, 0.5f, 0.5f}) == doctest::Approx(0.5f).epsilon(1e-3));
}

TEST_CASE("ray picking and closest points name the object") {
  const engine::Scene s = MakeScene({Quad("floor", 3, 0), Box("table", {0, 0, 0}, {1, 1, 0.7f})});
  const engine::SceneGeometry g(s);
  const engine::RayHit h = g.Intersect({{0.5f, 0.5f, 2.0f}, {0, 0, -1}});
  REQUIRE(h.hit);
  CHECK(s.objects[h.object].name == "table");
  CHECK(h.point.z == doctest::Approx(0.7f));
  CHECK(h.distance == doctest::Approx(1.3f));
  CHECK(std::fabs(h.normal.z) == doctest::Approx(1.0f));
  const engine::RayHit miss = g.Intersect({{2.0f, 2.0f, 2.0f}, {0, 0, 1}});
  CHECK_FALSE(miss.hit);
  const engine::ClosestPoint c = g.Closest({1.2f, 0.5f, 0.5f});
  REQUIRE(c.found);
  CHECK(s.objects[c.object].name == "table");  // 0.2 away; the floor is 0.5 below
  CHECK(c.point.x == doctest::Approx(1.0f));
  CHECK(c.distance == doctest::Approx(0.2f));
  const engine::ClosestPoint f = g.Closest({2.0f, 0.5f, 0.3f});
  CHECK(s.objects[f.object].name == "floor");
  CHECK(f.distance == doctest::Approx(0.3f));
  const engine::ClosestPoint none = g.Closest({0.5f, 0.5f, 5.0f}, 0.5f);
  CHECK_FALSE(none.found);
}
