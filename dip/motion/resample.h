#pragma once
// Resampling of a motion in time: rotations by geodesic interpolation (eq. 16 with the
// fraction as gamma), translation linearly.
#include <ATen/core/Tensor.h>

namespace dip {

// pose [F, 69] sampled at fps_in -> [F', 69] at fps_out. speed > 1 plays faster (a time
// scale augmentation): output frame k samples the input at time k * speed / fps_out.
at::Tensor ResamplePose(const at::Tensor& pose, double fps_in, double fps_out, double speed = 1.0);

// Same for local rotation matrices [F, J, 3, 3] and translations [F, 3].
void ResampleRotations(const at::Tensor& rot, const at::Tensor& trans, double fps_in, double fps_out,
                       double speed, at::Tensor* rot_out, at::Tensor* trans_out);

}  // namespace dip
