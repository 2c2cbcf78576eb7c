// DIMOS-style random rooms and the sit/lie placements: reproducible, within the spec, no
// overlapping furniture.
#include <doctest/doctest.h>

#include <cmath>
#include <map>

#include "engine/rooms/room_generator.h"
#include "engine/scene/assets.h"

namespace {

const engine::FurnitureCatalog& Catalog() {
  static const engine::FurnitureCatalog catalog = engine::LoadFurnitureCatalog(engine::FurnitureDir());
  return catalog;
}

// Every object's footprint rasterised at 2 cm (triangle interiors, xy): no cell is claimed
// by two objects, and every cell lies on the floor.
void CheckNoOverlap(const engine::GeneratedRoom& room) {
  const float cell = 0.02f;
  const int w = static_cast<int>(std::ceil(room.width / cell)), h = static_cast<int>(std::ceil(room.depth / cell));
  std::vector<int> owner(static_cast<size_t>(w) * h, -1);
  int outside = 0, overlaps = 0;
  for (size_t o = 1; o < room.scene.objects.size(); ++o) {  // object 0 is the floor
    const auto& m = room.scene.objects[o].mesh;
    for (const auto& t : m.triangles) {
      const engine::Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
      const float area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
      if (std::fabs(area) < 1e-8f) continue;
      for (float u = 0.1f; u < 1; u += 0.2f)
        for (float v = 0.1f; u + v < 1; v += 0.2f) {
          const engine::Vec3 p = a + (b - a) * u + (c - a) * v;
          const int i = static_cast<int>(std::floor((p.x + 0.5f * room.width) / cell));
          const int j = static_cast<int>(std::floor((p.y + 0.5f * room.depth) / cell));
          if (i < 0 || j < 0 || i >= w || j >= h) {
            ++outside;
            continue;
          }
          int& own = owner[static_cast<size_t>(j) * w + i];
          if (own >= 0 && own != static_cast<int>(o)) ++overlaps;
          own = static_cast<int>(o);
        }
    }
  }
  CHECK(outside == 0);
  CHECK(overlaps == 0);
}

}  // namespace

TEST_CASE("random rooms: reproducible from the seed, within the DIMOS spec") {
  const engine::RoomSpec spec;
  for (uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    CAPTURE(seed);
    const engine::GeneratedRoom a = engine::GenerateRoom(Catalog(), seed, spec);
    const engine::GeneratedRoom b = engine::GenerateRoom(Catalog(), seed, spec);
    CHECK(a.scene.ContentHash() == b.scene.ContentHash());
    CHECK(a.width >= 2.0f);
    CHECK(a.width <= 7.0f);
    CHECK(a.depth >= 2.0f);
    CHECK(a.depth <= 7.0f);
    CHECK(a.scene.floor_height == 0.0f);
    CHECK(a.scene.objects[0].category == engine::ObjectCategory::kFloor);
    std::map<std::string, int> count;
    for (const auto& p : a.placed) ++count[p.role];
    for (const auto& [role, n] : count) CHECK(n <= spec.max_count.at(role));
    CHECK(a.scene.objects.size() == a.placed.size() + 1);
    CheckNoOverlap(a);
  }
  CHECK(engine::GenerateRoom(Catalog(), 1).scene.ContentHash() != engine::GenerateRoom(Catalog(), 2).scene.ContentHash());
}

TEST_CASE("sit/lie placements: 3 armchairs, 3 chairs, 3 sofas, 1 L-sofa") {
  const auto placements = engine::MakeInteractionPlacements(Catalog(), 7);
  REQUIRE(placements.size() == 10);
  std::map<std::string, int> count;
  for (const auto& p : placements) {
    ++count[p.object.role];
    CHECK(p.scene.objects.size() == 2);
    CHECK(p.can_lie == (p.object.role == "sofa" || p.object.role == "lsofa"));
    CHECK(p.object.scale >= 0.9f);
    CHECK(p.object.scale <= 1.1f);
  }
  CHECK(count["armchair"] == 3);
  CHECK(count["chair"] == 3);
  CHECK(count["sofa"] == 3);
  CHECK(count["lsofa"] == 1);
  // The one armchair model is reused at other scales.
  CHECK(placements[0].object.model == placements[1].object.model);
  CHECK(placements[0].object.scale == 1.0f);
  CHECK(placements[1].object.scale != 1.0f);
}
