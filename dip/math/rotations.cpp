#include "dip/math/rotations.h"

#include <torch/torch.h>

namespace dip {
namespace {

constexpr double kSmallAngleSq = 1e-8;

at::Tensor Skew(const at::Tensor& v) {
  auto x = v.select(-1, 0), y = v.select(-1, 1), z = v.select(-1, 2);
  auto o = torch::zeros_like(x);
  auto r0 = torch::stack({o, -z, y}, -1);
  auto r1 = torch::stack({z, o, -x}, -1);
  auto r2 = torch::stack({-y, x, o}, -1);
  return torch::stack({r0, r1, r2}, -2);
}

}  // namespace

at::Tensor AxisAngleToMatrix(const at::Tensor& aa) {
  auto theta_sq = (aa * aa).sum(-1, /*keepdim=*/true).unsqueeze(-1);  // [...,1,1]
  auto small = theta_sq < kSmallAngleSq;
  // sqrt only where it is safe, so no NaN gradient leaks through the masked branch.
  auto theta = torch::sqrt(torch::where(small, torch::ones_like(theta_sq), theta_sq));
  auto a = torch::where(small, 1.0 - theta_sq / 6.0, torch::sin(theta) / theta);
  auto b = torch::where(small, 0.5 - theta_sq / 24.0, (1.0 - torch::cos(theta)) / theta_sq.clamp_min(kSmallAngleSq));
  auto k = Skew(aa);
  auto eye = torch::eye(3, aa.options()).expand_as(k);
  return eye + a * k + b * torch::matmul(k, k);
}

at::Tensor MatrixToQuaternion(const at::Tensor& m) {
  // Shepperd's method: pick the numerically largest of 4w^2, 4x^2, 4y^2, 4z^2.
  auto m00 = m.select(-2, 0).select(-1, 0), m01 = m.select(-2, 0).select(-1, 1),
       m02 = m.select(-2, 0).select(-1, 2), m10 = m.select(-2, 1).select(-1, 0),
       m11 = m.select(-2, 1).select(-1, 1), m12 = m.select(-2, 1).select(-1, 2),
       m20 = m.select(-2, 2).select(-1, 0), m21 = m.select(-2, 2).select(-1, 1),
       m22 = m.select(-2, 2).select(-1, 2);
  auto t0 = 1.0 + m00 + m11 + m22;  // 4w^2
  auto t1 = 1.0 + m00 - m11 - m22;  // 4x^2
  auto t2 = 1.0 - m00 + m11 - m22;  // 4y^2
  auto t3 = 1.0 - m00 - m11 + m22;  // 4z^2
  auto cand = [&](const at::Tensor& t, int which) {
    auto s = 2.0 * torch::sqrt(t.clamp_min(1e-12));  // = 4 * component
    switch (which) {
      case 0: return torch::stack({s / 4.0, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s}, -1);
      case 1: return torch::stack({(m21 - m12) / s, s / 4.0, (m01 + m10) / s, (m02 + m20) / s}, -1);
      case 2: return torch::stack({(m02 - m20) / s, (m01 + m10) / s, s / 4.0, (m12 + m21) / s}, -1);
      default: return torch::stack({(m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, s / 4.0}, -1);
    }
  };
  auto stacked_t = torch::stack({t0, t1, t2, t3}, -1);
  auto best = stacked_t.argmax(-1, /*keepdim=*/true);  // [...,1]
  auto all = torch::stack({cand(t0, 0), cand(t1, 1), cand(t2, 2), cand(t3, 3)}, -2);  // [...,4,4]
  std::vector<int64_t> shape(all.sizes().begin(), all.sizes().end());
  shape[shape.size() - 2] = 1;
  auto q = torch::gather(all, -2, best.unsqueeze(-1).expand(shape)).squeeze(-2);
  // Canonical sign: w >= 0.
  auto sign = torch::where(q.select(-1, 0) < 0, -torch::ones_like(q.select(-1, 0)),
                           torch::ones_like(q.select(-1, 0)));
  return q * sign.unsqueeze(-1);
}

at::Tensor QuaternionToMatrix(const at::Tensor& q_in) {
  auto q = q_in / q_in.norm(2, -1, true).clamp_min(1e-12);
  auto w = q.select(-1, 0), x = q.select(-1, 1), y = q.select(-1, 2), z = q.select(-1, 3);
  auto r0 = torch::stack({1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)}, -1);
  auto r1 = torch::stack({2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)}, -1);
  auto r2 = torch::stack({2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}, -1);
  return torch::stack({r0, r1, r2}, -2);
}

at::Tensor AxisAngleToQuaternion(const at::Tensor& aa) {
  auto theta_sq = (aa * aa).sum(-1, true);
  auto small = theta_sq < kSmallAngleSq;
  auto theta = torch::sqrt(torch::where(small, torch::ones_like(theta_sq), theta_sq));
  auto half = 0.5 * theta;
  auto k = torch::where(small, 0.5 - theta_sq / 48.0, torch::sin(half) / theta);
  auto w = torch::where(small, 1.0 - theta_sq / 8.0, torch::cos(half));
  return torch::cat({w, aa * k}, -1);
}

at::Tensor QuaternionToAxisAngle(const at::Tensor& q_in) {
  // Canonical hemisphere (w >= 0) so the angle is in [0, pi].
  auto q = q_in / q_in.norm(2, -1, true).clamp_min(1e-12);
  auto sign = torch::where(q.select(-1, 0) < 0, -torch::ones_like(q.select(-1, 0)),
                           torch::ones_like(q.select(-1, 0)));
  q = q * sign.unsqueeze(-1);
  auto w = q.narrow(-1, 0, 1);
  auto v = q.narrow(-1, 1, 3);
  auto s_sq = (v * v).sum(-1, true);
  auto small = s_sq < kSmallAngleSq;
  auto s = torch::sqrt(torch::where(small, torch::ones_like(s_sq), s_sq));
  // theta = 2 atan2(s, w); aa = v * theta / s; for small s: theta / s ~ 2 / w (1 - s^2/(3 w^2))
  auto k_big = 2.0 * torch::atan2(s, w) / s;
  auto w_safe = w.clamp_min(1e-6);
  auto k_small = 2.0 / w_safe * (1.0 - s_sq / (3.0 * w_safe * w_safe));
  return v * torch::where(small, k_small, k_big);
}

at::Tensor MatrixToAxisAngle(const at::Tensor& m) { return QuaternionToAxisAngle(MatrixToQuaternion(m)); }

at::Tensor MatrixTo6d(const at::Tensor& m) {
  // first two columns, column-major order: (m00, m10, m20, m01, m11, m21)
  auto c0 = m.select(-1, 0), c1 = m.select(-1, 1);
  return torch::cat({c0, c1}, -1);
}

at::Tensor SixdToMatrix(const at::Tensor& d6) {
  auto a1 = d6.narrow(-1, 0, 3), a2 = d6.narrow(-1, 3, 3);
  auto b1 = a1 / a1.norm(2, -1, true).clamp_min(1e-8);
  auto u2 = a2 - (b1 * a2).sum(-1, true) * b1;
  auto b2 = u2 / u2.norm(2, -1, true).clamp_min(1e-8);
  auto b3 = torch::cross(b1, b2, -1);
  return torch::stack({b1, b2, b3}, -1);
}

at::Tensor RotationPowerBlend(const at::Tensor& r0, const at::Tensor& r1, const at::Tensor& gamma) {
  auto rel = torch::matmul(r1, r0.transpose(-1, -2));
  auto g = gamma.to(r0.options());
  auto log_rel = RotationLog(rel);  // [...,3]
  while (g.dim() < log_rel.dim()) g = g.unsqueeze(-1);
  return torch::matmul(AxisAngleToMatrix(log_rel * g), r0);
}

at::Tensor YawMatrix(const at::Tensor& yaw) {
  auto c = torch::cos(yaw), s = torch::sin(yaw), o = torch::zeros_like(yaw), l = torch::ones_like(yaw);
  return torch::stack({torch::stack({c, -s, o}, -1), torch::stack({s, c, o}, -1),
                       torch::stack({o, o, l}, -1)}, -2);
}

}  // namespace dip
