#include "engine/scene/floor_detection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

namespace engine {
namespace {

constexpr float kBin = 0.01f;               // histogram bin, metres
constexpr float kCosHorizontal = 0.9f;      // normal within ~25 degrees of vertical
constexpr float kSearchAboveLowest = 0.5f;  // the floor lies near the bottom of the scene
constexpr float kMinFloorArea = 0.5f;       // m^2 of horizontal area to count as a floor
constexpr float kMaxAreaBelow = 0.05f;      // fraction of all area allowed below the floor
constexpr float kOpenClearance = 0.5f;      // free height above a floor cell to call it open
constexpr float kMinOpenFraction = 0.3f;    // a floor is mostly open above (not a hidden board)
constexpr int kMaxGridSide = 512;

struct Face {
  Vec3 a, b, c;
  float z;  // centroid height
  float area;
  float normal_z;
};

// Coarse xy grid over the scene for the "is this surface open above?" test.
struct Grid {
  float x0, y0, cell;
  int w, h;
  int Clamp(int v, int hi) const { return std::min(std::max(v, 0), hi - 1); }
  int I(float x) const { return Clamp(static_cast<int>(std::floor((x - x0) / cell)), w); }
  int J(float y) const { return Clamp(static_cast<int>(std::floor((y - y0) / cell)), h); }
};

bool InTriangleXY(float px, float py, const Face& f) {
  auto s = [](float ax, float ay, float bx, float by, float cx, float cy) {
    return (ax - cx) * (by - cy) - (bx - cx) * (ay - cy);
  };
  const float d1 = s(px, py, f.a.x, f.a.y, f.b.x, f.b.y);
  const float d2 = s(px, py, f.b.x, f.b.y, f.c.x, f.c.y);
  const float d3 = s(px, py, f.c.x, f.c.y, f.a.x, f.a.y);
  const bool neg = d1 < 0 || d2 < 0 || d3 < 0, pos = d1 > 0 || d2 > 0 || d3 > 0;
  return !(neg && pos);
}

// Fraction of the cells covered by the candidate faces (those within a bin of z) that have
// at least kOpenClearance of free space above them.
float OpenFraction(const std::vector<Face>& faces, const std::vector<size_t>& candidates, float z,
                   const Grid& g) {
  std::vector<float> lowest(static_cast<size_t>(g.w) * g.h, std::numeric_limits<float>::max());
  for (const Face& f : faces) {
    const float zmax = std::max({f.a.z, f.b.z, f.c.z});
    if (zmax <= z + 0.03f) continue;
    const float zmin = std::max(std::min({f.a.z, f.b.z, f.c.z}), z);
    const int i0 = g.I(std::min({f.a.x, f.b.x, f.c.x})), i1 = g.I(std::max({f.a.x, f.b.x, f.c.x}));
    const int j0 = g.J(std::min({f.a.y, f.b.y, f.c.y})), j1 = g.J(std::max({f.a.y, f.b.y, f.c.y}));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        float& l = lowest[static_cast<size_t>(j) * g.w + i];
        l = std::min(l, zmin);
      }
  }
  std::vector<uint8_t> covered(lowest.size(), 0);
  for (size_t k : candidates) {
    const Face& f = faces[k];
    const int i0 = g.I(std::min({f.a.x, f.b.x, f.c.x})), i1 = g.I(std::max({f.a.x, f.b.x, f.c.x}));
    const int j0 = g.J(std::min({f.a.y, f.b.y, f.c.y})), j1 = g.J(std::max({f.a.y, f.b.y, f.c.y}));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (InTriangleXY(g.x0 + (i + 0.5f) * g.cell, g.y0 + (j + 0.5f) * g.cell, f))
          covered[static_cast<size_t>(j) * g.w + i] = 1;
  }
  size_t n = 0, open = 0;
  for (size_t c = 0; c < covered.size(); ++c) {
    if (!covered[c]) continue;
    ++n;
    if (lowest[c] - z >= kOpenClearance) ++open;
  }
  return n ? static_cast<float>(open) / n : 0.0f;
}

float Pick(const std::vector<Face>& faces, float z_lo, float total_area, bool use_abs, const Grid& grid) {
  auto horizontal = [&](const Face& f) {
    return (use_abs ? std::fabs(f.normal_z) : f.normal_z) >= kCosHorizontal;
  };
  auto bin_of = [&](float z) { return std::lround(std::floor((z - z_lo) / kBin)); };
  std::map<long, float> bins;  // bin index -> horizontal area
  for (const Face& f : faces)
    if (horizontal(f) && f.z <= z_lo + kSearchAboveLowest) bins[bin_of(f.z)] += f.area;
  if (bins.empty()) return NAN;
  // Merge each bin with its neighbours so that a floor split across a bin edge counts once.
  float best = 0;
  std::map<long, float> merged;
  for (const auto& [b, a] : bins) {
    float sum = a;
    if (auto it = bins.find(b - 1); it != bins.end()) sum += it->second;
    if (auto it = bins.find(b + 1); it != bins.end()) sum += it->second;
    merged[b] = sum;
    best = std::max(best, sum);
  }
  for (const auto& [b, a] : merged) {
    if (a < 0.25f * best || a < kMinFloorArea) continue;
    std::vector<size_t> members;
    float wz = 0, w = 0;
    for (size_t k = 0; k < faces.size(); ++k) {
      const Face& f = faces[k];
      if (!horizontal(f)) continue;
      const long fb = bin_of(f.z);
      if (fb < b - 1 || fb > b + 1) continue;
      members.push_back(k);
      wz += f.z * f.area;
      w += f.area;
    }
    const float z = w > 0 ? wz / w : z_lo + (b + 0.5f) * kBin;
    float below = 0;
    for (const Face& f : faces)
      if (f.z < z - 1.5f * kBin) below += f.area;
    if (below > kMaxAreaBelow * total_area) continue;  // a seat or table top, not a floor
    if (OpenFraction(faces, members, z, grid) < kMinOpenFraction) continue;  // a hidden board
    return z;
  }
  return NAN;
}

}  // namespace

float DetectFloorHeight(const Scene& scene) {
  std::vector<Face> faces;
  float z_lo = std::numeric_limits<float>::max();
  float total = 0;
  Aabb box;
  for (const auto& obj : scene.objects) {
    const auto& v = obj.mesh.vertices;
    for (const auto& t : obj.mesh.triangles) {
      const Vec3 n = Cross(v[t[1]] - v[t[0]], v[t[2]] - v[t[0]]);
      const float len = Length(n);
      if (!(len > 0)) continue;
      Face f{v[t[0]], v[t[1]], v[t[2]], (v[t[0]].z + v[t[1]].z + v[t[2]].z) / 3.0f, 0.5f * len,
             n.z / len};
      faces.push_back(f);
      total += f.area;
      z_lo = std::min({z_lo, f.a.z, f.b.z, f.c.z});
      box.Add(f.a);
      box.Add(f.b);
      box.Add(f.c);
    }
  }
  if (faces.empty()) return 0.0f;
  const Vec3 size = box.Size();
  Grid grid;
  grid.cell = std::max({0.05f, size.x / kMaxGridSide, size.y / kMaxGridSide});
  grid.x0 = box.lo.x;
  grid.y0 = box.lo.y;
  grid.w = std::max(1, static_cast<int>(std::ceil(size.x / grid.cell)));
  grid.h = std::max(1, static_cast<int>(std::ceil(size.y / grid.cell)));
  float z = Pick(faces, z_lo, total, /*use_abs=*/false, grid);
  if (std::isnan(z)) z = Pick(faces, z_lo, total, /*use_abs=*/true, grid);
  return std::isnan(z) ? z_lo : z;
}

}  // namespace engine
