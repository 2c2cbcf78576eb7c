#include "engine/navigation/navmesh.h"

#include <DetourNavMesh.h>
#include <DetourNavMeshBuilder.h>
#include <DetourNavMeshQuery.h>
#include <Recast.h>

#include "engine/geometry/triangle_math.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace engine {
namespace {

constexpr int kMaxGridCells = 4000;   // per side of the single Recast tile
constexpr int kMaxPathPolys = 512;
constexpr int kMaxNodes = 4096;
constexpr float kOnMeshTolerance = 0.05f;  // metres between a point and the mesh (one cell)

// Recast is y-up: world (x, y, z) <-> Recast (x, z, -y), a proper rotation.
void ToRecast(const Vec3& p, float* r) { r[0] = p.x; r[1] = p.z; r[2] = -p.y; }
Vec3 FromRecast(const float* r) { return {r[0], -r[2], r[1]}; }

// Owning wrappers for Recast's C-style objects.
struct RecastData {
  rcHeightfield* hf = nullptr;
  rcCompactHeightfield* chf = nullptr;
  rcContourSet* cset = nullptr;
  rcPolyMesh* pmesh = nullptr;
  rcPolyMeshDetail* dmesh = nullptr;
  ~RecastData() {
    rcFreeHeightField(hf);
    rcFreeCompactHeightfield(chf);
    rcFreeContourSet(cset);
    rcFreePolyMesh(pmesh);
    rcFreePolyMeshDetail(dmesh);
  }
};

float TriangleSign(float px, float py, float ax, float ay, float bx, float by) {
  return (px - bx) * (ay - by) - (ax - bx) * (py - by);
}

}  // namespace

struct Navmesh::Impl {
  NavmeshOptions options;
  NavmeshStats stats;
  float floor = 0;
  dtNavMesh* nav = nullptr;
  dtNavMeshQuery* query = nullptr;  // guarded by mutex
  mutable std::mutex mutex;
  dtQueryFilter filter;
  // Floor-level walkable mask, row-major, mask_w x mask_h cells from mask_origin.
  std::vector<uint8_t> mask;
  int mask_w = 0, mask_h = 0;
  float mask_x0 = 0, mask_y0 = 0;

  ~Impl() {
    dtFreeNavMeshQuery(query);
    dtFreeNavMesh(nav);
  }

  bool Nearest(const Vec3& p, float half_xy, float half_z, dtPolyRef* ref, Vec3* point) const {
    float c[3], ext[3] = {half_xy, half_z, half_xy}, out[3];
    ToRecast(p, c);
    *ref = 0;
    if (dtStatusFailed(query->findNearestPoly(c, ext, &filter, ref, out)) || *ref == 0) return false;
    *point = FromRecast(out);
    return true;
  }

  void RasterizeMask(const rcPolyMeshDetail& dm, const Aabb& bounds) {
    const float cell = options.mask_cell;
    mask_x0 = bounds.lo.x;
    mask_y0 = bounds.lo.y;
    mask_w = std::max(1, static_cast<int>(std::ceil((bounds.hi.x - bounds.lo.x) / cell)));
    mask_h = std::max(1, static_cast<int>(std::ceil((bounds.hi.y - bounds.lo.y) / cell)));
    mask.assign(static_cast<size_t>(mask_w) * mask_h, 0);
    const float z_lo = floor - 0.1f, z_hi = floor + options.max_climb + 0.1f;
    for (int m = 0; m < dm.nmeshes; ++m) {
      const unsigned int* sub = &dm.meshes[m * 4];
      const float* verts = &dm.verts[sub[0] * 3];
      for (unsigned t = 0; t < sub[3]; ++t) {
        const unsigned char* tri = &dm.tris[(sub[2] + t) * 4];
        Vec3 v[3];
        for (int k = 0; k < 3; ++k) v[k] = FromRecast(&verts[tri[k] * 3]);
        const float zmax = std::max({v[0].z, v[1].z, v[2].z});
        const float zmin = std::min({v[0].z, v[1].z, v[2].z});
        if (zmax > z_hi || zmin < z_lo) continue;  // platforms (table tops, seats)
        const float x0 = std::min({v[0].x, v[1].x, v[2].x}), x1 = std::max({v[0].x, v[1].x, v[2].x});
        const float y0 = std::min({v[0].y, v[1].y, v[2].y}), y1 = std::max({v[0].y, v[1].y, v[2].y});
        const int i0 = std::max(0, static_cast<int>(std::floor((x0 - mask_x0) / cell)));
        const int i1 = std::min(mask_w - 1, static_cast<int>(std::floor((x1 - mask_x0) / cell)));
        const int j0 = std::max(0, static_cast<int>(std::floor((y0 - mask_y0) / cell)));
        const int j1 = std::min(mask_h - 1, static_cast<int>(std::floor((y1 - mask_y0) / cell)));
        for (int j = j0; j <= j1; ++j)
          for (int i = i0; i <= i1; ++i) {
            const float px = mask_x0 + (i + 0.5f) * cell, py = mask_y0 + (j + 0.5f) * cell;
            const float d1 = TriangleSign(px, py, v[0].x, v[0].y, v[1].x, v[1].y);
            const float d2 = TriangleSign(px, py, v[1].x, v[1].y, v[2].x, v[2].y);
            const float d3 = TriangleSign(px, py, v[2].x, v[2].y, v[0].x, v[0].y);
            const bool neg = d1 < 0 || d2 < 0 || d3 < 0, pos = d1 > 0 || d2 > 0 || d3 > 0;
            if (!(neg && pos)) mask[static_cast<size_t>(j) * mask_w + i] = 1;
          }
      }
    }
    size_t cells = 0;
    for (uint8_t c : mask) cells += c;
    stats.walkable_area_m2 = static_cast<float>(cells) * cell * cell;
  }
};

Navmesh::Navmesh(const Scene& scene, const NavmeshOptions& options) : impl_(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  m.options = options;
  m.floor = scene.floor_height;
  if (!(options.cell_size > 0) || !(options.cell_height > 0) || !(options.agent_radius >= 0) ||
      !(options.agent_height > 0) || !(options.mask_cell > 0))
    throw std::runtime_error("navmesh: cell sizes and agent height must be positive");

  // Triangles in Recast's frame, plus a floor quad over the scene at the floor height.
  std::vector<float> verts;
  std::vector<int> tris;
  std::vector<unsigned char> areas;
  const float walkable_cos = std::cos(options.max_slope_deg * 3.14159265f / 180.0f);
  auto add_vertex = [&](const Vec3& p) {
    float r[3];
    ToRecast(p, r);
    verts.insert(verts.end(), r, r + 3);
    return static_cast<int>(verts.size() / 3 - 1);
  };
  for (const auto& obj : scene.objects) {
    const int base = static_cast<int>(verts.size() / 3);
    for (const auto& v : obj.mesh.vertices) add_vertex(v);
    for (const auto& t : obj.mesh.triangles) {
      const auto& v = obj.mesh.vertices;
      const Vec3 n = TriangleNormal(v[t[0]], v[t[1]], v[t[2]]);
      // Either winding: the top of a rasterised span is what Recast walks on.
      areas.push_back(std::fabs(n.z) >= walkable_cos ? RC_WALKABLE_AREA : RC_NULL_AREA);
      tris.insert(tris.end(), {base + static_cast<int>(t[0]), base + static_cast<int>(t[1]),
                               base + static_cast<int>(t[2])});
    }
  }
  const Aabb& b = scene.bounds;
  const float fz = scene.floor_height;
  const int q0 = add_vertex({b.lo.x, b.lo.y, fz}), q1 = add_vertex({b.hi.x, b.lo.y, fz});
  const int q2 = add_vertex({b.hi.x, b.hi.y, fz}), q3 = add_vertex({b.lo.x, b.hi.y, fz});
  tris.insert(tris.end(), {q0, q1, q2, q0, q2, q3});
  areas.insert(areas.end(), {RC_WALKABLE_AREA, RC_WALKABLE_AREA});

  rcConfig cfg;
  std::memset(&cfg, 0, sizeof(cfg));
  cfg.cs = options.cell_size;
  cfg.ch = options.cell_height;
  cfg.walkableSlopeAngle = options.max_slope_deg;
  cfg.walkableHeight = static_cast<int>(std::ceil(options.agent_height / cfg.ch));
  cfg.walkableClimb = static_cast<int>(std::floor(options.max_climb / cfg.ch));
  cfg.walkableRadius = static_cast<int>(std::ceil(options.agent_radius / cfg.cs));
  cfg.maxEdgeLen = static_cast<int>(12.0f / cfg.cs);
  cfg.maxSimplificationError = 1.3f;
  cfg.minRegionArea = 8 * 8;
  cfg.mergeRegionArea = 20 * 20;
  cfg.maxVertsPerPoly = 6;
  cfg.detailSampleDist = 6 * cfg.cs;
  cfg.detailSampleMaxError = 1 * cfg.ch;
  Vec3 lo{b.lo.x - 0.1f, b.lo.y - 0.1f, std::min(b.lo.z, fz) - 0.1f};
  Vec3 hi{b.hi.x + 0.1f, b.hi.y + 0.1f, std::max(b.hi.z, fz + options.agent_height) + 0.1f};
  // Recast's box in its own frame: x, z (up), -y.
  cfg.bmin[0] = lo.x; cfg.bmin[1] = lo.z; cfg.bmin[2] = -hi.y;
  cfg.bmax[0] = hi.x; cfg.bmax[1] = hi.z; cfg.bmax[2] = -lo.y;
  rcCalcGridSize(cfg.bmin, cfg.bmax, cfg.cs, &cfg.width, &cfg.height);
  if (cfg.width > kMaxGridCells || cfg.height > kMaxGridCells)
    throw std::runtime_error("navmesh: the scene is too large for one tile (" +
                             std::to_string(cfg.width) + " x " + std::to_string(cfg.height) +
                             " cells of " + std::to_string(cfg.cs) + " m)");
  m.stats.grid_width = cfg.width;
  m.stats.grid_height = cfg.height;

  rcContext ctx(false);
  RecastData rd;
  auto fail = [](const char* step) { throw std::runtime_error(std::string("navmesh: Recast failed at ") + step); };
  rd.hf = rcAllocHeightfield();
  if (!rd.hf || !rcCreateHeightfield(&ctx, *rd.hf, cfg.width, cfg.height, cfg.bmin, cfg.bmax, cfg.cs, cfg.ch))
    fail("creating the heightfield");
  if (!rcRasterizeTriangles(&ctx, verts.data(), static_cast<int>(verts.size() / 3), tris.data(),
                            areas.data(), static_cast<int>(areas.size()), *rd.hf, cfg.walkableClimb))
    fail("rasterising");
  rcFilterLowHangingWalkableObstacles(&ctx, cfg.walkableClimb, *rd.hf);
  rcFilterLedgeSpans(&ctx, cfg.walkableHeight, cfg.walkableClimb, *rd.hf);
  rcFilterWalkableLowHeightSpans(&ctx, cfg.walkableHeight, *rd.hf);
  rd.chf = rcAllocCompactHeightfield();
  if (!rd.chf || !rcBuildCompactHeightfield(&ctx, cfg.walkableHeight, cfg.walkableClimb, *rd.hf, *rd.chf))
    fail("compacting the heightfield");
  if (cfg.walkableRadius > 0 && !rcErodeWalkableArea(&ctx, cfg.walkableRadius, *rd.chf))
    fail("eroding by the agent radius");
  if (!rcBuildDistanceField(&ctx, *rd.chf)) fail("building the distance field");
  if (!rcBuildRegions(&ctx, *rd.chf, 0, cfg.minRegionArea, cfg.mergeRegionArea)) fail("building regions");
  rd.cset = rcAllocContourSet();
  if (!rd.cset || !rcBuildContours(&ctx, *rd.chf, cfg.maxSimplificationError, cfg.maxEdgeLen, *rd.cset))
    fail("building contours");
  rd.pmesh = rcAllocPolyMesh();
  if (!rd.pmesh || !rcBuildPolyMesh(&ctx, *rd.cset, cfg.maxVertsPerPoly, *rd.pmesh)) fail("building polygons");
  rd.dmesh = rcAllocPolyMeshDetail();
  if (!rd.dmesh || !rcBuildPolyMeshDetail(&ctx, *rd.pmesh, *rd.chf, cfg.detailSampleDist,
                                          cfg.detailSampleMaxError, *rd.dmesh))
    fail("building the detail mesh");
  if (rd.pmesh->npolys == 0)
    throw std::runtime_error("navmesh: no walkable area (is there a floor under the scene?)");
  for (int i = 0; i < rd.pmesh->npolys; ++i) rd.pmesh->flags[i] = 1;
  m.stats.polygons = rd.pmesh->npolys;
  m.stats.vertices = rd.pmesh->nverts;

  dtNavMeshCreateParams params;
  std::memset(&params, 0, sizeof(params));
  params.verts = rd.pmesh->verts;
  params.vertCount = rd.pmesh->nverts;
  params.polys = rd.pmesh->polys;
  params.polyAreas = rd.pmesh->areas;
  params.polyFlags = rd.pmesh->flags;
  params.polyCount = rd.pmesh->npolys;
  params.nvp = rd.pmesh->nvp;
  params.detailMeshes = rd.dmesh->meshes;
  params.detailVerts = rd.dmesh->verts;
  params.detailVertsCount = rd.dmesh->nverts;
  params.detailTris = rd.dmesh->tris;
  params.detailTriCount = rd.dmesh->ntris;
  params.walkableHeight = options.agent_height;
  params.walkableRadius = options.agent_radius;
  params.walkableClimb = options.max_climb;
  std::memcpy(params.bmin, rd.pmesh->bmin, sizeof(params.bmin));
  std::memcpy(params.bmax, rd.pmesh->bmax, sizeof(params.bmax));
  params.cs = cfg.cs;
  params.ch = cfg.ch;
  params.buildBvTree = true;
  unsigned char* data = nullptr;
  int size = 0;
  if (!dtCreateNavMeshData(&params, &data, &size))
    throw std::runtime_error("navmesh: Detour could not create the mesh data (too many vertices?)");
  m.nav = dtAllocNavMesh();
  if (!m.nav || dtStatusFailed(m.nav->init(data, size, DT_TILE_FREE_DATA))) {
    dtFree(data);
    throw std::runtime_error("navmesh: Detour could not initialise the mesh");
  }
  m.query = dtAllocNavMeshQuery();
  if (!m.query || dtStatusFailed(m.query->init(m.nav, kMaxNodes)))
    throw std::runtime_error("navmesh: Detour could not initialise the query");
  m.RasterizeMask(*rd.dmesh, scene.bounds);
  m.stats.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Navmesh::~Navmesh() = default;

const NavmeshStats& Navmesh::Stats() const { return impl_->stats; }
const NavmeshOptions& Navmesh::Options() const { return impl_->options; }

bool Navmesh::InsideWalkable(float x, float y) const {
  const Impl& m = *impl_;
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  const int i = static_cast<int>(std::floor((x - m.mask_x0) / m.options.mask_cell));
  const int j = static_cast<int>(std::floor((y - m.mask_y0) / m.options.mask_cell));
  if (i < 0 || j < 0 || i >= m.mask_w || j >= m.mask_h) return false;
  return m.mask[static_cast<size_t>(j) * m.mask_w + i] != 0;
}

bool Navmesh::NearestWalkable(const Vec3& p, float search_radius, Vec3* out) const {
  if (!IsFinite(p)) return false;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  dtPolyRef ref;
  Vec3 q;
  if (!impl_->Nearest({p.x, p.y, impl_->floor}, search_radius, 0.5f, &ref, &q)) return false;
  if (out) *out = q;
  return true;
}

PathResult Navmesh::FindPath(const Vec3& start, const Vec3& goal) const {
  Impl& m = *impl_;
  PathResult r;
  r.end = start;
  if (!IsFinite(start) || !IsFinite(goal)) {
    r.message = "start or goal is not a finite point";
    return r;
  }
  std::lock_guard<std::mutex> lock(m.mutex);
  const Vec3 s{start.x, start.y, m.floor}, g{goal.x, goal.y, m.floor};
  auto horizontal = [](const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.y - b.y); };
  dtPolyRef sref, gref;
  Vec3 s_on, g_on;
  if (!m.Nearest(s, 1.0f, 0.5f, &sref, &s_on)) {
    r.message = "the start is not on (or within 1 m of) the walkable area";
    return r;
  }
  const bool goal_found = m.Nearest(g, 3.0f, 0.5f, &gref, &g_on);
  if (!goal_found) {
    r.status = PathStatus::kGoalOffMesh;
    r.message = "the goal is more than 3 m from any walkable area";
    return r;
  }
  const bool goal_on_mesh = horizontal(g_on, g) <= kOnMeshTolerance;
  float sp[3], ep[3];
  ToRecast(s_on, sp);
  ToRecast(g_on, ep);
  dtPolyRef polys[kMaxPathPolys];
  int npolys = 0;
  const dtStatus st = m.query->findPath(sref, gref, sp, ep, &m.filter, polys, &npolys, kMaxPathPolys);
  if (dtStatusFailed(st) || npolys == 0) {
    r.status = PathStatus::kUnreachable;
    r.message = "Detour found no path";
    return r;
  }
  // A partial path ends at the polygon nearest the goal: move the end point there.
  float end_pos[3];
  std::memcpy(end_pos, ep, sizeof(end_pos));
  const bool partial = dtStatusDetail(st, DT_PARTIAL_RESULT) || polys[npolys - 1] != gref;
  if (partial) m.query->closestPointOnPoly(polys[npolys - 1], ep, end_pos, nullptr);
  float straight[kMaxPathPolys * 3];
  int nstraight = 0;
  m.query->findStraightPath(sp, end_pos, polys, npolys, straight, nullptr, nullptr, &nstraight, kMaxPathPolys);
  for (int i = 0; i < nstraight; ++i) {
    Vec3 w = FromRecast(&straight[3 * i]);
    w.z = m.floor;
    r.waypoints.push_back(w);
  }
  for (size_t i = 1; i < r.waypoints.size(); ++i) r.length += horizontal(r.waypoints[i - 1], r.waypoints[i]);
  r.end = r.waypoints.empty() ? s_on : r.waypoints.back();
  char buf[160];
  if (partial) {
    r.status = PathStatus::kUnreachable;
    std::snprintf(buf, sizeof(buf), "the goal cannot be reached; nearest reachable point (%.2f, %.2f), %.2f m from the goal",
                  r.end.x, r.end.y, horizontal(r.end, g));
  } else if (!goal_on_mesh) {
    r.status = PathStatus::kGoalOffMesh;
    std::snprintf(buf, sizeof(buf), "the goal is not walkable (inside furniture?); nearest walkable point (%.2f, %.2f), %.2f m away",
                  r.end.x, r.end.y, horizontal(r.end, g));
  } else {
    r.status = PathStatus::kOk;
    std::snprintf(buf, sizeof(buf), "path of %.2f m", r.length);
  }
  r.message = buf;
  return r;
}

std::vector<std::vector<Vec3>> Navmesh::PolygonOutlines() const {
  std::vector<std::vector<Vec3>> loops;
  const dtNavMesh* nav = impl_->nav;
  for (int t = 0; t < nav->getMaxTiles(); ++t) {
    const dtMeshTile* tile = nav->getTile(t);
    if (!tile || !tile->header) continue;
    for (int p = 0; p < tile->header->polyCount; ++p) {
      const dtPoly& poly = tile->polys[p];
      if (poly.getType() != DT_POLYTYPE_GROUND) continue;
      std::vector<Vec3> loop;
      for (int k = 0; k < poly.vertCount; ++k) loop.push_back(FromRecast(&tile->verts[poly.verts[k] * 3]));
      loops.push_back(std::move(loop));
    }
  }
  return loops;
}

const char* PathStatusName(PathStatus status) {
  switch (status) {
    case PathStatus::kOk: return "ok";
    case PathStatus::kStartOffMesh: return "start off the walkable area";
    case PathStatus::kGoalOffMesh: return "goal not walkable";
    case PathStatus::kUnreachable: return "goal unreachable";
  }
  return "?";
}

}  // namespace engine
