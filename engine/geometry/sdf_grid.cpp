#include "engine/geometry/sdf_grid.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace engine {
namespace {

constexpr char kMagic[8] = {'D', 'I', 'P', 'S', 'D', 'F', '0', '1'};

uint64_t Mix(uint64_t h, uint64_t v) {
  for (int i = 0; i < 8; ++i) {
    h ^= (v >> (8 * i)) & 0xFF;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

SdfGrid SdfGrid::Bake(const SceneGeometry& geometry, const SdfBakeOptions& options) {
  if (options.resolution < 2 || options.resolution > 1024)
    throw std::runtime_error("SDF resolution must be between 2 and 1024 (got " +
                             std::to_string(options.resolution) + ")");
  if (!(options.padding >= 0)) throw std::runtime_error("SDF padding must not be negative");
  const auto t0 = std::chrono::steady_clock::now();
  SdfGrid g;
  Aabb b = geometry.Bounds();
  b.Add(Vec3{b.lo.x, b.lo.y, geometry.FloorHeight() + std::max(0.0f, options.cover_height)});
  const Vec3 lo = b.lo - Vec3{options.padding, options.padding, options.padding};
  const Vec3 size = b.Size() + Vec3{2 * options.padding, 2 * options.padding, 2 * options.padding};
  const float longest = std::max({size.x, size.y, size.z, 1e-3f});
  g.spacing_ = longest / static_cast<float>(options.resolution - 1);
  for (int a = 0; a < 3; ++a)
    g.dims_[a] = std::max(2, static_cast<int>(std::ceil(size[a] / g.spacing_ - 1e-4f)) + 1);
  // Centre the (slightly larger) node lattice on the padded box.
  Vec3 extent{(g.dims_[0] - 1) * g.spacing_, (g.dims_[1] - 1) * g.spacing_,
              (g.dims_[2] - 1) * g.spacing_};
  g.origin_ = lo - (extent - size) * 0.5f;
  const int nx = g.dims_[0], ny = g.dims_[1], nz = g.dims_[2];
  g.values_.assign(static_cast<size_t>(nx) * ny * nz, 0.0f);

  // Rows along x: the neighbour's distance bounds the next query (d(p') <= d(p) + |p - p'|),
  // which keeps every closest-point search small and the result exact.
  std::atomic<int> next_row{0};
  const int rows = ny * nz;
  auto worker = [&] {
    for (int row = next_row++; row < rows; row = next_row++) {
      const int j = row % ny, k = row / ny;
      float prev = std::numeric_limits<float>::infinity();
      for (int i = 0; i < nx; ++i) {
        const Vec3 p = g.origin_ + Vec3{i * g.spacing_, j * g.spacing_, k * g.spacing_};
        const float radius = std::isfinite(prev) ? prev + 1.001f * g.spacing_ + 1e-6f : prev;
        ClosestPoint c = geometry.Closest(p, radius);
        if (!c.found) c = geometry.Closest(p);
        prev = c.distance;
        g.values_[i + static_cast<size_t>(nx) * (j + static_cast<size_t>(ny) * k)] =
            geometry.SignWithDistance(p, c.distance);
      }
    }
  };
  int threads = options.threads > 0 ? options.threads
                                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, rows);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  g.bake_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return g;
}

float SdfGrid::Sample(const Vec3& p, Vec3* grad) const {
  float v = 0, gr[3] = {0, 0, 0};
  const float pts[3] = {p.x, p.y, p.z};
  Sample(pts, 1, &v, grad ? gr : nullptr);
  if (grad) *grad = {gr[0], gr[1], gr[2]};
  return v;
}

void SdfGrid::Sample(const float* points, size_t n, float* sdf, float* grad) const {
  if (values_.empty()) {
    std::fill(sdf, sdf + n, std::numeric_limits<float>::infinity());
    if (grad) std::fill(grad, grad + 3 * n, 0.0f);
    return;
  }
  const int nx = dims_[0], ny = dims_[1], nz = dims_[2];
  const size_t sy = static_cast<size_t>(nx), sz = static_cast<size_t>(nx) * ny;
  const float inv = 1.0f / spacing_;
  const Vec3 hi = origin_ + Vec3{(nx - 1) * spacing_, (ny - 1) * spacing_, (nz - 1) * spacing_};
  for (size_t q = 0; q < n; ++q) {
    const Vec3 p{points[3 * q], points[3 * q + 1], points[3 * q + 2]};
    // Outside the box: clamp and add the distance to the box (a valid upper bound).
    const Vec3 c = Min(Max(p, origin_), hi);
    const Vec3 off = p - c;
    const float out = Length(off);
    float u[3] = {(c.x - origin_.x) * inv, (c.y - origin_.y) * inv, (c.z - origin_.z) * inv};
    int i0[3];
    float t[3];
    for (int a = 0; a < 3; ++a) {
      i0[a] = std::min(std::max(static_cast<int>(std::floor(u[a])), 0), dims_[a] - 2);
      t[a] = std::min(std::max(u[a] - i0[a], 0.0f), 1.0f);
    }
    const float* v = values_.data() + i0[0] + sy * i0[1] + sz * i0[2];
    const float c000 = v[0], c100 = v[1], c010 = v[sy], c110 = v[sy + 1];
    const float c001 = v[sz], c101 = v[sz + 1], c011 = v[sz + sy], c111 = v[sz + sy + 1];
    const float tx = t[0], ty = t[1], tz = t[2];
    const float c00 = c000 + (c100 - c000) * tx, c10 = c010 + (c110 - c010) * tx;
    const float c01 = c001 + (c101 - c001) * tx, c11 = c011 + (c111 - c011) * tx;
    const float c0 = c00 + (c10 - c00) * ty, c1 = c01 + (c11 - c01) * ty;
    sdf[q] = c0 + (c1 - c0) * tz + out;
    if (!grad) continue;
    // Exact derivative of the trilinear interpolant.
    const float dx0 = (c100 - c000) + ((c110 - c010) - (c100 - c000)) * ty;
    const float dx1 = (c101 - c001) + ((c111 - c011) - (c101 - c001)) * ty;
    const float dy0 = c10 - c00, dy1 = c11 - c01;
    float g[3] = {(dx0 + (dx1 - dx0) * tz) * inv, (dy0 + (dy1 - dy0) * tz) * inv, (c1 - c0) * inv};
    if (out > 0) {
      for (int a = 0; a < 3; ++a) {
        // Along a clamped axis the interpolant is constant; the distance term moves.
        if (off[a] != 0) g[a] = off[a] / out;
      }
    }
    grad[3 * q] = g[0];
    grad[3 * q + 1] = g[1];
    grad[3 * q + 2] = g[2];
  }
}

void SdfGrid::Save(const std::string& path, uint64_t key) const {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error(path + ": cannot write the SDF cache file");
  f.write(kMagic, sizeof(kMagic));
  f.write(reinterpret_cast<const char*>(&key), sizeof(key));
  f.write(reinterpret_cast<const char*>(dims_), sizeof(dims_));
  f.write(reinterpret_cast<const char*>(&origin_), sizeof(origin_));
  f.write(reinterpret_cast<const char*>(&spacing_), sizeof(spacing_));
  f.write(reinterpret_cast<const char*>(values_.data()),
          static_cast<std::streamsize>(values_.size() * sizeof(float)));
  if (!f) throw std::runtime_error(path + ": writing the SDF cache file failed");
}

bool SdfGrid::Load(const std::string& path, uint64_t key) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  char magic[8];
  uint64_t k = 0;
  int dims[3];
  Vec3 origin;
  float spacing = 0;
  f.read(magic, sizeof(magic));
  f.read(reinterpret_cast<char*>(&k), sizeof(k));
  f.read(reinterpret_cast<char*>(dims), sizeof(dims));
  f.read(reinterpret_cast<char*>(&origin), sizeof(origin));
  f.read(reinterpret_cast<char*>(&spacing), sizeof(spacing));
  if (!f || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0 || k != key) return false;
  for (int d : dims)
    if (d < 2 || d > 4096) return false;
  if (!(spacing > 0) || !IsFinite(origin)) return false;
  std::vector<float> values(static_cast<size_t>(dims[0]) * dims[1] * dims[2]);
  f.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(float)));
  if (f.gcount() != static_cast<std::streamsize>(values.size() * sizeof(float))) return false;
  if (f.peek() != std::char_traits<char>::eof()) return false;  // trailing bytes: damaged
  std::memcpy(dims_, dims, sizeof(dims));
  origin_ = origin;
  spacing_ = spacing;
  values_.swap(values);
  bake_ms_ = 0;
  return true;
}

uint64_t SdfCacheKey(const SceneGeometry& geometry, const SdfBakeOptions& options) {
  uint64_t h = 1469598103934665603ull;
  h = Mix(h, geometry.ContentHash());
  h = Mix(h, static_cast<uint64_t>(options.resolution));
  uint32_t pad;
  std::memcpy(&pad, &options.padding, sizeof(pad));
  h = Mix(h, pad);
  std::memcpy(&pad, &options.cover_height, sizeof(pad));
  h = Mix(h, pad);
  h = Mix(h, geometry.Options().floor_slab ? 1 : 0);
  h = Mix(h, static_cast<uint64_t>(geometry.Options().inside_directions));
  h = Mix(h, 1);  // bake algorithm version
  return h;
}

SdfGrid LoadOrBakeSdf(const SceneGeometry& geometry, const SdfBakeOptions& options,
                      const std::string& cache_dir, bool* from_cache) {
  namespace fs = std::filesystem;
  const uint64_t key = SdfCacheKey(geometry, options);
  if (from_cache) *from_cache = false;
  fs::path file;
  if (!cache_dir.empty()) {
    char name[32];
    std::snprintf(name, sizeof(name), "%016llx.sdf", static_cast<unsigned long long>(key));
    file = fs::path(cache_dir) / "sdf" / name;
    SdfGrid cached;
    if (cached.Load(file.string(), key)) {
      if (from_cache) *from_cache = true;
      return cached;
    }
  }
  SdfGrid grid = SdfGrid::Bake(geometry, options);
  if (!file.empty()) {
    try {
      std::error_code ec;
      fs::create_directories(file.parent_path(), ec);
      // Write to a temporary name and rename, so a reader never sees half a file.
      const fs::path tmp = file.string() + ".tmp" + std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
      grid.Save(tmp.string(), key);
      fs::rename(tmp, file, ec);
      if (ec) fs::remove(tmp, ec);
    } catch (const std::exception&) {
      // A cache that cannot be written only costs a bake next time.
    }
  }
  return grid;
}

}  // namespace engine
