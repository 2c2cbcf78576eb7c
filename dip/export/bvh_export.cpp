#include "dip/export/bvh_export.h"

#include <torch/torch.h>

#include <stdexcept>

#include "dip/body/forward_kinematics.h"
#include "dip/body/skeleton.h"
#include "dip/mocap/bvh.h"
#include "dip/motion/pose_record.h"

namespace dip {
namespace {

// z-up world -> BVH y-up: (x, y, z) -> (x, z, -y)
at::Tensor ZUpToYUp() {
  return torch::tensor({1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0}, torch::kDouble).view({3, 3});
}

mocap::Mat3 ToMat3(const at::Tensor& m) {
  auto a = m.accessor<double, 2>();
  mocap::Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r[3 * i + k] = a[i][k];
  return r;
}

mocap::Vec3 EndSite(int joint) {
  switch (joint) {
    case kLeftFoot: case kRightFoot: return {0.0, -0.02, 0.07};
    case kHead: return {0.0, 0.12, 0.02};
    case kLeftWrist: return {0.09, 0.0, 0.0};
    case kRightWrist: return {-0.09, 0.0, 0.0};
    default: return {0.0, 0.0, 0.0};
  }
}

}  // namespace

void ExportBvh(const std::string& path, const at::Tensor& pose_in, double fps, int64_t first, int64_t last) {
  if (pose_in.dim() != 2 || pose_in.size(1) != kPoseDim)
    throw std::runtime_error(path + ": export needs pose records [frames, 69]");
  if (last < 0) last = pose_in.size(0);
  if (first < 0 || first >= last || last > pose_in.size(0))
    throw std::runtime_error(path + ": frame range [" + std::to_string(first) + ", " + std::to_string(last) +
                             ") is outside the motion's " + std::to_string(pose_in.size(0)) + " frames");
  auto pose = pose_in.narrow(0, first, last - first).to(torch::kDouble).contiguous();
  if (!torch::isfinite(pose).all().item<bool>())
    throw std::runtime_error(path + ": the motion contains NaN or infinite values; nothing written");
  BvhClip clip;
  clip.fps = fps;
  for (int j = 0; j < kNumJoints; ++j) {
    clip.names.emplace_back(JointName(j));
    clip.parents.push_back(JointParent(j));
    const auto o = RestOffset(j);
    clip.offsets.push_back({o[0], o[1], o[2]});
    clip.end_sites.push_back(EndSite(j));
  }
  auto local = PoseToLocalRotations(pose);  // [F,22,3,3]
  auto c = ZUpToYUp();
  local.select(1, 0).copy_(torch::matmul(c, local.select(1, 0)));
  auto root = torch::matmul(pose.narrow(1, kTransOffset, 3), c.transpose(0, 1)).contiguous();
  for (int64_t f = 0; f < pose.size(0); ++f) {
    clip.root_position.push_back({root[f][0].item<double>(), root[f][1].item<double>(), root[f][2].item<double>()});
    std::vector<mocap::Mat3> frame;
    for (int j = 0; j < kNumJoints; ++j) frame.push_back(ToMat3(local[f][j]));
    clip.local_rot.push_back(std::move(frame));
  }
  WriteBvh(path, clip);
}

at::Tensor ImportOurBvh(const std::string& path, double* fps) {
  const MocapMotion m = ReadBvh(path, 0.0, 1.0);
  if (m.NumJoints() != kNumJoints)
    throw std::runtime_error(path + ": expected our 22-joint skeleton, found " + std::to_string(m.NumJoints()) + " joints");
  std::array<int, kNumJoints> index{};
  for (int j = 0; j < kNumJoints; ++j) {
    index[j] = m.JointIndex(JointName(j));
    if (index[j] < 0) throw std::runtime_error(path + ": joint " + std::string(JointName(j)) + " missing");
  }
  const int frames = m.NumFrames();
  auto local = torch::empty({frames, kNumJoints, 3, 3}, torch::kDouble);
  auto trans = torch::empty({frames, 3}, torch::kDouble);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < kNumJoints; ++j) {
      const auto r = m.LocalRotation(f, index[j]);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) local[f][j][a][b] = r[3 * a + b];
    }
    for (int a = 0; a < 3; ++a) trans[f][a] = m.global_pos[f][index[0]][a];
  }
  auto c = ZUpToYUp().transpose(0, 1);  // y-up -> z-up
  local.select(1, 0).copy_(torch::matmul(c, local.select(1, 0)));
  trans = torch::matmul(trans, c.transpose(0, 1));
  if (fps) *fps = m.fps;
  return LocalRotationsToPose(local, trans);
}

}  // namespace dip
