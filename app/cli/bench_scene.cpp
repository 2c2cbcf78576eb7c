// `dip bench scene [SCENE]`: loading, BVH, the 128^3 SDF bake, exact and baked SDF queries
// for 10,720 points (67 markers x 160 frames: one reward evaluation), navmesh build and
// queries.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "app/cli/bench_registry.h"
#include "engine/geometry/sdf_grid.h"
#include "engine/navigation/navmesh.h"
#include "engine/rooms/room_generator.h"
#include "engine/scene/assets.h"
#include "engine/scene/scene_loader.h"

namespace dipcli {
namespace {

constexpr int kMarkers = 67, kFrames = 160, kPoints = kMarkers * kFrames;

struct Row {
  std::string what;
  TimingStats t;
  std::string note;
};

// Marker-like points: random positions in the walkable volume of the scene (0-1.8 m above
// the floor), where a body's markers are.
std::vector<float> BodyPoints(const engine::Scene& s, uint64_t seed) {
  engine::Rng rng(seed);
  std::vector<float> p(3 * kPoints);
  for (int i = 0; i < kPoints; ++i) {
    p[3 * i] = rng.Uniform(s.bounds.lo.x, s.bounds.hi.x);
    p[3 * i + 1] = rng.Uniform(s.bounds.lo.y, s.bounds.hi.y);
    p[3 * i + 2] = s.floor_height + rng.Uniform(0.0f, 1.8f);
  }
  return p;
}

int Run(const BenchOptions& opts) {
  const std::string path = opts.args.empty() ? engine::DefaultScenePath() : opts.args[0];
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  std::vector<Row> rows;
  engine::Scene scene;
  rows.push_back({"load scene", TimeIt(opts.repeats, [&] { scene = engine::LoadScene(path); }),
                  std::to_string(scene.TriangleCount()) + " triangles"});
  std::unique_ptr<engine::SceneGeometry> geo;
  rows.push_back({"Embree BVH build", TimeIt(opts.repeats, [&] { geo = std::make_unique<engine::SceneGeometry>(scene); }),
                  std::to_string(scene.objects.size()) + " objects (scene + one per object)"});
  engine::SdfBakeOptions bake;
  bake.resolution = 128;
  engine::SdfGrid grid;
  const int bake_repeats = std::min(opts.repeats, 3);
  rows.push_back({"SDF bake, 128 nodes on the longest side",
                  TimeIt(bake_repeats, [&] { grid = engine::SdfGrid::Bake(*geo, bake); }),
                  std::to_string(grid.Dim(0)) + "x" + std::to_string(grid.Dim(1)) + "x" + std::to_string(grid.Dim(2)) +
                      " nodes, " + std::to_string(hw) + " threads, voxel " + std::to_string(grid.Spacing()).substr(0, 5) + " m"});
  const std::vector<float> pts = BodyPoints(scene, 42);
  std::vector<float> sdf(kPoints), grad(3 * kPoints);
  rows.push_back({"exact SDF, 10,720 points, 1 thread",
                  TimeIt(opts.repeats, [&] { geo->SignedDistances(pts.data(), kPoints, sdf.data(), 1); }), "Embree"});
  rows.push_back({"exact SDF, 10,720 points, all threads",
                  TimeIt(opts.repeats, [&] { geo->SignedDistances(pts.data(), kPoints, sdf.data(), 0); }),
                  std::to_string(hw) + " threads"});
  rows.push_back({"baked SDF + gradient, 10,720 points",
                  TimeIt(std::max(opts.repeats, 20), [&] { grid.Sample(pts.data(), kPoints, sdf.data(), grad.data()); }),
                  "trilinear, 1 thread: one reward step (target < 2 ms)"});
  std::unique_ptr<engine::Navmesh> nav;
  rows.push_back({"navmesh build (agent radius 0.2 m)",
                  TimeIt(opts.repeats, [&] { nav = std::make_unique<engine::Navmesh>(scene); }),
                  std::to_string(nav->Stats().polygons) + " polygons, cell 0.05 m"});
  // Path queries between random walkable points.
  engine::Rng rng(7);
  std::vector<std::pair<engine::Vec3, engine::Vec3>> pairs;
  for (int i = 0; i < 2000 && pairs.size() < 100; ++i) {
    const engine::Vec3 a{rng.Uniform(scene.bounds.lo.x, scene.bounds.hi.x), rng.Uniform(scene.bounds.lo.y, scene.bounds.hi.y), 0};
    const engine::Vec3 b{rng.Uniform(scene.bounds.lo.x, scene.bounds.hi.x), rng.Uniform(scene.bounds.lo.y, scene.bounds.hi.y), 0};
    if (nav->InsideWalkable(a.x, a.y) && nav->InsideWalkable(b.x, b.y)) pairs.push_back({a, b});
  }
  int found = 0;
  const TimingStats path_t = TimeIt(opts.repeats, [&] {
    found = 0;
    for (const auto& [a, b] : pairs) found += nav->FindPath(a, b).status == engine::PathStatus::kOk;
  });
  TimingStats per_path = path_t;
  const double n = std::max<size_t>(1, pairs.size());
  per_path.median_ms /= n; per_path.min_ms /= n; per_path.max_ms /= n;
  rows.push_back({"navmesh path query", per_path,
                  "per path, mean of " + std::to_string(pairs.size()) + " (" + std::to_string(found) + " found)"});
  int inside = 0;
  const TimingStats walk_t = TimeIt(opts.repeats, [&] {
    inside = 0;
    for (int i = 0; i < kPoints; ++i) inside += nav->InsideWalkable(pts[3 * i], pts[3 * i + 1]);
  });
  rows.push_back({"inside-walkable test, 10,720 points", walk_t, "2-D mask lookup"});

  std::string table = "| scene benchmark (" + path.substr(path.find_last_of('/') + 1) +
                      ") | median ms | min | max | runs | notes |\n|---|---:|---:|---:|---:|---|\n";
  for (const Row& r : rows) {
    char line[400];
    std::snprintf(line, sizeof(line), "| %s | %.3f | %.3f | %.3f | %d | %s |\n", r.what.c_str(), r.t.median_ms,
                  r.t.min_ms, r.t.max_ms, r.t.runs, r.note.c_str());
    table += line;
  }
  std::printf("%s", table.c_str());
  if (!opts.markdown_out.empty()) {
    std::ofstream f(opts.markdown_out, std::ios::app);
    if (!f) throw std::runtime_error(opts.markdown_out + ": cannot append the table");
    f << "\n" << table;
  }
  return 0;
}

const BenchRegistrar kSceneBench("scene", "scene loading, BVH, SDF bake and queries, navmesh", Run);

}  // namespace
}  // namespace dipcli
