#pragma once
// Scenes built in code for the engine tests: boxes, quads, open boxes, a floor.
#include <cmath>
#include <string>

#include "engine/scene/scene.h"

namespace enginetest {

inline std::string DataPath(const std::string& name) {
  return std::string(DIP_TEST_DATA) + "/scenes/" + name;
}

// A closed axis-aligned box, outward winding; `skip_face` (0..5: -z, +z, -y, +x, +y, -x)
// leaves one face out to make an open mesh.
inline engine::SceneObject Box(const std::string& name, engine::Vec3 lo, engine::Vec3 hi, int skip_face = -1) {
  engine::SceneObject o;
  o.name = name;
  engine::SetCategory(o, engine::GuessCategory(name));
  o.mesh.vertices = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                     {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  const std::array<std::array<uint32_t, 3>, 12> tris = {{{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7},
                                                         {0, 1, 5}, {0, 5, 4}, {1, 2, 6}, {1, 6, 5},
                                                         {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}}};
  for (int f = 0; f < 6; ++f) {
    if (f == skip_face) continue;
    o.mesh.triangles.push_back(tris[2 * f]);
    o.mesh.triangles.push_back(tris[2 * f + 1]);
  }
  return o;
}

// A horizontal square at height z (a floor), facing up.
inline engine::SceneObject Quad(const std::string& name, float half, float z, float cx = 0, float cy = 0) {
  engine::SceneObject o;
  o.name = name;
  engine::SetCategory(o, engine::GuessCategory(name));
  o.mesh.vertices = {{cx - half, cy - half, z}, {cx + half, cy - half, z}, {cx + half, cy + half, z}, {cx - half, cy + half, z}};
  o.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return o;
}

// Exact distance from p to an axis-aligned box, negative inside.
inline float BoxSdf(engine::Vec3 p, engine::Vec3 lo, engine::Vec3 hi) {
  const engine::Vec3 c = (lo + hi) * 0.5f, h = (hi - lo) * 0.5f;
  const engine::Vec3 q{std::fabs(p.x - c.x) - h.x, std::fabs(p.y - c.y) - h.y, std::fabs(p.z - c.z) - h.z};
  const engine::Vec3 out{std::max(q.x, 0.0f), std::max(q.y, 0.0f), std::max(q.z, 0.0f)};
  return engine::Length(out) + std::min(std::max({q.x, q.y, q.z}), 0.0f);
}

inline engine::Scene MakeScene(std::vector<engine::SceneObject> objects) {
  engine::Scene s;
  s.objects = std::move(objects);
  engine::FinalizeScene(s, "test scene");
  return s;
}

}  // namespace enginetest
