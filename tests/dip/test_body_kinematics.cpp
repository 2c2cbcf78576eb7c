#include "tests/torch_doctest.h"

#include "dip/body/forward_kinematics.h"
#include "dip/body/skeleton.h"
#include "dip/motion/pose_record.h"

using namespace dip;

namespace {

at::Tensor RestJointsTensor() { return SkeletonRestJoints(torch::kDouble); }

}  // namespace

TEST_CASE("skeleton: SMPL names, parents and a symmetric rest pose") {
  CHECK(JointName(0) == "pelvis");
  CHECK(JointName(kLeftWrist) == "left_wrist");
  CHECK(JointByName("right_collar") == kRightCollar);
  CHECK(JointParent(kHead) == kNeck);
  for (int j = 0; j < kNumJoints; ++j) {
    const int m = JointMirror(j);
    CHECK(JointMirror(m) == j);
    auto a = RestPosition(j), b = RestPosition(m);
    CHECK(a[0] == doctest::Approx(-b[0]).epsilon(1e-6));
    CHECK(a[1] == doctest::Approx(b[1]).epsilon(1e-6));
  }
  // left is +x in the body frame; arms out to the side (T-pose), head above the pelvis
  CHECK(RestPosition(kLeftWrist)[0] > 0.6f);
  CHECK(RestPosition(kHead)[1] > 0.5f);
  CHECK(RestPelvisHeight() == doctest::Approx(0.95).epsilon(0.08));
}

TEST_CASE("forward kinematics: the rest pose reproduces the rest joints") {
  auto rest = RestJointsTensor();
  auto pose = torch::zeros({2, kPoseDim}, torch::kDouble);
  pose[1][kTransOffset + 2] = 1.0;
  auto k = ForwardKinematics(pose, rest);
  CHECK((k.joints[0] - rest).abs().max().item<double>() < 1e-12);
  CHECK((k.joints[1] - rest - torch::tensor({0.0, 0.0, 1.0}, torch::kDouble)).abs().max().item<double>() < 1e-12);
}

TEST_CASE("forward kinematics: bone lengths are preserved under any pose") {
  torch::manual_seed(7);
  auto rest = RestJointsTensor();
  auto pose = torch::randn({16, kPoseDim}, torch::kDouble);
  auto k = ForwardKinematics(pose, rest);
  for (int j = 1; j < kNumJoints; ++j) {
    const int p = JointParent(j);
    auto len = (k.joints.select(1, j) - k.joints.select(1, p)).norm(2, -1);
    auto rest_len = (rest[j] - rest[p]).norm().item<double>();
    CHECK((len - rest_len).abs().max().item<double>() < 1e-10);
  }
}

TEST_CASE("forward kinematics: gradients match finite differences") {
  torch::manual_seed(11);
  auto rest = RestJointsTensor();
  auto pose = (0.5 * torch::randn({3, kPoseDim}, torch::kDouble)).requires_grad_(true);
  auto w = torch::randn({3, kNumJoints, 3}, torch::kDouble);
  (ForwardKinematics(pose, rest).joints * w).sum().backward();
  auto g = pose.grad().clone();
  const double h = 1e-6;
  int checked = 0;
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < kPoseDim; d += 5) {
      auto p = pose.detach().clone(), m = pose.detach().clone();
      p[i][d] += h;
      m[i][d] -= h;
      const double fd = ((ForwardKinematics(p, rest).joints * w).sum().item<double>() -
                         (ForwardKinematics(m, rest).joints * w).sum().item<double>()) / (2 * h);
      CHECK(std::abs(fd - g[i][d].item<double>()) < 1e-5);
      ++checked;
    }
  CHECK(checked > 40);
}

TEST_CASE("forward kinematics: local <-> global rotations and pose records round trip") {
  torch::manual_seed(3);
  auto pose = 0.7 * torch::randn({5, kPoseDim}, torch::kDouble);
  auto k = ForwardKinematics(pose, RestJointsTensor());
  auto local = GlobalToLocalRotations(k.rotations);
  CHECK((local - PoseToLocalRotations(pose)).abs().max().item<double>() < 1e-10);
  auto back = LocalRotationsToPose(local, pose.narrow(-1, kTransOffset, 3));
  CHECK((PoseToLocalRotations(back) - local).abs().max().item<double>() < 1e-10);
}
