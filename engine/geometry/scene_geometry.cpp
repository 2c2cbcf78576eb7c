#include "engine/geometry/scene_geometry.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

#include "engine/geometry/triangle_math.h"

namespace engine {
namespace {

constexpr int kMaxCrossings = 128;  // per ray, against runaway loops on odd meshes

struct ObjectData {
  std::vector<Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;
  Aabb bounds;
  InsideRule rule = InsideRule::kParity;
  RTCScene scene = nullptr;  // this object alone
};

// Fixed, well-spread ray directions for the inside votes: a golden-angle spiral that
// avoids the axes (axis-aligned rays graze the faces and edges of axis-aligned boxes) and
// steep downward rays (furniture is often open at the bottom, where it meets the floor).
std::vector<Vec3> VoteDirections(int n) {
  std::vector<Vec3> dirs;
  const float golden = 2.39996323f;
  for (int i = 0; i < n; ++i) {
    const float z = 0.93f - 1.38f * (i + 0.5f) / n;  // from 0.93 down to -0.45
    const float r = std::sqrt(std::max(0.0f, 1 - z * z));
    const float phi = 0.37f + golden * i;
    dirs.push_back(Normalize({r * std::cos(phi), r * std::sin(phi), z}));
  }
  return dirs;
}

RTCRayHit MakeRay(const Vec3& o, const Vec3& d, float tnear, float tfar) {
  RTCRayHit rh;
  rh.ray.org_x = o.x; rh.ray.org_y = o.y; rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x; rh.ray.dir_y = d.y; rh.ray.dir_z = d.z;
  rh.ray.tnear = tnear;
  rh.ray.tfar = tfar;
  rh.ray.time = 0;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

struct PointQueryState {
  const std::vector<ObjectData>* objects;
  Vec3 p;
  ClosestPoint best;
};

bool PointQueryCallback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<PointQueryState*>(args->userPtr);
  const ObjectData& obj = (*state->objects)[args->geomID];
  const auto& t = obj.triangles[args->primID];
  const Vec3 q = ClosestPointOnTriangle(state->p, obj.vertices[t[0]], obj.vertices[t[1]],
                                        obj.vertices[t[2]]);
  const float d = Length(q - state->p);
  if (d < args->query->radius) {
    args->query->radius = d;
    state->best.found = true;
    state->best.object = static_cast<int>(args->geomID);
    state->best.triangle = args->primID;
    state->best.point = q;
    state->best.distance = d;
    return true;
  }
  return false;
}

void ErrorCallback(void*, RTCError, const char* message) {
  (void)message;  // reported by the rtcGetDeviceError checks below
}

}  // namespace

struct SceneGeometry::Impl {
  RTCDevice device = nullptr;
  RTCScene all = nullptr;
  std::vector<ObjectData> objects;
  std::vector<Vec3> directions;
  GeometryOptions options;
  Aabb bounds;
  float floor = 0;
  uint64_t hash = 0;
  double build_ms = 0;
  float eps = 1e-5f;  // ray restart offset, scaled to the scene

  ~Impl() {
    for (auto& o : objects)
      if (o.scene) rtcReleaseScene(o.scene);
    if (all) rtcReleaseScene(all);
    if (device) rtcReleaseDevice(device);
  }

  void Check(const char* what) const {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE)
      throw std::runtime_error(std::string("Embree failed while ") + what + " (error " +
                               std::to_string(static_cast<int>(e)) + ")");
  }

  RTCGeometry MakeGeometry(const ObjectData& o) const {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree may read 16 bytes at the last vertex: allocate one float of padding.
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), o.vertices.size() + 1));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), o.triangles.size()));
    if (!vb || !ib) {
      rtcReleaseGeometry(g);
      throw std::runtime_error("Embree could not allocate the geometry buffers");
    }
    std::memcpy(vb, o.vertices.data(), o.vertices.size() * sizeof(Vec3));
    vb[3 * o.vertices.size()] = vb[3 * o.vertices.size() + 1] = vb[3 * o.vertices.size() + 2] = 0;
    std::memcpy(ib, o.triangles.data(), o.triangles.size() * sizeof(o.triangles[0]));
    rtcCommitGeometry(g);
    return g;
  }

  RayHit Trace(RTCScene scene, const Ray& ray, int fixed_object) const {
    RayHit out;
    const float len = Length(ray.direction);
    if (!(len > 0) || !IsFinite(ray.origin)) return out;
    const Vec3 d = ray.direction / len;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh = MakeRay(ray.origin, d, 0, ray.max_distance);
    rtcIntersect1(scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
    out.hit = true;
    out.object = fixed_object >= 0 ? fixed_object : static_cast<int>(rh.hit.geomID);
    out.triangle = rh.hit.primID;
    out.distance = rh.ray.tfar;
    out.point = ray.origin + d * rh.ray.tfar;
    const ObjectData& o = objects[out.object];
    const auto& t = o.triangles[out.triangle];
    out.normal = TriangleNormal(o.vertices[t[0]], o.vertices[t[1]], o.vertices[t[2]]);
    return out;
  }

  // Crossings of object o along one ray, merging hits closer than eps (shared edges).
  int Crossings(const ObjectData& o, const Vec3& p, const Vec3& d) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    int count = 0;
    float tnear = 0;
    for (; count < kMaxCrossings; ++count) {
      RTCRayHit rh = MakeRay(p, d, tnear, std::numeric_limits<float>::infinity());
      rtcIntersect1(o.scene, &ctx, &rh);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
      tnear = rh.ray.tfar + eps;
    }
    return count;
  }

  bool BackFaceFirst(const ObjectData& o, const Vec3& p, const Vec3& d) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh = MakeRay(p, d, 0, std::numeric_limits<float>::infinity());
    rtcIntersect1(o.scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    const auto& t = o.triangles[rh.hit.primID];
    const Vec3 n = Cross(o.vertices[t[1]] - o.vertices[t[0]], o.vertices[t[2]] - o.vertices[t[0]]);
    return Dot(n, d) > 0;
  }

  bool InsideObject(const ObjectData& o, const Vec3& p) const {
    if (o.rule == InsideRule::kNone || !o.bounds.Contains(p, 1e-4f)) return false;
    const int n = static_cast<int>(directions.size());
    int inside = 0, outside = 0;
    for (const Vec3& d : directions) {
      const bool vote = o.rule == InsideRule::kParity ? (Crossings(o, p, d) % 2 == 1)
                                                      : BackFaceFirst(o, p, d);
      (vote ? inside : outside) += 1;
      if (2 * inside > n) return true;  // the majority is decided
      if (2 * outside >= n) return false;
    }
    return 2 * inside > n;
  }

  bool Inside(const Vec3& p) const {
    if (options.floor_slab && p.z < floor) return true;
    for (const auto& o : objects)
      if (InsideObject(o, p)) return true;
    return false;
  }

  ClosestPoint Closest(const Vec3& p, float max_distance) const {
    PointQueryState state{&objects, p, {}};
    RTCPointQuery q;
    q.x = p.x; q.y = p.y; q.z = p.z;
    q.time = 0;
    q.radius = max_distance;
    RTCPointQueryContext ctx;
    rtcInitPointQueryContext(&ctx);
    rtcPointQuery(all, &q, &ctx, PointQueryCallback, &state);
    return state.best;
  }

  float SignWithDistance(const Vec3& p, float d) const {
    float sd = Inside(p) ? -d : d;
    if (options.floor_slab) sd = std::min(sd, p.z - floor);
    return sd;
  }
};

SceneGeometry::SceneGeometry(const Scene& scene, const GeometryOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  m.options = options;
  m.options.inside_directions = std::max(1, options.inside_directions | 1);  // odd
  m.directions = VoteDirections(m.options.inside_directions);
  m.bounds = scene.bounds;
  m.floor = scene.floor_height;
  m.hash = scene.ContentHash();
  const Vec3 size = scene.bounds.Size();
  m.eps = 1e-6f * std::max({1.0f, size.x, size.y, size.z}) + 1e-6f;

  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw std::runtime_error("Embree could not create a device");
  rtcSetDeviceErrorFunction(m.device, ErrorCallback, nullptr);
  m.all = rtcNewScene(m.device);
  rtcSetSceneFlags(m.all, RTC_SCENE_FLAG_ROBUST);
  m.objects.resize(scene.objects.size());
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& so = scene.objects[i];
    ObjectData& o = m.objects[i];
    o.vertices = so.mesh.vertices;
    o.triangles = so.mesh.triangles;
    o.rule = so.inside_rule;
    for (const auto& t : o.triangles)
      for (uint32_t idx : t) o.bounds.Add(o.vertices[idx]);
    RTCGeometry g = m.MakeGeometry(o);
    rtcAttachGeometryByID(m.all, g, static_cast<unsigned>(i));
    rtcReleaseGeometry(g);
    o.scene = rtcNewScene(m.device);
    rtcSetSceneFlags(o.scene, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry g2 = m.MakeGeometry(o);
    rtcAttachGeometry(o.scene, g2);
    rtcReleaseGeometry(g2);
    rtcCommitScene(o.scene);
  }
  rtcCommitScene(m.all);
  m.Check("building the BVH");
  m.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

SceneGeometry::~SceneGeometry() = default;

RayHit SceneGeometry::Intersect(const Ray& ray) const { return impl_->Trace(impl_->all, ray, -1); }

RayHit SceneGeometry::IntersectObject(int object, const Ray& ray) const {
  if (object < 0 || object >= static_cast<int>(impl_->objects.size())) return {};
  return impl_->Trace(impl_->objects[object].scene, ray, object);
}

ClosestPoint SceneGeometry::Closest(const Vec3& p, float max_distance) const {
  if (!IsFinite(p)) return {};
  return impl_->Closest(p, max_distance);
}

bool SceneGeometry::Inside(const Vec3& p) const { return IsFinite(p) && impl_->Inside(p); }

bool SceneGeometry::InsideObject(int object, const Vec3& p) const {
  if (object < 0 || object >= static_cast<int>(impl_->objects.size()) || !IsFinite(p)) return false;
  return impl_->InsideObject(impl_->objects[object], p);
}

float SceneGeometry::SignWithDistance(const Vec3& p, float unsigned_distance) const {
  return impl_->SignWithDistance(p, unsigned_distance);
}

float SceneGeometry::SignedDistance(const Vec3& p) const {
  if (!IsFinite(p)) return std::numeric_limits<float>::quiet_NaN();
  const ClosestPoint c = impl_->Closest(p, std::numeric_limits<float>::infinity());
  return impl_->SignWithDistance(p, c.distance);
}

void SceneGeometry::SignedDistances(const float* points, size_t n, float* out, int threads) const {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<size_t>(threads, std::max<size_t>(1, n / 256)));
  auto work = [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i)
      out[i] = SignedDistance({points[3 * i], points[3 * i + 1], points[3 * i + 2]});
  };
  if (threads <= 1) {
    work(0, n);
    return;
  }
  std::vector<std::thread> pool;
  const size_t chunk = (n + threads - 1) / threads;
  for (int t = 0; t < threads; ++t) {
    const size_t b = std::min(n, t * chunk), e = std::min(n, b + chunk);
    pool.emplace_back(work, b, e);
  }
  for (auto& th : pool) th.join();
}

size_t SceneGeometry::ObjectCount() const { return impl_->objects.size(); }
const Aabb& SceneGeometry::Bounds() const { return impl_->bounds; }
float SceneGeometry::FloorHeight() const { return impl_->floor; }
uint64_t SceneGeometry::ContentHash() const { return impl_->hash; }
const GeometryOptions& SceneGeometry::Options() const { return impl_->options; }
double SceneGeometry::BuildMilliseconds() const { return impl_->build_ms; }

Aabb SceneGeometry::ObjectBounds(int object) const {
  if (object < 0 || object >= static_cast<int>(impl_->objects.size())) return {};
  return impl_->objects[object].bounds;
}

}  // namespace engine
