#pragma once
// Left/right mirror image of a motion (data augmentation): the world and body frames are
// reflected in x, left and right joints swap. Exact for our symmetric skeleton.
#include <ATen/core/Tensor.h>

namespace dip {

// pose [..., 69] -> mirrored pose [..., 69]. A clip facing +y keeps facing +y.
at::Tensor MirrorPose(const at::Tensor& pose);

}  // namespace dip
