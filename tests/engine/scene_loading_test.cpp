// Loading glTF (node transforms, several meshes and primitives, colours), OBJ and PLY;
// categories, floor height and bounds; the GLB writer.
#include <doctest/doctest.h>

#include <cstdio>
#include <stdexcept>
#include <filesystem>

#include "engine/scene/assets.h"
#include "engine/scene/glb_writer.h"
#include "engine/scene/scene_loader.h"
#include "scene_fixtures.h"

using engine::Vec3;
using enginetest::DataPath;

namespace {

bool HasVertex(const engine::SceneObject& o, Vec3 p, float tol = 1e-4f) {
  for (const Vec3& v : o.mesh.vertices)
    if (engine::Length(v - p) < tol) return true;
  return false;
}

}  // namespace

TEST_CASE("glTF: the node hierarchy, TRS and matrix transforms, y-up to z-up") {
  const engine::Scene s = engine::LoadScene(DataPath("hierarchy.gltf"));
  // The wrapper node "Root" (no mesh) is descended into: its two children are the objects.
  REQUIRE(s.objects.size() == 2);
  const int chair = s.FindObject("chair_parent"), floor = s.FindObject("Floor");
  REQUIRE(chair >= 0);
  REQUIRE(floor >= 0);
  const auto& c = s.objects[chair];
  // Two primitives of the box (12 triangles) plus the child's triangle.
  CHECK(c.mesh.triangles.size() == 13);
  CHECK(c.category == engine::ObjectCategory::kChair);
  // The child's vertex (1, 0, 0): scale 2 -> (2, 0, 0); +(0, 1, 0) -> (2, 1, 0); rotated 90
  // degrees about y -> (0, 1, -2); +(0, 0.5, 0) -> (0, 1.5, -2); +(10, 0, 0) -> (10, 1.5, -2);
  // z up: (x, -z, y) = (10, 2, 1.5).
  CHECK(HasVertex(c, {10, 2, 1.5f}));
  // The box corner (0.5, 0.5, 0.5): rotated -> (0.5, 0.5, -0.5); +(10, 0.5, 0) -> (10.5, 1, -0.5).
  CHECK(HasVertex(c, {10.5f, 0.5f, 1.0f}));
  // Base colour of the first primitive; per-vertex colours from each primitive's material.
  CHECK(c.base_color.x == doctest::Approx(1.0));
  CHECK(c.base_color.z == doctest::Approx(0.0));
  REQUIRE(c.mesh.colors.size() == c.mesh.vertices.size());
  CHECK(c.mesh.colors[8].z == doctest::Approx(1.0));  // second primitive: blue
  // The floor's matrix moves it by -1 along glTF z, i.e. +1 along our y; root shift +10 in x.
  const auto& f = s.objects[floor];
  CHECK(f.category == engine::ObjectCategory::kFloor);
  CHECK(f.inside_rule == engine::InsideRule::kNone);
  CHECK(f.bounds.lo.x == doctest::Approx(8.0));
  CHECK(f.bounds.hi.y == doctest::Approx(3.0));
  CHECK(f.bounds.lo.z == doctest::Approx(0.0));
  // Floor height: the large upward quad at z = 0; bounds cover both objects.
  CHECK(s.floor_height == doctest::Approx(0.0).epsilon(0.01));
  CHECK(s.bounds.hi.z == doctest::Approx(3.5).epsilon(1e-4));  // the child's (0, 1, 0) ends at z 3.5
  // Winding stays outward: the box's signed volume is positive after the conversion.
  double vol = 0;
  for (size_t t = 0; t < 12; ++t) {
    const auto& tri = c.mesh.triangles[t];
    vol += engine::Dot(c.mesh.vertices[tri[0]], engine::Cross(c.mesh.vertices[tri[1]], c.mesh.vertices[tri[2]])) / 6.0;
  }
  CHECK(vol == doctest::Approx(1.0).epsilon(1e-4));
}

TEST_CASE("glTF: a staged GLB keeps its object names and categories") {
  const engine::Scene s = engine::LoadScene(DataPath("chair_aws_ChairA_01.glb"));
  REQUIRE(s.objects.size() == 1);
  CHECK(s.objects[0].name == "chair_aws_ChairA_01");
  CHECK(s.objects[0].category == engine::ObjectCategory::kChair);
  CHECK(s.objects[0].mesh.triangles.size() == 2416);
  // y-up 0.91 m tall chair becomes z-up.
  CHECK(s.bounds.hi.z == doctest::Approx(0.913).epsilon(0.01));
  CHECK(s.floor_height == doctest::Approx(0.0).epsilon(0.01));
}

TEST_CASE("OBJ: groups become objects, polygons are triangulated") {
  const engine::Scene s = engine::LoadScene(DataPath("two_groups.obj"));
  REQUIRE(s.objects.size() == 2);
  CHECK(s.objects[0].name == "table_top");
  CHECK(s.objects[0].category == engine::ObjectCategory::kTable);
  CHECK(s.objects[0].mesh.triangles.size() == 2);
  CHECK(s.objects[1].category == engine::ObjectCategory::kChair);
  // OBJ is y-up: the vertex (1, 0, 1) becomes (1, -1, 0).
  bool found = false;
  for (const Vec3& v : s.objects[1].mesh.vertices) found |= engine::Length(v - Vec3{1, -1, 0}) < 1e-6f;
  CHECK(found);
}

TEST_CASE("PLY: ascii with colours and binary little-endian doubles, z up") {
  const engine::Scene a = engine::LoadScene(DataPath("tri_ascii.ply"));
  REQUIRE(a.objects.size() == 1);
  CHECK(a.objects[0].name == "tri_ascii");
  CHECK(a.objects[0].mesh.triangles.size() == 2);  // a quad fanned into two triangles
  CHECK(a.objects[0].inside_rule == engine::InsideRule::kFacing);
  CHECK(a.objects[0].base_color.x == doctest::Approx(1.0));
  CHECK(a.bounds.hi.z == doctest::Approx(0.0));  // z up: no conversion
  const engine::Scene b = engine::LoadScene(DataPath("quad_binary.ply"));
  CHECK(b.objects[0].mesh.triangles.size() == 2);
  CHECK(b.bounds.lo.z == doctest::Approx(2.0));
  CHECK(b.bounds.hi.x == doctest::Approx(2.0));
  // The up axis and the scale can be overridden.
  engine::LoadOptions opt;
  opt.up = engine::UpAxis::kY;
  opt.scale = 0.5f;
  const engine::Scene c = engine::LoadScene(DataPath("quad_binary.ply"), opt);
  CHECK(c.bounds.lo.y == doctest::Approx(-1.0));  // (x, y, 2) -> (x, -2, y) * 0.5
}

TEST_CASE("categories are guessed from names") {
  using engine::ObjectCategory;
  CHECK(engine::GuessCategory("armchair_aws_SofaB_01") == ObjectCategory::kArmchair);
  CHECK(engine::GuessCategory("lsofa_aws_SofaC_01") == ObjectCategory::kSofa);
  CHECK(engine::GuessCategory("KitchenTable_01") == ObjectCategory::kTable);
  CHECK(engine::GuessCategory("ReadingDesk") == ObjectCategory::kTable);
  CHECK(engine::GuessCategory("painted_wooden_stool") == ObjectCategory::kChair);
  CHECK(engine::GuessCategory("bed_aws_Bed_01") == ObjectCategory::kBed);
  CHECK(engine::GuessCategory("bedside_table") == ObjectCategory::kTable);
  CHECK(engine::GuessCategory("living_room") == ObjectCategory::kWall);
  CHECK(engine::GuessCategory("floor_lamp") == ObjectCategory::kOther);
  CHECK(engine::GuessCategory("Floor") == ObjectCategory::kFloor);
  CHECK(engine::GuessCategory("bookshelves") == ObjectCategory::kOther);
  CHECK(engine::ParseCategory("sofa") == ObjectCategory::kSofa);
  CHECK_THROWS_AS(engine::ParseCategory("throne"), std::runtime_error);
}

TEST_CASE("floor height: a raised floor, a lone sofa-like object and a room") {
  using enginetest::Box;
  using enginetest::Quad;
  // A floor at 0.3 m with a box on it.
  engine::Scene s = enginetest::MakeScene({Quad("floor", 3, 0.3f), Box("cabinet", {0, 0, 0.3f}, {1, 1, 1.3f})});
  CHECK(s.floor_height == doctest::Approx(0.3f).epsilon(1e-3));
  // A lone box on a leg whose bottom board faces up (inconsistent winding, as in real
  // files): the board is covered from above, so it is no floor; the floor is the lowest point.
  engine::SceneObject sofa = Box("sofa", {-1, -0.5f, 0.1f}, {1, 0.5f, 0.5f});
  std::swap(sofa.mesh.triangles[0][1], sofa.mesh.triangles[0][2]);
  std::swap(sofa.mesh.triangles[1][1], sofa.mesh.triangles[1][2]);
  engine::Scene t = enginetest::MakeScene({sofa, Box("leg", {-1, -0.5f, 0}, {-0.9f, -0.4f, 0.1f})});
  CHECK(t.floor_height == doctest::Approx(0.0).epsilon(1e-3));
  const engine::Scene room = engine::LoadScene(engine::DefaultScenePath());
  CHECK(room.floor_height == doctest::Approx(0.0).epsilon(0.01));
  CHECK(room.objects.size() == 7);
  CHECK(room.objects[room.FindObject("sofa")].category == engine::ObjectCategory::kSofa);
  CHECK(room.objects[room.FindObject("living_room")].inside_rule == engine::InsideRule::kNone);
  CHECK(room.bounds.Size().x == doctest::Approx(6.05).epsilon(0.01));
}

TEST_CASE("GLB writer round trip") {
  engine::Scene s = enginetest::MakeScene({enginetest::Quad("floor", 2, 0), enginetest::Box("chair_1", {0, 0, 0}, {0.5f, 0.5f, 0.5f})});
  s.objects[1].base_color = {0.2f, 0.4f, 0.6f};
  const std::string path = (std::filesystem::temp_directory_path() / "dip_engine_roundtrip.glb").string();
  engine::WriteGlb(s, path);
  const engine::Scene r = engine::LoadScene(path);
  std::remove(path.c_str());
  REQUIRE(r.objects.size() == 2);
  CHECK(r.objects[1].name == "chair_1");
  CHECK(r.objects[1].category == engine::ObjectCategory::kChair);
  CHECK(r.objects[1].base_color.y == doctest::Approx(0.4));
  CHECK(r.ContentHash() == s.ContentHash());  // same vertices, triangles, rules and floor
}
