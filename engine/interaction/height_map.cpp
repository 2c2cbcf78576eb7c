#include "engine/interaction/height_map.h"

#include <cmath>

namespace engine {

bool HeightMap::CellOf(float x, float y, int* i, int* j) const {
  *i = static_cast<int>(std::floor((x - x0) / cell));
  *j = static_cast<int>(std::floor((y - y0) / cell));
  return Valid(*i, *j);
}

HeightMap BuildHeightMap(const SceneGeometry& geometry, int object, float cell, float clearance) {
  HeightMap m;
  const Aabb b = geometry.ObjectBounds(object);
  if (b.Empty() || !(cell > 0)) return m;
  m.cell = cell;
  m.x0 = b.lo.x - cell;
  m.y0 = b.lo.y - cell;
  m.width = static_cast<int>(std::ceil((b.hi.x - b.lo.x) / cell)) + 2;
  m.height = static_cast<int>(std::ceil((b.hi.y - b.lo.y) / cell)) + 2;
  const size_t n = static_cast<size_t>(m.width) * m.height;
  m.top.assign(n, NAN);
  m.normal_z.assign(n, 0.0f);
  m.blocked.assign(n, 0);
  const float z_start = b.hi.z + 0.05f;
  for (int j = 0; j < m.height; ++j)
    for (int i = 0; i < m.width; ++i) {
      const float x = m.x0 + (i + 0.5f) * cell, y = m.y0 + (j + 0.5f) * cell;
      const RayHit down = geometry.IntersectObject(object, {{x, y, z_start}, {0, 0, -1}});
      if (!down.hit) continue;
      const int k = m.Index(i, j);
      m.top[k] = down.point.z;
      m.normal_z[k] = std::fabs(down.normal.z);
      Ray up{{x, y, down.point.z + 0.02f}, {0, 0, 1}, clearance};
      m.blocked[k] = geometry.Intersect(up).hit ? 1 : 0;
    }
  return m;
}

}  // namespace engine
