#pragma once
// Connected usable surfaces on a height map (a seat, a mattress) and the grid helpers the
// goal proposal reasons with: inner distance, plane fit, the footprint's rectangle axes.
#include <vector>

#include "engine/interaction/height_map.h"

namespace engine {

struct SurfaceRegion {
  std::vector<int> cells;      // height-map indices
  std::vector<uint8_t> inside; // per height-map cell: 1 if in the region
  float height = 0;            // median top, world z
  float area = 0;              // m^2
  Vec3 normal{0, 0, 1};        // of the least-squares plane through the cells
  Vec3 centroid;               // mean cell centre at `height`
};

struct RegionCriteria {
  float min_z = 0, max_z = 0;  // world z range of usable tops
  float min_normal_z = 0.8f;   // flat enough to sit or lie on
  float max_step = 0.03f;      // neighbouring cells closer than this are connected
};

// Connected components (4-neighbour) of usable cells, largest first.
std::vector<SurfaceRegion> FindRegions(const HeightMap& map, const RegionCriteria& criteria);

// The lying surface: usable cells (as FindRegions, without the step test) within `band`
// of the dominant usable height (the mode of a 1 cm histogram), with gaps up to
// 2 * close_cells cells closed (cushion seams, whose dips fall outside the band, are filled
// where the object's top stays within 0.15 m of the mode), split into connected
// components, largest first.
std::vector<SurfaceRegion> FindBandRegions(const HeightMap& map, const RegionCriteria& criteria, float band,
                                           int close_cells);

// Per cell: distance in metres to the nearest cell outside the region (0 outside);
// 8-neighbour chamfer approximation of the Euclidean distance.
std::vector<float> InnerDistance(const HeightMap& map, const SurfaceRegion& region);

// Unit horizontal axes of the smallest-area rectangle around the object's footprint
// (every cell with a hit), searched in 1-degree steps: the object's own frame even when it
// stands at a random yaw. The first axis is the longer side.
void FootprintAxes(const HeightMap& map, Vec3* long_axis, Vec3* short_axis);

}  // namespace engine
