#include "engine/rooms/room_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace engine {
namespace {

constexpr float kPi = 3.14159265f;
// Placement order: big pieces first, so that they still fit.
const char* const kRoleOrder[] = {"bed", "lsofa", "sofa", "desk", "table", "armchair", "chair"};

// An oriented footprint rectangle on the floor.
struct Footprint {
  float cx, cy;    // centre
  float ux, uy;    // unit axis 1 (axis 2 is its left normal)
  float h1, h2;    // half extents along the axes
};

Footprint MakeFootprint(const FurnitureModel& m, const PlacedObject& p) {
  const Aabb& b = m.scene.bounds;
  const float c = std::cos(p.yaw), s = std::sin(p.yaw);
  const float lx = 0.5f * (b.lo.x + b.hi.x) * p.scale, ly = 0.5f * (b.lo.y + b.hi.y) * p.scale;
  return {p.x + c * lx - s * ly, p.y + s * lx + c * ly, c, s,
          0.5f * (b.hi.x - b.lo.x) * p.scale, 0.5f * (b.hi.y - b.lo.y) * p.scale};
}

// Separating-axis test between two rectangles grown by `gap`.
bool Overlap(const Footprint& a, const Footprint& b, float gap) {
  const float axes[4][2] = {{a.ux, a.uy}, {-a.uy, a.ux}, {b.ux, b.uy}, {-b.uy, b.ux}};
  const float dx = b.cx - a.cx, dy = b.cy - a.cy;
  for (const auto& ax : axes) {
    auto radius = [&](const Footprint& f) {
      return f.h1 * std::fabs(f.ux * ax[0] + f.uy * ax[1]) + f.h2 * std::fabs(-f.uy * ax[0] + f.ux * ax[1]);
    };
    if (std::fabs(dx * ax[0] + dy * ax[1]) > radius(a) + radius(b) + gap) return false;
  }
  return true;
}

bool InsideRoom(const Footprint& f, float half_w, float half_d, float gap) {
  const float ex = f.h1 * std::fabs(f.ux) + f.h2 * std::fabs(f.uy);
  const float ey = f.h1 * std::fabs(f.uy) + f.h2 * std::fabs(f.ux);
  return f.cx - ex >= -half_w + gap && f.cx + ex <= half_w - gap && f.cy - ey >= -half_d + gap &&
         f.cy + ey <= half_d - gap;
}

SceneObject FloorQuad(float half_w, float half_d) {
  SceneObject floor;
  floor.name = "floor";
  SetCategory(floor, ObjectCategory::kFloor);
  floor.base_color = {0.55f, 0.5f, 0.45f};
  floor.mesh.vertices = {{-half_w, -half_d, 0}, {half_w, -half_d, 0}, {half_w, half_d, 0}, {-half_w, half_d, 0}};
  floor.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  floor.mesh.colors.assign(4, floor.base_color);
  return floor;
}

}  // namespace

uint64_t Rng::Next() {
  uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

float Rng::Uniform(float lo, float hi) {
  const double u = static_cast<double>(Next() >> 11) * (1.0 / 9007199254740992.0);
  return static_cast<float>(lo + (hi - lo) * u);
}

int Rng::Int(int lo, int hi) {
  if (hi <= lo) return lo;
  return lo + static_cast<int>(Next() % static_cast<uint64_t>(hi - lo + 1));
}

SceneObject PlaceModel(const FurnitureModel& model, const PlacedObject& where) {
  SceneObject out;
  out.name = where.name;
  const ObjectCategory cat = GuessCategory(where.role == "lsofa" ? "sofa" : where.role);
  SetCategory(out, cat);
  const float c = std::cos(where.yaw), s = std::sin(where.yaw);
  bool first = true;
  for (const SceneObject& part : model.scene.objects) {
    if (first) out.base_color = part.base_color;
    first = false;
    const uint32_t base = static_cast<uint32_t>(out.mesh.vertices.size());
    for (const Vec3& v : part.mesh.vertices) {
      const Vec3 p = v * where.scale;
      out.mesh.vertices.push_back({where.x + c * p.x - s * p.y, where.y + s * p.x + c * p.y, p.z});
    }
    if (part.mesh.colors.size() == part.mesh.vertices.size())
      out.mesh.colors.insert(out.mesh.colors.end(), part.mesh.colors.begin(), part.mesh.colors.end());
    else
      out.mesh.colors.insert(out.mesh.colors.end(), part.mesh.vertices.size(), part.base_color);
    for (const auto& t : part.mesh.triangles) out.mesh.triangles.push_back({base + t[0], base + t[1], base + t[2]});
  }
  return out;
}

GeneratedRoom GenerateRoom(const FurnitureCatalog& catalog, uint64_t seed, const RoomSpec& spec) {
  if (!(spec.min_side > 0) || spec.max_side < spec.min_side)
    throw std::runtime_error("room sides: need 0 < min_side <= max_side");
  Rng rng(seed);
  GeneratedRoom room;
  room.width = rng.Uniform(spec.min_side, spec.max_side);
  room.depth = rng.Uniform(spec.min_side, spec.max_side);
  const float hw = 0.5f * room.width, hd = 0.5f * room.depth;
  room.scene.source = "";
  room.scene.objects.push_back(FloorQuad(hw, hd));
  std::vector<Footprint> taken;
  for (const char* role : kRoleOrder) {
    const auto it = spec.max_count.find(role);
    if (it == spec.max_count.end()) continue;
    const auto models = catalog.WithRole(role);
    const int count = rng.Int(0, it->second);
    if (models.empty()) continue;
    for (int n = 0; n < count; ++n) {
      const FurnitureModel& model = *models[rng.Int(0, static_cast<int>(models.size()) - 1)];
      PlacedObject p;
      p.role = role;
      p.model = model.file;
      p.name = std::string(role) + "_" + std::to_string(n);
      bool placed = false;
      for (int a = 0; a < spec.attempts && !placed; ++a) {
        p.yaw = rng.Uniform(0, 2 * kPi);
        p.x = rng.Uniform(-hw, hw);
        p.y = rng.Uniform(-hd, hd);
        const Footprint f = MakeFootprint(model, p);
        if (!InsideRoom(f, hw, hd, spec.gap)) continue;
        placed = std::none_of(taken.begin(), taken.end(), [&](const Footprint& t) { return Overlap(f, t, spec.gap); });
        if (placed) taken.push_back(f);
      }
      if (!placed) {
        ++room.skipped;
        continue;
      }
      room.placed.push_back(p);
      room.scene.objects.push_back(PlaceModel(model, p));
    }
  }
  FinalizeScene(room.scene, "generated room (seed " + std::to_string(seed) + ")");
  // The floor quad fixes the floor height at 0 even in a crowded room.
  room.scene.floor_height = 0;
  return room;
}

std::vector<InteractionPlacement> MakeInteractionPlacements(const FurnitureCatalog& catalog, uint64_t seed) {
  struct Want { const char* role; int count; bool lie; };
  const Want wants[] = {{"armchair", 3, false}, {"chair", 3, false}, {"sofa", 3, true}, {"lsofa", 1, true}};
  Rng rng(seed);
  std::vector<InteractionPlacement> out;
  for (const Want& w : wants) {
    const auto models = catalog.WithRole(w.role);
    if (models.empty()) continue;
    for (int n = 0; n < w.count; ++n) {
      const FurnitureModel& model = *models[n % models.size()];
      // The first use of a model is as shipped; reuses get another scale and yaw.
      const bool reuse = n >= static_cast<int>(models.size());
      InteractionPlacement ip;
      ip.object.role = w.role;
      ip.object.model = model.file;
      ip.object.name = std::string(w.role) + "_0";
      ip.object.scale = reuse ? rng.Uniform(0.9f, 1.1f) : 1.0f;
      ip.object.yaw = rng.Uniform(0, 2 * kPi);
      ip.can_lie = w.lie;
      char name[64];
      std::snprintf(name, sizeof(name), "interaction_%02d_%s", static_cast<int>(out.size()), w.role);
      ip.name = name;
      ip.scene.objects.push_back(FloorQuad(3.0f, 3.0f));
      ip.scene.objects.push_back(PlaceModel(model, ip.object));
      FinalizeScene(ip.scene, ip.name);
      ip.scene.floor_height = 0;
      out.push_back(std::move(ip));
    }
  }
  return out;
}

}  // namespace engine
