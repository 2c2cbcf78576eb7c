#pragma once
// Small double-precision 3D math for the motion-capture readers (no LibTorch):
// vectors, row-major 3x3 rotation matrices and the Euler conventions of ASF and BVH.
#include <array>

namespace dip::mocap {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major: m[3 * row + col]

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

Mat3 Identity3();
Mat3 Mul(const Mat3& a, const Mat3& b);
Vec3 Mul(const Mat3& a, const Vec3& v);
Mat3 Transpose(const Mat3& a);  // the inverse of a rotation
Vec3 Add(const Vec3& a, const Vec3& b);
Vec3 Sub(const Vec3& a, const Vec3& b);
Vec3 Scale(const Vec3& a, double s);
double Dot(const Vec3& a, const Vec3& b);
double Norm(const Vec3& a);

// Right-handed rotation by `radians` about axis 0 (x), 1 (y) or 2 (z).
Mat3 AxisRotation(int axis, double radians);

// BVH convention: the channels multiply in the listed order, R = R(a0) R(a1) ... R(a[n-1])
// (so `Zrotation Xrotation Yrotation` is Rz Rx Ry).
Mat3 EulerListedOrder(const int* axes, const double* radians, int count);

// Acclaim convention: the first listed angle is applied first (extrinsic),
// R = R(a[n-1]) ... R(a1) R(a0) (so ASF `axis XYZ` and `dof rx ry rz` give Rz Ry Rx).
Mat3 EulerFirstAppliedFirst(const int* axes, const double* radians, int count);

// Angles (z, x, y) in radians with R = Rz(z) Rx(x) Ry(y), x in [-pi/2, pi/2]; at the
// gimbal lock (|x| = pi/2) y is set to 0.
Vec3 MatrixToEulerZxy(const Mat3& r);

// max |R^T R - I| over the entries: 0 for an exact rotation.
double OrthonormalityError(const Mat3& r);
double Determinant(const Mat3& r);

}  // namespace dip::mocap
