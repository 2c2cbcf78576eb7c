#include "dip/mocap/mocap_math.h"

#include <algorithm>
#include <cmath>

namespace dip::mocap {

Mat3 Identity3() { return {1, 0, 0, 0, 1, 0, 0, 0, 1}; }

Mat3 Mul(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      const double ark = a[3 * r + k];
      c[3 * r + 0] += ark * b[3 * k + 0];
      c[3 * r + 1] += ark * b[3 * k + 1];
      c[3 * r + 2] += ark * b[3 * k + 2];
    }
  }
  return c;
}

Vec3 Mul(const Mat3& a, const Vec3& v) {
  return {a[0] * v[0] + a[1] * v[1] + a[2] * v[2], a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
          a[6] * v[0] + a[7] * v[1] + a[8] * v[2]};
}

Mat3 Transpose(const Mat3& a) { return {a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]}; }

Vec3 Add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 Scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double Norm(const Vec3& a) { return std::sqrt(Dot(a, a)); }

Mat3 AxisRotation(int axis, double radians) {
  const double c = std::cos(radians);
  const double s = std::sin(radians);
  switch (axis) {
    case 0: return {1, 0, 0, 0, c, -s, 0, s, c};
    case 1: return {c, 0, s, 0, 1, 0, -s, 0, c};
    default: return {c, -s, 0, s, c, 0, 0, 0, 1};
  }
}

Mat3 EulerListedOrder(const int* axes, const double* radians, int count) {
  Mat3 r = Identity3();
  for (int i = 0; i < count; ++i) r = Mul(r, AxisRotation(axes[i], radians[i]));
  return r;
}

Mat3 EulerFirstAppliedFirst(const int* axes, const double* radians, int count) {
  Mat3 r = Identity3();
  for (int i = 0; i < count; ++i) r = Mul(AxisRotation(axes[i], radians[i]), r);
  return r;
}

Vec3 MatrixToEulerZxy(const Mat3& r) {
  // Rz Rx Ry = [[cz cy - sz sx sy, -sz cx, cz sy + sz sx cy],
  //             [sz cy + cz sx sy,  cz cx, sz sy - cz sx cy],
  //             [-cx sy,            sx,    cx cy]]
  const double cx = std::hypot(r[1], r[4]);  // |cos x| from column 1, better than sqrt(1 - sx^2)
  const double x = std::atan2(r[7], cx);
  if (cx > 1e-12) return {std::atan2(-r[1], r[4]), x, std::atan2(-r[6], r[8])};
  // Gimbal lock: cx = 0, choose y = 0; then R = Rz Rx and column 0 is (cz, sz, 0).
  return {std::atan2(r[3], r[0]), x, 0.0};
}

double OrthonormalityError(const Mat3& r) {
  const Mat3 p = Mul(Transpose(r), r);
  const Mat3 id = Identity3();
  double err = 0.0;
  for (int i = 0; i < 9; ++i) err = std::max(err, std::abs(p[i] - id[i]));
  return err;
}

double Determinant(const Mat3& r) {
  return r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
         r[2] * (r[3] * r[7] - r[4] * r[6]);
}

}  // namespace dip::mocap
