#pragma once
// The network's feature per frame (section 3.3 notes): translation (3) followed by the 6D
// rotation (first two matrix columns) of the 22 joints, global orientation first:
// 3 + 22 * 6 = 135 values. Conversions both ways are differentiable.
#include <ATen/core/Tensor.h>

namespace dip {

constexpr int kFeatureDim = 3 + 22 * 6;

// pose [..., 69] -> features [..., 135]
at::Tensor PoseToFeatures(const at::Tensor& pose);
// features [..., 135] -> pose [..., 69] (6D -> matrix by Gram-Schmidt -> axis-angle)
at::Tensor FeaturesToPose(const at::Tensor& features);
// features [..., 135] -> rotation matrices [..., 22, 3, 3] and translation [..., 3]
void FeaturesToRotations(const at::Tensor& features, at::Tensor* rotations, at::Tensor* trans);

// Per-channel normalisation of the features by the dataset's mean and std.
struct FeatureNorm {
  at::Tensor mean;  // [135]
  at::Tensor std;   // [135], clamped away from zero
  at::Tensor Normalize(const at::Tensor& f) const;
  at::Tensor Denormalize(const at::Tensor& z) const;
  // Computes mean and std over all frames of features [N, S, 135].
  static FeatureNorm Fit(const at::Tensor& features, double min_std = 1e-2);
};

}  // namespace dip
