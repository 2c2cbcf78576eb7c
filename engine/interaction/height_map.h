#pragma once
// The top surface of one object seen from above: a grid of downward ray hits.
#include <vector>

#include "engine/geometry/scene_geometry.h"

namespace engine {

struct HeightMap {
  float x0 = 0, y0 = 0;  // world position of cell (0, 0)'s corner
  float cell = 0.02f;    // metres
  int width = 0, height = 0;
  std::vector<float> top;        // world z of the first hit from above; NaN where none
  std::vector<float> normal_z;   // |normal z| of the hit triangle (1 = horizontal)
  std::vector<uint8_t> blocked;  // something of the scene lies within `clearance` above

  int Index(int i, int j) const { return j * width + i; }
  bool Valid(int i, int j) const { return i >= 0 && j >= 0 && i < width && j < height; }
  Vec3 CellCenter(int i, int j) const {
    return {x0 + (i + 0.5f) * cell, y0 + (j + 0.5f) * cell, top[Index(i, j)]};
  }
  // Cell containing the world point (x, y); false outside the map.
  bool CellOf(float x, float y, int* i, int* j) const;
};

// Casts one ray straight down per cell over the object's footprint (plus one cell) and,
// from each hit, one ray up against the whole scene to mark cells with less than
// `clearance` metres of free space above them.
HeightMap BuildHeightMap(const SceneGeometry& geometry, int object, float cell, float clearance);

}  // namespace engine
