#include "dip/train/hint_sampler.h"

#include <torch/torch.h>

#include <algorithm>
#include <stdexcept>

#include "dip/body/skeleton.h"

namespace dip {
namespace {

int64_t RandInt(int64_t low, int64_t high, at::Generator& gen) {  // [low, high]
  if (high <= low) return low;
  return torch::randint(low, high + 1, {1}, gen, torch::kLong).item<int64_t>();
}

HintPattern DrawPattern(const HintSamplerOptions& o, at::Generator& gen) {
  const double w[4] = {o.p_none, o.p_random_joint, o.p_pelvis, o.p_history_goal};
  const double total = w[0] + w[1] + w[2] + w[3];
  if (!(total > 0)) throw std::invalid_argument("hint sampler: pattern probabilities sum to zero");
  double u = torch::rand({1}, gen).item<double>() * total;
  for (int i = 0; i < 4; ++i) {
    if (u < w[i]) return static_cast<HintPattern>(i);
    u -= w[i];
  }
  return HintPattern::kHistoryAndGoal;
}

// Fills the mask [S, 22] of one clip for a randomly drawn pattern.
void DrawMask(at::Tensor mask, int frames, const HintSamplerOptions& o, at::Generator& gen) {
  const int h = std::min(o.history_frames, frames);
  switch (DrawPattern(o, gen)) {
    case HintPattern::kNone:
      break;
    case HintPattern::kRandomJoint: {
      const int64_t joint = RandInt(0, kNumJoints - 1, gen);
      const int64_t k = RandInt(1, std::min(o.max_random_frames, frames), gen);
      auto chosen = torch::randperm(frames, gen, torch::kLong).slice(0, 0, k);
      mask.index_put_({chosen, joint}, 1.0);
      break;
    }
    case HintPattern::kPelvisWaypoints: {
      const int64_t goal = RandInt(frames / 4, frames - 1, gen);
      const int64_t m = RandInt(0, o.max_waypoints, gen);
      if (m > 0) mask.index_put_({torch::randint(0, goal + 1, {m}, gen, torch::kLong), kPelvis}, 1.0);
      mask.index_put_({goal, kPelvis}, 1.0);
      if (torch::rand({1}, gen).item<double>() < 0.5) mask.slice(0, 0, h).fill_(1.0);
      break;
    }
    case HintPattern::kHistoryAndGoal: {
      mask.slice(0, 0, h).fill_(1.0);
      const int64_t goal = RandInt(std::min(h + 20, frames - 1), frames - 1, gen);
      if (torch::rand({1}, gen).item<double>() < 0.5)
        mask.slice(0, goal, std::min<int64_t>(goal + o.goal_hold, frames)).fill_(1.0);
      else
        mask.index_put_({goal, kPelvis}, 1.0);
      break;
    }
  }
}

}  // namespace

JointHints SampleTrainingHints(const at::Tensor& joints, const HintSamplerOptions& options,
                               at::Generator generator) {
  if (joints.dim() != 4 || joints.size(2) != kNumJoints || joints.size(3) != 3)
    throw std::invalid_argument("SampleTrainingHints: joints must be [B, S, 22, 3]");
  const int64_t b = joints.size(0);
  const int frames = static_cast<int>(joints.size(1));
  auto mask = torch::zeros({b, frames, kNumJoints});
  for (int64_t i = 0; i < b; ++i) DrawMask(mask[i], frames, options, generator);
  return {joints.detach() * mask.unsqueeze(-1), mask};
}

at::Tensor PatternMask(HintPattern pattern, int frames, int goal_frame, int spacing,
                       const HintSamplerOptions& options) {
  if (goal_frame < 0 || goal_frame >= frames) throw std::invalid_argument("PatternMask: goal frame out of range");
  auto mask = torch::zeros({frames, kNumJoints});
  const int h = std::min(options.history_frames, frames);
  switch (pattern) {
    case HintPattern::kNone:
    case HintPattern::kRandomJoint:
      break;
    case HintPattern::kPelvisWaypoints:
      for (int f = 0; f < goal_frame; f += std::max(1, spacing)) mask[f][kPelvis] = 1.0;
      mask[goal_frame][kPelvis] = 1.0;
      break;
    case HintPattern::kHistoryAndGoal:
      mask.slice(0, 0, h).fill_(1.0);
      mask.slice(0, goal_frame, std::min(goal_frame + options.goal_hold, frames)).fill_(1.0);
      break;
  }
  return mask;
}

}  // namespace dip
