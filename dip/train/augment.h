#pragma once
// Training-time augmentation that keeps motion physical: a random rotation of each clip
// about the vertical axis through its first pelvis position (the canonical origin).
// (Left/right mirroring and speed +-10% are done when the clips are cut: ClipOptions.)
#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

namespace dip {

// poses [B, S, 69] canonical -> rotated by yaw ~ U(-max_yaw, max_yaw) radians, per clip.
at::Tensor RandomYaw(const at::Tensor& poses, double max_yaw, at::Generator generator);

}  // namespace dip
