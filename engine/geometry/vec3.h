#pragma once
// A small 3-vector of floats and an axis-aligned box: the plain types engine's headers
// pass around (world frame: z up, metres).
#include <algorithm>
#include <cmath>
#include <limits>

namespace engine {

struct Vec3 {
  float x = 0, y = 0, z = 0;

  constexpr Vec3() = default;
  constexpr Vec3(float x_in, float y_in, float z_in) : x(x_in), y(y_in), z(z_in) {}

  float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }

  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator-() const { return {-x, -y, -z}; }
  Vec3 operator*(float s) const { return {x * s, y * s, z * s}; }
  Vec3 operator/(float s) const { return {x / s, y / s, z / s}; }
  Vec3& operator+=(const Vec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  Vec3& operator-=(const Vec3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
  Vec3& operator*=(float s) { x *= s; y *= s; z *= s; return *this; }
  bool operator==(const Vec3& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator!=(const Vec3& o) const { return !(*this == o); }
};

inline Vec3 operator*(float s, const Vec3& v) { return v * s; }
inline float Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float Length(const Vec3& v) { return std::sqrt(Dot(v, v)); }
inline float Length2(const Vec3& v) { return Dot(v, v); }
inline Vec3 Normalize(const Vec3& v) {
  const float l = Length(v);
  return l > 0 ? v / l : Vec3{0, 0, 0};
}
inline Vec3 Min(const Vec3& a, const Vec3& b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
inline Vec3 Max(const Vec3& a, const Vec3& b) {
  return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
inline bool IsFinite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Axis-aligned bounding box; empty until a point is added.
struct Aabb {
  Vec3 lo{std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
          std::numeric_limits<float>::max()};
  Vec3 hi{-std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
          -std::numeric_limits<float>::max()};

  bool Empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  void Add(const Vec3& p) { lo = Min(lo, p); hi = Max(hi, p); }
  void Add(const Aabb& b) {
    if (!b.Empty()) { lo = Min(lo, b.lo); hi = Max(hi, b.hi); }
  }
  Vec3 Size() const { return Empty() ? Vec3{} : hi - lo; }
  Vec3 Center() const { return (lo + hi) * 0.5f; }
  bool Contains(const Vec3& p, float margin = 0) const {
    return p.x >= lo.x - margin && p.x <= hi.x + margin && p.y >= lo.y - margin &&
           p.y <= hi.y + margin && p.z >= lo.z - margin && p.z <= hi.z + margin;
  }
};

}  // namespace engine
