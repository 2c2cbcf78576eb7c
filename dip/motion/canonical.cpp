#include "dip/motion/canonical.h"

#include <torch/torch.h>

#include <cmath>

#include "dip/body/forward_kinematics.h"
#include "dip/body/skeleton.h"
#include "dip/math/rotations.h"
#include "dip/motion/pose_record.h"

namespace dip {
namespace {

at::Tensor Transform(const at::Tensor& pose, double yaw, const at::Tensor& t_before,
                     const at::Tensor& t_after) {
  // p' = Rz(yaw) (p + t_before) + t_after, applied to the global orientation and translation.
  auto opts = pose.options();
  auto rz = YawMatrix(torch::full({}, yaw, opts.dtype(at::kDouble))).to(opts);
  auto orient = AxisAngleToMatrix(pose.narrow(-1, 0, 3));
  auto new_orient = MatrixToAxisAngle(torch::matmul(rz, orient));
  auto trans = pose.narrow(-1, kTransOffset, 3) + t_before;
  auto new_trans = torch::matmul(trans, rz.transpose(0, 1)) + t_after;
  return torch::cat({new_orient, pose.narrow(-1, 3, kTransOffset - 3), new_trans}, -1);
}

}  // namespace

Placement BodyPlacement(const at::Tensor& pose, int64_t frame, const at::Tensor& rest_joints,
                        double floor_height) {
  auto p = pose.select(0, frame).to(at::kDouble);
  auto k = ForwardKinematics(p, rest_joints.to(at::kDouble));
  auto right = (k.joints[kRightHip] - k.joints[kLeftHip]);
  const double rx = right[0].item<double>(), ry = right[1].item<double>();
  // forward = z x right = (-ry, rx); yaw is the angle from +y to forward.
  const double fx = -ry, fy = rx;
  Placement pl;
  pl.yaw = std::atan2(-fx, fy);
  for (int a = 0; a < 2; ++a) pl.translation[a] = k.joints[kPelvis][a].item<double>();
  pl.translation[2] = floor_height;
  return pl;
}

at::Tensor PlacePose(const at::Tensor& pose, const Placement& pl) {
  auto opts = pose.options();
  auto t = torch::tensor({pl.translation[0], pl.translation[1], pl.translation[2]}, opts.dtype(at::kDouble)).to(opts);
  return Transform(pose, pl.yaw, torch::zeros_like(t), t);
}

at::Tensor UnplacePose(const at::Tensor& pose, const Placement& pl) {
  auto opts = pose.options();
  auto t = torch::tensor({pl.translation[0], pl.translation[1], pl.translation[2]}, opts.dtype(at::kDouble)).to(opts);
  return Transform(pose, -pl.yaw, -t, torch::zeros_like(t));
}

CanonicalClip Canonicalize(const at::Tensor& pose, const at::Tensor& rest_joints, int64_t frame) {
  CanonicalClip c;
  c.placement = BodyPlacement(pose, frame, rest_joints);
  c.pose = UnplacePose(pose, c.placement);
  return c;
}

}  // namespace dip
