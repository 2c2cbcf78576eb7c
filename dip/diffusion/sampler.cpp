#include "dip/diffusion/sampler.h"

#include <torch/torch.h>

#include <stdexcept>

namespace dip {

at::Tensor SampleAncestral(const Schedule& schedule, const Denoiser& denoiser,
                           const std::vector<int64_t>& shape, const SampleOptions& options) {
  if (shape.empty() || shape[0] < 1) throw std::invalid_argument("SampleAncestral: empty batch");
  torch::NoGradGuard no_grad;
  const int64_t batch = shape[0];
  auto gen = options.generator;
  auto opts = torch::TensorOptions().dtype(torch::kFloat32);
  auto x = gen.defined() ? torch::randn(shape, gen, opts) : torch::randn(shape, opts);
  at::Tensor x0_hat;
  for (int step = schedule.Steps() - 1; step >= 0; --step) {
    auto t = torch::full({batch}, step, torch::TensorOptions().dtype(torch::kLong));
    x0_hat = denoiser(x, ModelTimesteps(schedule, t));
    if (step > 0) {
      auto noise = gen.defined() ? torch::randn(shape, gen, opts) : torch::randn(shape, opts);
      x = SampleFromPosterior(schedule, PosteriorMean(schedule, x0_hat, x, t), t, noise);
    }
    if (options.on_step) options.on_step(step, x0_hat);
  }
  return x0_hat;
}

}  // namespace dip
