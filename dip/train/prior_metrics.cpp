#include "dip/train/prior_metrics.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dip/body/body_model.h"
#include "dip/body/forward_kinematics.h"
#include "dip/body/skeleton.h"
#include "dip/motion/pose_record.h"

namespace dip {
namespace {

constexpr int kEndFrames = 10;
constexpr int64_t kDiversityClips = 64;

}  // namespace

at::Tensor ClipJoints(const at::Tensor& poses) {
  torch::NoGradGuard no_grad;
  return ForwardKinematics(poses.to(torch::kFloat32), SkeletonRestJoints()).joints;
}

ClipGeometry MeasureClips(const at::Tensor& poses, const at::Tensor& floor) {
  torch::NoGradGuard no_grad;
  auto out = DefaultBody()->Forward(poses.to(torch::kFloat32), kBodyFeet | kBodyMarkers);
  ClipGeometry g;
  g.joints = out.joints.to(torch::kFloat64);
  g.feet = out.feet.to(torch::kFloat64);
  g.markers = out.markers.to(torch::kFloat64);
  g.floor = floor.defined() ? floor.to(torch::kFloat64).reshape({-1})
                            : torch::zeros({g.joints.size(0)}, torch::kFloat64);
  if (g.floor.size(0) != g.joints.size(0)) throw std::invalid_argument("MeasureClips: one floor height per clip");
  return g;
}

at::Tensor ActionFidelity(const at::Tensor& joints, const at::Tensor& floor, Action action) {
  const int64_t s = joints.size(1);
  const int64_t end = std::min<int64_t>(kEndFrames, s);
  auto pelvis = joints.select(2, kPelvis);  // [N, S, 3]
  switch (action) {
    case Action::kLocomotion: {
      auto step = (pelvis.slice(1, 1) - pelvis.slice(1, 0, -1)).slice(-1, 0, 2).norm(2, -1);
      auto speed = step.mean(1) * kMotionFps;
      return (speed >= 0.5) & (speed <= 2.5);
    }
    case Action::kSit: {
      auto h = pelvis.slice(1, s - end).select(-1, 2).mean(1) - floor;
      return (h >= 0.25) & (h <= 0.75);
    }
    case Action::kLie: {
      auto axis = (joints.select(2, kNeck) - pelvis).slice(1, s - end).mean(1);  // [N, 3]
      auto sin_elev = axis.select(-1, 2).abs() / axis.norm(2, -1).clamp_min(1e-6);
      return sin_elev <= std::sin(30.0 * M_PI / 180.0);
    }
  }
  throw std::invalid_argument("ActionFidelity: unknown action");
}

double Wasserstein1(const at::Tensor& a, const at::Tensor& b) {
  auto qa = std::get<0>(a.reshape({-1}).to(torch::kFloat64).sort());
  auto qb = std::get<0>(b.reshape({-1}).to(torch::kFloat64).sort());
  auto q = torch::linspace(0.0, 1.0, 201, torch::kFloat64);
  auto pick = [&](const at::Tensor& sorted) {
    auto idx = (q * (sorted.size(0) - 1)).round().to(torch::kLong);
    return sorted.index_select(0, idx);
  };
  return (pick(qa) - pick(qb)).abs().mean().item<double>();
}

MotionStats ComputeMotionStats(const at::Tensor& poses, Action action, const at::Tensor& floor_in) {
  if (poses.dim() != 3 || poses.size(2) != kPoseDim || poses.size(1) < 4)
    throw std::invalid_argument("ComputeMotionStats: poses must be [N, S >= 4, 69]");
  torch::NoGradGuard no_grad;
  MotionStats st;
  st.clips = static_cast<int>(poses.size(0));
  if (st.clips == 0) return st;
  const auto g = MeasureClips(poses, floor_in);
  const auto& joints = g.joints;
  const auto& floor = g.floor;
  auto feet_h = g.feet.select(-1, 2) - floor.view({-1, 1, 1});  // [N, S, F]

  // Foot skating: foot vertices in contact (below 5 cm) moving more than 2.5 cm a frame.
  auto move = (g.feet.slice(1, 1) - g.feet.slice(1, 0, -1)).slice(-1, 0, 2).norm(2, -1);  // [N, S-1, F]
  auto contact = feet_h.slice(1, 0, -1) < kContactHeight;
  const double contacts = contact.sum().item<double>();
  st.skating_ratio = contacts > 0 ? (contact & (move > kSkateStepPerFrame)).sum().item<double>() / contacts : 0.0;

  auto jerk = (joints.slice(1, 3) - 3 * joints.slice(1, 2, -1) + 3 * joints.slice(1, 1, -2) - joints.slice(1, 0, -3)) *
              std::pow(kMotionFps, 3);
  st.mean_jerk = jerk.norm(2, -1).mean().item<double>();

  auto pelvis_h = joints.select(2, kPelvis).select(-1, 2) - floor.view({-1, 1});
  st.pelvis_height_mean = pelvis_h.mean().item<double>();
  st.pelvis_height_std = pelvis_h.numel() > 1 ? pelvis_h.std().item<double>() : 0.0;
  auto sorted = std::get<0>(pelvis_h.reshape({-1}).sort());
  for (double q : {0.05, 0.25, 0.5, 0.75, 0.95})
    st.pelvis_height_quantiles.push_back(sorted[static_cast<int64_t>(q * (sorted.size(0) - 1))].item<double>());

  auto surface = torch::cat({g.feet, g.markers}, 2).select(-1, 2) - floor.view({-1, 1, 1});
  auto lowest = std::get<0>(surface.min(-1));  // [N, S]
  st.penetration_depth = (-lowest).clamp_min(0).mean().item<double>();
  st.penetration_frames = (lowest < -kPenetrationTolerance).to(torch::kFloat64).mean().item<double>();

  auto root = joints.select(2, kPelvis);
  st.root_speed = (root.slice(1, 1) - root.slice(1, 0, -1)).slice(-1, 0, 2).norm(2, -1).mean().item<double>() *
                  kMotionFps;

  // Average pairwise distance: mean over frames and joints of |J_i - J_j|, over pairs.
  // (At most kDiversityClips clips, the first ones, to bound the cost.)
  const int64_t n_div = std::min<int64_t>(st.clips, kDiversityClips);
  if (n_div > 1) {
    auto flat = joints.slice(0, 0, n_div).reshape({n_div, -1, 3});
    double total = 0;
    int64_t pairs = 0;
    for (int64_t i = 0; i < n_div; ++i)
      for (int64_t j = i + 1; j < n_div; ++j, ++pairs) total += (flat[i] - flat[j]).norm(2, -1).mean().item<double>();
    st.diversity = total / static_cast<double>(pairs);
  }
  st.fidelity = ActionFidelity(joints, floor, action).to(torch::kFloat64).mean().item<double>();
  return st;
}

}  // namespace dip
