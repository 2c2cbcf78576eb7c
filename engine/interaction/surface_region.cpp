#include "engine/interaction/surface_region.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>

namespace engine {

namespace {

std::vector<uint8_t> Usable(const HeightMap& map, const RegionCriteria& c) {
  std::vector<uint8_t> usable(map.top.size(), 0);
  for (size_t k = 0; k < map.top.size(); ++k) {
    const float t = map.top[k];
    usable[k] = !std::isnan(t) && t >= c.min_z && t <= c.max_z && map.normal_z[k] >= c.min_normal_z &&
                !map.blocked[k];
  }
  return usable;
}

// Connected components of `usable` (4-neighbour; neighbours further apart in height than
// max_step are not connected), with their height, area, plane and centroid.
std::vector<SurfaceRegion> Components(const HeightMap& map, const std::vector<uint8_t>& usable, float max_step) {
  const size_t n = map.top.size();
  std::vector<int> label(n, -1);
  std::vector<SurfaceRegion> regions;
  const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
  for (int start = 0; start < static_cast<int>(n); ++start) {
    if (!usable[start] || label[start] >= 0) continue;
    SurfaceRegion r;
    std::deque<int> queue{start};
    label[start] = static_cast<int>(regions.size());
    while (!queue.empty()) {
      const int k = queue.front();
      queue.pop_front();
      r.cells.push_back(k);
      const int i = k % map.width, j = k / map.width;
      for (int d = 0; d < 4; ++d) {
        const int ni = i + di[d], nj = j + dj[d];
        if (!map.Valid(ni, nj)) continue;
        const int nk = map.Index(ni, nj);
        if (!usable[nk] || label[nk] >= 0 || std::fabs(map.top[nk] - map.top[k]) > max_step) continue;
        label[nk] = label[start];
        queue.push_back(nk);
      }
    }
    regions.push_back(std::move(r));
  }
  for (auto& r : regions) {
    r.inside.assign(n, 0);
    std::vector<float> tops;
    double sx = 0, sy = 0;
    for (int k : r.cells) {
      r.inside[k] = 1;
      tops.push_back(map.top[k]);
      const Vec3 p = map.CellCenter(k % map.width, k / map.width);
      sx += p.x;
      sy += p.y;
    }
    std::nth_element(tops.begin(), tops.begin() + tops.size() / 2, tops.end());
    r.height = tops[tops.size() / 2];
    r.area = static_cast<float>(r.cells.size()) * map.cell * map.cell;
    r.centroid = {static_cast<float>(sx / r.cells.size()), static_cast<float>(sy / r.cells.size()), r.height};
    // Plane z = a (x - cx) + b (y - cy) + c by least squares; normal (-a, -b, 1).
    double sxx = 0, sxy = 0, syy = 0, sxz = 0, syz = 0;
    for (int k : r.cells) {
      const Vec3 p = map.CellCenter(k % map.width, k / map.width);
      const double dx = p.x - r.centroid.x, dy = p.y - r.centroid.y, dz = p.z - r.height;
      sxx += dx * dx; sxy += dx * dy; syy += dy * dy; sxz += dx * dz; syz += dy * dz;
    }
    const double det = sxx * syy - sxy * sxy;
    if (std::fabs(det) > 1e-12) {
      const double a = (sxz * syy - syz * sxy) / det, b = (syz * sxx - sxz * sxy) / det;
      r.normal = Normalize({static_cast<float>(-a), static_cast<float>(-b), 1.0f});
    }
  }
  std::sort(regions.begin(), regions.end(),
            [](const SurfaceRegion& a, const SurfaceRegion& b) { return a.cells.size() > b.cells.size(); });
  return regions;
}

}  // namespace

std::vector<SurfaceRegion> FindRegions(const HeightMap& map, const RegionCriteria& c) {
  return Components(map, Usable(map, c), c.max_step);
}

std::vector<SurfaceRegion> FindBandRegions(const HeightMap& map, const RegionCriteria& c, float band,
                                           int close_cells) {
  const std::vector<uint8_t> usable = Usable(map, c);
  std::map<int, int> hist;  // 1 cm bins
  for (size_t k = 0; k < usable.size(); ++k)
    if (usable[k]) ++hist[static_cast<int>(std::floor(map.top[k] * 100))];
  if (hist.empty()) return {};
  int mode = hist.begin()->first, best = -1;
  for (const auto& [b, count] : hist) {
    int smoothed = 0;
    for (int d = -2; d <= 2; ++d)
      if (auto it = hist.find(b + d); it != hist.end()) smoothed += it->second;
    if (smoothed > best) { best = smoothed; mode = b; }
  }
  const float z = (mode + 0.5f) * 0.01f;
  const int w = map.width, h = map.height;
  std::vector<uint8_t> mask(usable.size(), 0);
  for (size_t k = 0; k < usable.size(); ++k) mask[k] = usable[k] && std::fabs(map.top[k] - z) <= band;
  // Closing: dilate, then erode, by close_cells (square neighbourhoods).
  auto morph = [&](const std::vector<uint8_t>& in, bool dilate) {
    std::vector<uint8_t> out(in.size(), 0);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        bool any = false, all = true;
        for (int dj = -close_cells; dj <= close_cells; ++dj)
          for (int di = -close_cells; di <= close_cells; ++di) {
            const bool v = map.Valid(i + di, j + dj) && in[map.Index(i + di, j + dj)];
            any |= v;
            all &= v;
          }
        out[map.Index(i, j)] = dilate ? any : all;
      }
    return out;
  };
  const std::vector<uint8_t> closed = morph(morph(mask, true), false);
  for (size_t k = 0; k < mask.size(); ++k)
    if (closed[k] && !mask[k] && !std::isnan(map.top[k]) && std::fabs(map.top[k] - z) <= 0.15f && !map.blocked[k])
      mask[k] = 1;
  std::vector<SurfaceRegion> regions = Components(map, mask, std::numeric_limits<float>::infinity());
  // Fill each region's holes (cells not connected to the map's border through cells
  // outside the region): a body bridges a seam's gap.
  for (SurfaceRegion& r : regions) {
    std::vector<uint8_t> outside(r.inside.size(), 0);
    std::deque<int> queue;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        if ((i == 0 || j == 0 || i == w - 1 || j == h - 1) && !r.inside[map.Index(i, j)]) {
          outside[map.Index(i, j)] = 1;
          queue.push_back(map.Index(i, j));
        }
    while (!queue.empty()) {
      const int k = queue.front();
      queue.pop_front();
      const int i = k % w, j = k / w;
      const int ni[4] = {i + 1, i - 1, i, i}, nj[4] = {j, j, j + 1, j - 1};
      for (int d = 0; d < 4; ++d) {
        if (!map.Valid(ni[d], nj[d])) continue;
        const int nk = map.Index(ni[d], nj[d]);
        if (outside[nk] || r.inside[nk]) continue;
        outside[nk] = 1;
        queue.push_back(nk);
      }
    }
    for (size_t k = 0; k < r.inside.size(); ++k)
      if (!outside[k] && !r.inside[k]) {
        r.inside[k] = 1;
        r.cells.push_back(static_cast<int>(k));
      }
    r.area = static_cast<float>(r.cells.size()) * map.cell * map.cell;
  }
  return regions;
}

std::vector<float> InnerDistance(const HeightMap& map, const SurfaceRegion& region) {
  const int w = map.width, h = map.height;
  const float big = 1e9f;
  std::vector<float> d(static_cast<size_t>(w) * h, 0.0f);
  for (size_t k = 0; k < d.size(); ++k) d[k] = region.inside[k] ? big : 0.0f;
  const float a = map.cell, b = map.cell * 1.41421356f;
  auto at = [&](int i, int j) { return (i < 0 || j < 0 || i >= w || j >= h) ? 0.0f : d[j * w + i]; };
  // Two chamfer passes; cells at the map border count as next to the outside.
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      float& v = d[j * w + i];
      if (v == 0) continue;
      v = std::min({v, at(i - 1, j) + a, at(i, j - 1) + a, at(i - 1, j - 1) + b, at(i + 1, j - 1) + b});
    }
  for (int j = h - 1; j >= 0; --j)
    for (int i = w - 1; i >= 0; --i) {
      float& v = d[j * w + i];
      if (v == 0) continue;
      v = std::min({v, at(i + 1, j) + a, at(i, j + 1) + a, at(i + 1, j + 1) + b, at(i - 1, j + 1) + b});
    }
  return d;
}

void FootprintAxes(const HeightMap& map, Vec3* long_axis, Vec3* short_axis) {
  std::vector<Vec3> pts;
  for (int j = 0; j < map.height; ++j)
    for (int i = 0; i < map.width; ++i)
      if (!std::isnan(map.top[map.Index(i, j)])) pts.push_back(map.CellCenter(i, j));
  float best_area = std::numeric_limits<float>::max(), best_theta = 0, best_len[2] = {0, 0};
  for (int deg = 0; deg < 90; ++deg) {
    const float th = deg * 3.14159265f / 180.0f, c = std::cos(th), s = std::sin(th);
    float lo[2] = {1e9f, 1e9f}, hi[2] = {-1e9f, -1e9f};
    for (const Vec3& p : pts) {
      const float u = c * p.x + s * p.y, v = -s * p.x + c * p.y;
      lo[0] = std::min(lo[0], u); hi[0] = std::max(hi[0], u);
      lo[1] = std::min(lo[1], v); hi[1] = std::max(hi[1], v);
    }
    const float area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
    if (area < best_area - 1e-6f) {
      best_area = area;
      best_theta = th;
      best_len[0] = hi[0] - lo[0];
      best_len[1] = hi[1] - lo[1];
    }
  }
  Vec3 u{std::cos(best_theta), std::sin(best_theta), 0}, v{-std::sin(best_theta), std::cos(best_theta), 0};
  if (best_len[1] > best_len[0]) std::swap(u, v);
  *long_axis = u;
  *short_axis = v;
}

}  // namespace engine
