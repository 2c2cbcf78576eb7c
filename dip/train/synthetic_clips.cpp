#include "dip/train/synthetic_clips.h"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include "dip/body/forward_kinematics.h"
#include "dip/body/skeleton.h"
#include "dip/math/rotations.h"
#include "dip/motion/action.h"
#include "dip/motion/canonical.h"
#include "dip/motion/pose_record.h"

namespace dip {

ClipSet SyntheticClips(int64_t n, int frames, uint64_t seed) {
  auto gen = at::detail::createCPUGenerator(seed);
  auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  const auto up = BodyToWorldUpright();
  auto upright = torch::tensor(std::vector<double>(up.begin(), up.end()), f64).reshape({3, 3});
  auto rest = SkeletonRestJoints(torch::kFloat64);
  auto time = torch::arange(frames, f64) / kMotionFps;  // seconds
  ClipSet set;
  std::vector<at::Tensor> clips;
  std::vector<int64_t> labels;
  for (int64_t i = 0; i < n; ++i) {
    auto r = [&](std::vector<int64_t> shape) { return torch::rand(shape, gen, f64); };
    // Joint rotations: per axis a sinusoid of 0.5-2 Hz, amplitude up to 0.35 rad.
    auto freq = 0.5 + 1.5 * r({1, 21, 3});
    auto phase = 6.283 * r({1, 21, 3});
    auto amp = 0.35 * r({1, 21, 3});
    auto joints = (amp * torch::sin(6.283 * freq * time.view({-1, 1, 1}) + phase)).reshape({frames, 63});
    // Heading turns slowly; the pelvis moves forward along the heading and bobs.
    auto turn = (r({1}) - 0.5) * 0.6;  // rad/s
    auto yaw = turn * time;
    auto speed = 0.5 + r({1});
    auto orient = MatrixToAxisAngle(torch::matmul(YawMatrix(yaw), upright));
    auto step = speed / kMotionFps;
    auto dx = -torch::sin(yaw) * step, dy = torch::cos(yaw) * step;
    auto height = RestPelvisHeight() + 0.02 * torch::sin(6.283 * 2.0 * speed * time);
    auto trans = torch::stack({torch::cumsum(dx, 0), torch::cumsum(dy, 0), height}, -1);
    auto pose = torch::cat({orient, joints, trans}, -1);
    clips.push_back(Canonicalize(pose, rest).pose.to(torch::kFloat32));
    labels.push_back(i % kNumActions);
    set.trials.push_back("synthetic/" + std::to_string(i));
    set.subjects.push_back("synthetic-" + std::to_string(i % 4));
  }
  set.poses = torch::stack(clips, 0);
  set.labels = torch::tensor(labels, torch::kLong);
  return set;
}

}  // namespace dip
