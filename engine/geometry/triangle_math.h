#pragma once
// Closest point on a triangle and a few helpers shared by the geometry code.
#include "engine/geometry/vec3.h"

namespace engine {

// The point of triangle (a, b, c) closest to p: region tests on the barycentric
// coordinates (vertex, edge or face region).
Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Unit normal of triangle (a, b, c) by the right-hand rule (counter-clockwise = front).
inline Vec3 TriangleNormal(const Vec3& a, const Vec3& b, const Vec3& c) {
  return Normalize(Cross(b - a, c - a));
}

}  // namespace engine
