#include "dip/data/retarget.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dip/body/forward_kinematics.h"
#include "dip/math/rotations.h"
#include "dip/motion/pose_record.h"

namespace dip {
namespace {

// Our joint -> the joint of ours whose rest direction defines the bone it rotates (-1:
// none, then A_j = identity).
constexpr std::array<int, kNumJoints> kMainChild = {
    -1, kLeftKnee, kRightKnee, kSpine2, kLeftAnkle, kRightAnkle, kSpine3, kLeftFoot,
    kRightFoot, kNeck, -1, -1, kHead, kLeftShoulder, kRightShoulder, -1,
    kLeftElbow, kRightElbow, kLeftWrist, kRightWrist, -1, -1};

// Source frame (y up, facing +z) to our world (z up): (x, y, z) -> (x, -z, y).
at::Tensor YUpToZUp() {
  return torch::tensor({1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0}, torch::kDouble).view({3, 3});
}

// The smallest rotation taking unit vector a to unit vector b.
at::Tensor MinimalRotation(const at::Tensor& a, const at::Tensor& b) {
  auto axis = torch::cross(a, b, 0);
  const double s = axis.norm().item<double>();
  const double c = torch::dot(a, b).item<double>();
  if (s < 1e-9) {
    if (c > 0) return torch::eye(3, torch::kDouble);
    // opposite: rotate pi about any axis orthogonal to a
    auto helper = std::abs(a[0].item<double>()) < 0.9 ? torch::tensor({1.0, 0.0, 0.0}, torch::kDouble)
                                                       : torch::tensor({0.0, 1.0, 0.0}, torch::kDouble);
    auto ortho = torch::cross(a, helper, 0);
    return AxisAngleToMatrix(ortho / ortho.norm() * M_PI);
  }
  return AxisAngleToMatrix(axis / s * std::atan2(s, c));
}

at::Tensor ToTensor(const mocap::Vec3& v) { return torch::tensor({v[0], v[1], v[2]}, torch::kDouble); }

RetargetMap MakeMap(std::string name, std::array<std::string, kNumJoints> src) {
  return {std::move(name), std::move(src)};
}

}  // namespace

RetargetMap AcclaimRetargetMap() {
  return MakeMap("acclaim",
                 {"root", "lfemur", "rfemur", "lowerback", "ltibia", "rtibia", "upperback",
                  "lfoot", "rfoot", "thorax", "ltoes", "rtoes", "upperneck", "lclavicle",
                  "rclavicle", "head", "lhumerus", "rhumerus", "lradius", "rradius", "lwrist",
                  "rwrist"});
}

RetargetMap CgspeedRetargetMap() {
  return MakeMap("cgspeed-bvh",
                 {"Hips", "LeftHip", "RightHip", "lowerback", "LeftKnee", "RightKnee", "Chest",
                  "LeftAnkle", "RightAnkle", "Chest2", "LeftToe", "RightToe", "Neck",
                  "LeftCollar", "RightCollar", "Head", "LeftShoulder", "RightShoulder",
                  "LeftElbow", "RightElbow", "LeftWrist", "RightWrist"});
}

const RetargetMap& DetectRetargetMap(const MocapMotion& motion) {
  static const RetargetMap kMaps[] = {AcclaimRetargetMap(), CgspeedRetargetMap()};
  for (const auto& map : kMaps) {
    bool all = true;
    for (const auto& n : map.source) all = all && motion.JointIndex(n) >= 0;
    if (all) return map;
  }
  throw std::runtime_error(motion.source +
                           ": skeleton not recognised for retargeting (expected CMU/HDM05 "
                           "Acclaim bone names or cgspeed BVH joint names)");
}

at::Tensor SoleHeights(const at::Tensor& pose, const at::Tensor& rest_joints) {
  // Soles relative to the joints in the rest pose: the heel is below the ankle, the toe
  // tip below and ahead of the foot joint; both at the rest sole height.
  auto k = ForwardKinematics(pose, rest_joints);
  const double sole_y = -RestPelvisHeight();
  std::vector<at::Tensor> heights;
  for (int side = 0; side < 2; ++side) {
    const int ankle = side ? kRightAnkle : kLeftAnkle;
    const int foot = side ? kRightFoot : kLeftFoot;
    for (int j : {ankle, foot}) {
      auto below = torch::tensor({0.0, sole_y - rest_joints[j][1].item<double>(), 0.0},
                                 pose.options());  // body frame, rest pose
      auto p = k.joints.select(-2, j) +
               torch::matmul(k.rotations.select(-3, j), below.unsqueeze(-1)).squeeze(-1);
      heights.push_back(p.select(-1, 2));
    }
  }
  return std::get<0>(torch::stack(heights, -1).min(-1));
}

RetargetedMotion Retarget(const MocapMotion& motion, const at::Tensor& rest_joints_in) {
  CheckMocapMotion(motion);
  const RetargetMap& map = DetectRetargetMap(motion);
  const int frames = motion.NumFrames();
  if (frames < 2) throw std::runtime_error(motion.source + ": fewer than 2 frames to retarget");
  auto rest = rest_joints_in.to(torch::kDouble);
  auto w = YUpToZUp();

  std::array<int, kNumJoints> src{};
  std::vector<at::Tensor> align(kNumJoints);
  for (int j = 0; j < kNumJoints; ++j) {
    src[j] = motion.JointIndex(map.source[j]);
    align[j] = torch::eye(3, torch::kDouble);
    const int child = kMainChild[j];
    const auto& bone = motion.joints[src[j]].bone_dir;
    if (child < 0 || mocap::Norm(bone) < 1e-9) continue;
    auto ours = rest[child] - rest[j];
    align[j] = MinimalRotation(ours / ours.norm(), ToTensor(bone) / mocap::Norm(bone));
  }

  // Global rotations of the source, [F, 22, 3, 3].
  auto g_src = torch::empty({frames, kNumJoints, 3, 3}, torch::kDouble);
  auto root_pos = torch::empty({frames, 3}, torch::kDouble);
  auto acc = g_src.accessor<double, 4>();
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < kNumJoints; ++j) {
      const auto& r = motion.global_rot[f][src[j]];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) acc[f][j][a][b] = r[3 * a + b];
    }
    for (int a = 0; a < 3; ++a) root_pos[f][a] = motion.global_pos[f][src[kPelvis]][a];
  }
  auto g_ours = torch::matmul(torch::matmul(w, g_src), torch::stack(align, 0));
  auto local = GlobalToLocalRotations(g_ours);

  // Leg length of the source: hip -> knee -> ankle bones of the left leg.
  const double src_leg = motion.joints[src[kLeftHip]].bone_length + motion.joints[src[kLeftKnee]].bone_length;
  const double our_leg = (rest[kLeftKnee] - rest[kLeftHip]).norm().item<double>() +
                         (rest[kLeftAnkle] - rest[kLeftKnee]).norm().item<double>();
  RetargetedMotion out;
  out.fps = motion.fps;
  out.leg_scale = src_leg > 1e-6 ? our_leg / src_leg : 1.0;
  auto trans = torch::matmul(root_pos, w.transpose(0, 1)) * out.leg_scale;
  out.pose = LocalRotationsToPose(local, trans);

  // Floor: the median lowest-sole height over frames where that sole is nearly still.
  auto sole = SoleHeights(out.pose, rest);
  auto speed = torch::zeros_like(sole);
  speed.narrow(0, 1, frames - 1).copy_((sole.narrow(0, 1, frames - 1) - sole.narrow(0, 0, frames - 1)).abs() * motion.fps);
  auto low = sole < (sole.min() + 0.10);
  auto still = low & (speed < 0.25);
  auto contact = still.any().item<bool>() ? sole.masked_select(still) : sole;
  out.floor_shift = contact.median().item<double>();
  out.pose.select(1, kTransOffset + 2) -= out.floor_shift;
  if (!torch::isfinite(out.pose).all().item<bool>())
    throw std::runtime_error(motion.source + ": retargeting produced non-finite values");
  return out;
}

}  // namespace dip
