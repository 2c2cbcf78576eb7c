#pragma once
// Rotation conversions on batched tensors, all differentiable (also near 0 and pi):
// axis-angle [...,3], matrix [...,3,3], quaternion [...,4] as (w, x, y, z), 6D [...,6]
// (the first two matrix columns, Zhou et al. 2019).
#include <ATen/core/Tensor.h>

namespace dip {

at::Tensor AxisAngleToMatrix(const at::Tensor& aa);
at::Tensor MatrixToAxisAngle(const at::Tensor& m);
at::Tensor MatrixToQuaternion(const at::Tensor& m);  // w >= 0
at::Tensor QuaternionToMatrix(const at::Tensor& q);  // q need not be unit
at::Tensor AxisAngleToQuaternion(const at::Tensor& aa);
at::Tensor QuaternionToAxisAngle(const at::Tensor& q);
at::Tensor MatrixTo6d(const at::Tensor& m);
at::Tensor SixdToMatrix(const at::Tensor& d6);  // Gram-Schmidt

// log map of a rotation matrix: the axis-angle vector (same as MatrixToAxisAngle).
inline at::Tensor RotationLog(const at::Tensor& m) { return MatrixToAxisAngle(m); }

// Eq. 16: (R1 R0^-1)^gamma R0, the geodesic from R0 (gamma = 0) to R1 (gamma = 1).
// gamma broadcasts against the batch dimensions of R0/R1 (shape [...] or scalar).
at::Tensor RotationPowerBlend(const at::Tensor& r0, const at::Tensor& r1, const at::Tensor& gamma);

// Rotation about the world z axis by `yaw` radians ([...] -> [..., 3, 3]).
at::Tensor YawMatrix(const at::Tensor& yaw);

}  // namespace dip
