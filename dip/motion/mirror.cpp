#include "dip/motion/mirror.h"

#include <torch/torch.h>

#include "dip/body/skeleton.h"
#include "dip/motion/pose_record.h"

namespace dip {

at::Tensor MirrorPose(const at::Tensor& pose) {
  // M R M with M = diag(-1, 1, 1) maps the axis-angle (x, y, z) to (x, -y, -z).
  std::vector<at::Tensor> parts;
  auto sign = torch::tensor({1.0f, -1.0f, -1.0f}, pose.options());
  for (int j = 0; j < kNumJoints; ++j) {
    const int src = JointMirror(j);
    parts.push_back(pose.narrow(-1, 3 * src, 3) * sign);
  }
  auto tsign = torch::tensor({-1.0f, 1.0f, 1.0f}, pose.options());
  parts.push_back(pose.narrow(-1, kTransOffset, 3) * tsign);
  return torch::cat(parts, -1);
}

}  // namespace dip
