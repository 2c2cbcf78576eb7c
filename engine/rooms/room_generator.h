#pragma once
// DIMOS-style random test rooms and the sit/lie test placements, reproducible from a seed.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/rooms/furniture_catalog.h"
#include "engine/scene/scene.h"

namespace engine {

struct RoomSpec {
  float min_side = 2.0f, max_side = 7.0f;  // room sides, metres
  // Up to this many of each role (DIMOS): the count is drawn uniformly from 0..max.
  std::map<std::string, int> max_count = {{"armchair", 4}, {"chair", 4}, {"bed", 1}, {"sofa", 2},
                                          {"lsofa", 1},    {"desk", 2},  {"table", 2}};
  float gap = 0.05f;    // minimum distance between footprints and to the room's edge
  int attempts = 200;   // random positions tried per object before giving up on it
};

struct PlacedObject {
  std::string name;   // object name in the scene, e.g. "armchair_1"
  std::string role;
  std::string model;  // catalogue file
  float x = 0, y = 0, yaw = 0, scale = 1;  // yaw in radians about +z
};

struct GeneratedRoom {
  Scene scene;  // floor quad ("floor") plus the placed furniture, finalized
  float width = 0, depth = 0;  // the floor spans [-width/2, width/2] x [-depth/2, depth/2]
  std::vector<PlacedObject> placed;
  int skipped = 0;  // objects drawn that found no free spot
};

// One random room: sides uniform in [min_side, max_side], each role's count uniform in
// 0..max, random model, uniform yaw, uniform position with no overlapping footprints.
GeneratedRoom GenerateRoom(const FurnitureCatalog& catalog, uint64_t seed, const RoomSpec& spec = {});

struct InteractionPlacement {
  std::string name;  // e.g. "interaction_03_chair"
  PlacedObject object;
  bool can_lie = false;  // sofas and the L-sofa; chairs and armchairs are sit only
  Scene scene;           // a 6 x 6 m floor plus the object at the origin
};

// The ten sit/lie test objects of DIMOS: 3 armchairs, 3 chairs, 3 sofas, 1 L-sofa, reusing
// models with other scales (0.9-1.1) and yaws where the catalogue has fewer.
std::vector<InteractionPlacement> MakeInteractionPlacements(const FurnitureCatalog& catalog, uint64_t seed);

// A model placed in the world: rotated by yaw about z, scaled, moved to (x, y, 0).
SceneObject PlaceModel(const FurnitureModel& model, const PlacedObject& where);

// Deterministic random numbers (SplitMix64), the same on every platform.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t Next();
  float Uniform(float lo, float hi);  // [lo, hi)
  int Int(int lo, int hi);            // [lo, hi]

 private:
  uint64_t state_;
};

}  // namespace engine
