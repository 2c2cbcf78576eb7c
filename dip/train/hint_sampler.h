#pragma once
// Keyframe joint hints J for training the ControlNet (section 3.3), drawn from the clip's
// own joints: a random joint on random frames (the paper's recipe), the pelvis at
// waypoints up to a goal frame (what the synthesis gives the ControlNet), and all joints
// of the history frames plus a goal pose (inpainting-style constraints).
#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include "dip/model/motion_prior.h"

namespace dip {

enum class HintPattern : int { kNone = 0, kRandomJoint, kPelvisWaypoints, kHistoryAndGoal };

struct HintSamplerOptions {
  // Probabilities of the patterns (normalised): none, random joint, pelvis, history+goal.
  double p_none = 0.05, p_random_joint = 0.35, p_pelvis = 0.35, p_history_goal = 0.25;
  int history_frames = 10;  // frames of history given in full (method.md)
  int goal_hold = 10;       // frames a sit/lie goal pose is held
  int max_random_frames = 40;
  int max_waypoints = 8;
};

// joints [B, S, 22, 3] -> hints with the same positions and a sampled mask [B, S, 22].
JointHints SampleTrainingHints(const at::Tensor& joints, const HintSamplerOptions& options,
                               at::Generator generator);

// The mask of one pattern for one clip of S frames ([S, 22] float), for tests and
// evaluation: kPelvisWaypoints hints the pelvis at every `spacing`-th frame up to
// goal_frame and at goal_frame; kHistoryAndGoal hints all joints of the first
// history_frames frames and of [goal_frame, goal_frame + goal_hold).
at::Tensor PatternMask(HintPattern pattern, int frames, int goal_frame, int spacing,
                       const HintSamplerOptions& options);

}  // namespace dip
