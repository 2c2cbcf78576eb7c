#pragma once
// Quality of motion clips for `dip eval-prior`: the same statistics for samples of the
// prior and for held-out data, from the body (DefaultBody(): joints, foot contact
// vertices, surface markers). Canonical clips keep the pelvis height above the floor
// (dip/motion/canonical.h), so the floor is z = 0 unless a per-clip floor is given.
#include <ATen/core/Tensor.h>

#include <vector>

#include "dip/motion/action.h"

namespace dip {

constexpr double kContactHeight = 0.05;        // m: a foot below this is in contact
constexpr double kSkateStepPerFrame = 0.025;   // m per frame at 40 fps (1 m/s)
constexpr double kPenetrationTolerance = 0.02; // m below the floor

struct MotionStats {
  int clips = 0;
  double skating_ratio = 0;      // contact foot-frames moving faster than kSkateStepPerFrame
  double mean_jerk = 0;          // m/s^3, mean norm of the third difference of joint positions
  double pelvis_height_mean = 0; // m above the floor
  double pelvis_height_std = 0;
  std::vector<double> pelvis_height_quantiles;  // 5, 25, 50, 75, 95 %
  double penetration_depth = 0;  // m, mean over frames of the lowest sole point below the floor
  double penetration_frames = 0; // fraction of frames more than kPenetrationTolerance below
  double root_speed = 0;         // m/s, mean horizontal pelvis speed
  double diversity = 0;          // m, average pairwise distance between clips (joints, frames)
  double fidelity = 0;           // fraction of clips that do what the action says
};

// poses [N, S, 69] canonical clips at 40 fps, all of `action`; floor [N] the floor height
// of each clip in its frame when known (undefined: estimated from the first frame).
MotionStats ComputeMotionStats(const at::Tensor& poses, Action action, const at::Tensor& floor = {});

// Per-clip action criterion (bool [N]): locomotion travels at 0.5-2.5 m/s on average;
// sit ends (last 10 frames) with the pelvis 0.25-0.75 m above the floor; lie ends with
// the pelvis-to-neck axis within 30 degrees of horizontal.
at::Tensor ActionFidelity(const at::Tensor& joints, const at::Tensor& floor, Action action);

// What the statistics are computed from, for clips [N, S, 69].
struct ClipGeometry {
  at::Tensor joints;   // [N, S, 22, 3]
  at::Tensor feet;     // [N, S, F, 3] foot contact vertices (heel, ball, toe)
  at::Tensor markers;  // [N, S, 67, 3] surface markers
  at::Tensor floor;    // [N] floor height: given, or the lowest foot vertex or marker of frame 0
};
ClipGeometry MeasureClips(const at::Tensor& poses, const at::Tensor& floor = {});
// Joints [N, S, 22, 3] only (forward kinematics).
at::Tensor ClipJoints(const at::Tensor& poses);

// 1-D Wasserstein distance between two samples of the pelvis height (or any values).
double Wasserstein1(const at::Tensor& a, const at::Tensor& b);

}  // namespace dip
