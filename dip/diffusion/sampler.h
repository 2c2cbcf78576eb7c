#pragma once
// Unguided ancestral sampling (eq. 3) with any x0-predicting denoiser: from x_T ~ N(0, I),
// x_{t-1} ~ N(mu_t(x0_hat, x_t), beta_tilde_t I) down to t = 0. The implicit policy runs
// its own loop with the same pieces (PosteriorMean, PosteriorVariance).
#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <functional>
#include <vector>

#include "dip/diffusion/noise_schedule.h"

namespace dip {

// x0_hat = denoiser(x_t, model_timesteps [B] int64).
using Denoiser = std::function<at::Tensor(const at::Tensor& x_t, const at::Tensor& model_t)>;

struct SampleOptions {
  at::Generator generator;  // undefined: torch's default generator
  // Called after each step with the step index and the current x0_hat (may be empty).
  std::function<void(int step, const at::Tensor& x0_hat)> on_step;
};

// Runs all steps of `schedule` on a batch of `shape` ([B, ...]) and returns the final x_0
// (the last x0_hat). Runs without autograd.
at::Tensor SampleAncestral(const Schedule& schedule, const Denoiser& denoiser,
                           const std::vector<int64_t>& shape, const SampleOptions& options = {});

}  // namespace dip
