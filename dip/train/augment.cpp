#include "dip/train/augment.h"

#include <torch/torch.h>

#include <stdexcept>

#include "dip/motion/canonical.h"

namespace dip {

at::Tensor RandomYaw(const at::Tensor& poses, double max_yaw, at::Generator generator) {
  if (poses.dim() != 3) throw std::invalid_argument("RandomYaw: poses must be [B, S, 69]");
  if (max_yaw <= 0) return poses;
  auto yaw = (torch::rand({poses.size(0)}, generator, torch::kFloat64) * 2.0 - 1.0) * max_yaw;
  std::vector<at::Tensor> out;
  out.reserve(poses.size(0));
  for (int64_t i = 0; i < poses.size(0); ++i) {
    Placement p;
    p.yaw = yaw[i].item<double>();
    out.push_back(PlacePose(poses[i], p));
  }
  return torch::stack(out, 0);
}

}  // namespace dip
