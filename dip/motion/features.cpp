#include "dip/motion/features.h"

#include <torch/torch.h>

#include "dip/body/forward_kinematics.h"
#include "dip/body/skeleton.h"
#include "dip/math/rotations.h"
#include "dip/motion/pose_record.h"

namespace dip {

at::Tensor PoseToFeatures(const at::Tensor& pose) {
  auto local = PoseToLocalRotations(pose);            // [...,22,3,3]
  auto d6 = MatrixTo6d(local).flatten(-2, -1);        // [...,132]
  auto trans = pose.narrow(-1, kTransOffset, 3);
  return torch::cat({trans, d6}, -1);
}

void FeaturesToRotations(const at::Tensor& features, at::Tensor* rotations, at::Tensor* trans) {
  auto lead = features.sizes().vec();
  lead.pop_back();
  auto shape = lead;
  shape.push_back(kNumJoints);
  shape.push_back(6);
  if (trans) *trans = features.narrow(-1, 0, 3);
  if (rotations) *rotations = SixdToMatrix(features.narrow(-1, 3, kNumJoints * 6).reshape(shape));
}

at::Tensor FeaturesToPose(const at::Tensor& features) {
  at::Tensor rot, trans;
  FeaturesToRotations(features, &rot, &trans);
  return LocalRotationsToPose(rot, trans);
}

at::Tensor FeatureNorm::Normalize(const at::Tensor& f) const {
  return (f - mean.to(f.options())) / std.to(f.options());
}

at::Tensor FeatureNorm::Denormalize(const at::Tensor& z) const {
  return z * std.to(z.options()) + mean.to(z.options());
}

FeatureNorm FeatureNorm::Fit(const at::Tensor& features, double min_std) {
  auto flat = features.reshape({-1, features.size(-1)}).to(at::kDouble);
  FeatureNorm n;
  n.mean = flat.mean(0).to(at::kFloat);
  n.std = flat.std(0).clamp_min(min_std).to(at::kFloat);
  return n;
}

}  // namespace dip
