#include "dip/motion/resample.h"

#include <torch/torch.h>

#include <cmath>
#include <stdexcept>

#include "dip/body/forward_kinematics.h"
#include "dip/math/rotations.h"
#include "dip/motion/pose_record.h"

namespace dip {

void ResampleRotations(const at::Tensor& rot, const at::Tensor& trans, double fps_in, double fps_out,
                       double speed, at::Tensor* rot_out, at::Tensor* trans_out) {
  if (fps_in <= 0 || fps_out <= 0 || speed <= 0)
    throw std::invalid_argument("ResampleRotations: frame rates and speed must be positive");
  const int64_t n_in = rot.size(0);
  if (n_in < 1) throw std::invalid_argument("ResampleRotations: empty motion");
  const double duration = (n_in - 1) / fps_in;  // seconds of source motion
  const int64_t n_out = static_cast<int64_t>(std::floor(duration * fps_out / speed + 1e-9)) + 1;
  auto times = torch::arange(n_out, torch::kDouble) * (speed * fps_in / fps_out);  // source frame
  auto i0 = times.floor().clamp_max(static_cast<double>(n_in - 1)).to(torch::kLong);
  auto i1 = (i0 + 1).clamp_max(n_in - 1);
  auto frac = (times - i0.to(torch::kDouble)).clamp(0.0, 1.0).to(rot.scalar_type());
  auto r0 = rot.index_select(0, i0), r1 = rot.index_select(0, i1);
  auto g = frac.view({n_out, 1}).expand({n_out, rot.size(1)});
  *rot_out = RotationPowerBlend(r0, r1, g);
  auto t0 = trans.index_select(0, i0), t1 = trans.index_select(0, i1);
  *trans_out = t0 + (t1 - t0) * frac.view({n_out, 1});
}

at::Tensor ResamplePose(const at::Tensor& pose, double fps_in, double fps_out, double speed) {
  auto rot = PoseToLocalRotations(pose);
  auto trans = pose.narrow(-1, kTransOffset, 3);
  at::Tensor r, t;
  ResampleRotations(rot, trans, fps_in, fps_out, speed, &r, &t);
  return LocalRotationsToPose(r, t);
}

}  // namespace dip
