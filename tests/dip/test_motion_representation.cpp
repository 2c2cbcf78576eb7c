#include "tests/torch_doctest.h"

#include <cmath>

#include "dip/body/forward_kinematics.h"
#include "dip/body/skeleton.h"
#include "dip/math/rotations.h"
#include "dip/motion/canonical.h"
#include "dip/motion/features.h"
#include "dip/motion/mirror.h"
#include "dip/motion/pose_record.h"
#include "dip/motion/resample.h"

using namespace dip;

namespace {

at::Tensor Rest() { return SkeletonRestJoints(torch::kDouble); }

// A standing body facing +y at the origin, with a random pose on top.
at::Tensor RandomMotion(int frames, int seed) {
  torch::manual_seed(seed);
  auto pose = 0.3 * torch::randn({frames, kPoseDim}, torch::kDouble);
  auto upright = torch::tensor({-1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0}, torch::kDouble).view({3, 3});
  auto rz = YawMatrix(torch::tensor(0.7, torch::kDouble));
  auto orient = torch::matmul(rz, torch::matmul(upright, AxisAngleToMatrix(pose.narrow(1, 0, 3) * 0.2)));
  pose.narrow(1, 0, 3).copy_(MatrixToAxisAngle(orient));
  pose.narrow(1, kTransOffset, 3).copy_(torch::tensor({1.5, -2.0, 0.95}, torch::kDouble) +
                                        0.01 * torch::randn({frames, 3}, torch::kDouble).cumsum(0));
  return pose;
}

double MaxAbs(const at::Tensor& t) { return t.abs().max().item<double>(); }

}  // namespace

TEST_CASE("features: pose <-> 135-d features round trip") {
  auto pose = RandomMotion(20, 1);
  auto f = PoseToFeatures(pose);
  CHECK(f.size(-1) == kFeatureDim);
  auto back = FeaturesToPose(f);
  CHECK(MaxAbs(PoseToLocalRotations(back) - PoseToLocalRotations(pose)) < 1e-9);
  CHECK(MaxAbs(back.narrow(-1, kTransOffset, 3) - pose.narrow(-1, kTransOffset, 3)) < 1e-12);
  auto norm = FeatureNorm::Fit(f.unsqueeze(0));
  CHECK(MaxAbs(norm.Denormalize(norm.Normalize(f.to(torch::kFloat))) - f.to(torch::kFloat)) < 1e-5);
}

TEST_CASE("canonical: first frame above the origin facing +y, height kept, exact inverse") {
  auto pose = RandomMotion(30, 2);
  auto rest = Rest();
  auto c = Canonicalize(pose, rest);
  auto k = ForwardKinematics(c.pose, rest);
  CHECK(MaxAbs(k.joints[0][kPelvis].narrow(0, 0, 2)) < 1e-10);
  CHECK(k.joints[0][kPelvis][2].item<double>() == doctest::Approx(pose[0][kTransOffset + 2].item<double>()));
  auto right = k.joints[0][kRightHip] - k.joints[0][kLeftHip];
  CHECK(std::abs(right[1].item<double>()) < 1e-10);  // hips along x
  CHECK(right[0].item<double>() > 0);                 // left hip at -x: facing +y
  CHECK(MaxAbs(PlacePose(c.pose, c.placement) - pose) < 1e-9);
  // placing moves joints by exactly Rz * p + t
  Placement pl;
  pl.yaw = 1.1;
  pl.translation[0] = 0.5;
  pl.translation[2] = -0.2;
  auto moved = ForwardKinematics(PlacePose(c.pose, pl), rest).joints;
  auto rz = YawMatrix(torch::tensor(1.1, torch::kDouble));
  auto expected = torch::matmul(k.joints, rz.transpose(0, 1)) + torch::tensor({0.5, 0.0, -0.2}, torch::kDouble);
  CHECK(MaxAbs(moved - expected) < 1e-9);
}

TEST_CASE("mirror: reflects joints in x and swaps sides; twice is identity") {
  auto pose = RandomMotion(10, 3);
  auto rest = Rest();
  auto m = MirrorPose(pose);
  CHECK(MaxAbs(MirrorPose(m) - pose) < 1e-12);
  auto j = ForwardKinematics(pose, rest).joints;
  auto jm = ForwardKinematics(m, rest).joints;
  for (int k = 0; k < kNumJoints; ++k) {
    auto a = j.select(1, k), b = jm.select(1, JointMirror(k));
    CHECK(MaxAbs(a.select(1, 0) + b.select(1, 0)) < 1e-9);
    CHECK(MaxAbs(a.narrow(1, 1, 2) - b.narrow(1, 1, 2)) < 1e-9);
  }
}

TEST_CASE("resample: 120 -> 40 fps keeps every third frame; speed changes the length") {
  auto pose = RandomMotion(31, 4);
  auto r = ResamplePose(pose, 120.0, 40.0);
  CHECK(r.size(0) == 11);
  CHECK(MaxAbs(PoseToLocalRotations(r) - PoseToLocalRotations(pose.index({torch::indexing::Slice(0, 31, 3)}))) < 1e-9);
  auto fast = ResamplePose(pose, 120.0, 40.0, 1.1);
  CHECK(fast.size(0) == 10);
  auto half = ResamplePose(pose.narrow(0, 0, 2), 1.0, 2.0);  // midpoint of two frames
  CHECK(half.size(0) == 3);
  auto mid_t = 0.5 * (pose[0] + pose[1]).narrow(0, kTransOffset, 3);
  CHECK(MaxAbs(half[1].narrow(0, kTransOffset, 3) - mid_t) < 1e-12);
}
