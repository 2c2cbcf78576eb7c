#include "dip/model/prior_sampling.h"

#include <torch/torch.h>

#include <stdexcept>

#include "dip/diffusion/noise_schedule.h"
#include "dip/diffusion/sampler.h"

namespace dip {

at::Tensor SampleMotion(const MotionPrior& prior, const SampleRequest& request) {
  const auto& cfg = prior.Config();
  if (!request.action.defined() || request.action.dim() != 1 || request.action.size(0) < 1)
    throw std::invalid_argument("SampleMotion: action must be int64 [B] with B >= 1");
  const int64_t b = request.action.size(0);
  auto schedule = Respace(CosineSchedule(cfg.diffusion_steps), request.steps);
  Denoiser denoiser = [&](const at::Tensor& x_t, const at::Tensor& model_t) {
    return prior.Predict(x_t, model_t, request.action, request.hints);
  };
  SampleOptions options;
  options.generator = request.generator;
  torch::NoGradGuard no_grad;
  auto z = SampleAncestral(schedule, denoiser, {b, cfg.frames, cfg.feature_dim}, options);
  return FeaturesToPose(prior.Norm().Denormalize(z));
}

}  // namespace dip
