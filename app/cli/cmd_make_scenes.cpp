// `dip make-scenes --out DIR`: DIMOS-style random test rooms and the ten sit/lie test
// placements from the shipped furniture, reproducible from a seed, written as GLB with
// TSV tables of what is where.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "app/cli/command_registry.h"
#include "engine/geometry/scene_geometry.h"
#include "engine/interaction/goal_proposal.h"
#include "engine/navigation/navmesh.h"
#include "engine/rooms/room_generator.h"
#include "engine/scene/assets.h"
#include "engine/scene/glb_writer.h"

namespace dipcli {
namespace {

constexpr float kRadToDeg = 57.2957795f;

struct MakeScenesArgs {
  std::string out;
  std::string furniture;
  uint64_t seed = 1;
  int rooms = 5;
  int pairs = 10;
  float min_pair_distance = 1.0f;
};

std::ofstream OpenTable(const std::filesystem::path& path, const char* header) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path.string() + ": cannot write");
  f << header << "\n";
  return f;
}

// Start/goal pairs on the planning navmesh with a path between them (DIMOS: 10 per room).
int WriteLocomotionPairs(std::ofstream& tsv, const std::string& room, const engine::GeneratedRoom& r,
                         const MakeScenesArgs& a, uint64_t seed) {
  const engine::Navmesh nav(r.scene);
  engine::Rng rng(seed);
  int written = 0;
  for (int attempt = 0; attempt < 4000 && written < a.pairs; ++attempt) {
    const engine::Vec3 s{rng.Uniform(-0.5f * r.width, 0.5f * r.width), rng.Uniform(-0.5f * r.depth, 0.5f * r.depth), 0};
    const engine::Vec3 g{rng.Uniform(-0.5f * r.width, 0.5f * r.width), rng.Uniform(-0.5f * r.depth, 0.5f * r.depth), 0};
    if (!nav.InsideWalkable(s.x, s.y) || !nav.InsideWalkable(g.x, g.y)) continue;
    if (std::hypot(s.x - g.x, s.y - g.y) < a.min_pair_distance) continue;
    const engine::PathResult p = nav.FindPath(s, g);
    if (p.status != engine::PathStatus::kOk) continue;
    char line[200];
    std::snprintf(line, sizeof(line), "%s\t%d\t%.3f\t%.3f\t%.3f\t%.3f\t%.3f", room.c_str(), written, s.x, s.y, g.x, g.y,
                  p.length);
    tsv << line << "\n";
    ++written;
  }
  return written;
}

int Run(const MakeScenesArgs& a) {
  namespace fs = std::filesystem;
  if (a.out.empty()) throw std::runtime_error("--out is required");
  fs::create_directories(a.out);
  const engine::FurnitureCatalog catalog =
      engine::LoadFurnitureCatalog(a.furniture.empty() ? engine::FurnitureDir() : a.furniture);
  std::printf("%zu furniture models from %s\n", catalog.models.size(), catalog.dir.c_str());

  auto rooms = OpenTable(fs::path(a.out) / "rooms.tsv", "room\tobject\trole\tmodel\tx\ty\tyaw_deg\tscale");
  auto loco = OpenTable(fs::path(a.out) / "locomotion.tsv", "room\tpair\tstart_x\tstart_y\tgoal_x\tgoal_y\tpath_m");
  for (int i = 0; i < a.rooms; ++i) {
    const uint64_t seed = a.seed * 1000003ull + static_cast<uint64_t>(i);
    const engine::GeneratedRoom r = engine::GenerateRoom(catalog, seed);
    char name[32];
    std::snprintf(name, sizeof(name), "room_%02d", i);
    engine::WriteGlb(r.scene, (fs::path(a.out) / (std::string(name) + ".glb")).string());
    for (const auto& p : r.placed) {
      char line[256];
      std::snprintf(line, sizeof(line), "%s\t%s\t%s\t%s\t%.3f\t%.3f\t%.1f\t%.3f", name, p.name.c_str(), p.role.c_str(),
                    p.model.c_str(), p.x, p.y, p.yaw * kRadToDeg, p.scale);
      rooms << line << "\n";
    }
    const int pairs = WriteLocomotionPairs(loco, name, r, a, seed ^ 0x5EEDull);
    std::printf("%s: %.1f x %.1f m, %zu objects (%d skipped for lack of room), %d start/goal pairs\n", name, r.width,
                r.depth, r.placed.size(), r.skipped, pairs);
  }

  auto inter = OpenTable(fs::path(a.out) / "interactions.tsv",
                         "scene\tobject\trole\tmodel\tscale\tyaw_deg\tactions\tstart_x\tstart_y\tpelvis_x\tpelvis_y\t"
                         "pelvis_z\tfacing_x\tfacing_y");
  for (const auto& p : engine::MakeInteractionPlacements(catalog, a.seed)) {
    engine::WriteGlb(p.scene, (fs::path(a.out) / (p.name + ".glb")).string());
    // The body starts standing in front of the object: the sit proposal's approach point.
    const engine::SceneGeometry g(p.scene);
    const engine::InteractionGoal sit = engine::ProposeGoal(p.scene, g, 1, engine::InteractionAction::kSit);
    char line[400];
    std::snprintf(line, sizeof(line), "%s\t%s\t%s\t%s\t%.3f\t%.1f\t%s\t%.3f\t%.3f\t%.3f\t%.3f\t%.3f\t%.3f\t%.3f",
                  p.name.c_str(), p.object.name.c_str(), p.object.role.c_str(), p.object.model.c_str(), p.object.scale,
                  p.object.yaw * kRadToDeg, p.can_lie ? "sit,lie" : "sit", sit.approach.x, sit.approach.y,
                  sit.pelvis.x, sit.pelvis.y, sit.pelvis.z, sit.facing.x, sit.facing.y);
    inter << line << "\n";
    std::printf("%s: %s (%s, scale %.2f)%s\n", p.name.c_str(), p.object.model.c_str(), p.object.role.c_str(),
                p.object.scale, sit.ok ? "" : (" - no sit goal: " + sit.message).c_str());
  }
  std::printf("wrote %s\n", a.out.c_str());
  return 0;
}

const CommandRegistrar kMakeScenes(
    "make-scenes", "Generate DIMOS-style random test rooms and the 10 sit/lie test placements",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<MakeScenesArgs>();
      sub.add_option("--out", a->out, "Output folder")->required();
      sub.add_option("--seed", a->seed, "Random seed (the same seed gives the same scenes)");
      sub.add_option("--rooms", a->rooms, "Number of random rooms")->check(CLI::Range(0, 1000));
      sub.add_option("--pairs", a->pairs, "Locomotion start/goal pairs per room")->check(CLI::Range(0, 1000));
      sub.add_option("--furniture", a->furniture, "Furniture folder with furniture.tsv (default: assets/furniture)");
      return [a] { return Run(*a); };
    });

}  // namespace
}  // namespace dipcli
