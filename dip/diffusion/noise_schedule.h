#pragma once
// The diffusion process of section 3.1: a cosine noise schedule (T = 1000), the forward
// process q(x_t | x_0) (eq. 1), and the posterior of eq. 3 (mu_t and beta_tilde_t), which
// the implicit policy edits. A respaced schedule keeps a subset of the steps for the same
// model (e.g. 50, 100 or all 1000).
#include <ATen/core/Tensor.h>

#include <cstdint>
#include <vector>

namespace dip {

constexpr int kDiffusionSteps = 1000;

// A schedule of K steps. Step indices t = 0..K-1 (t = 0 is the last, least noisy step);
// the model is always asked with the original timestep model_timesteps[t] in [0, T).
// All coefficient tensors are float64 [K].
struct Schedule {
  int num_train_steps = kDiffusionSteps;  // T of the model's training schedule
  std::vector<int64_t> model_timesteps;   // [K] original timestep of each step
  at::Tensor betas;                        // beta_t
  at::Tensor alphas_cumprod;               // alpha_bar_t
  at::Tensor alphas_cumprod_prev;          // alpha_bar_{t-1} (1 at t = 0)
  at::Tensor posterior_variance;           // beta_tilde_t (eq. 3)
  at::Tensor posterior_mean_coef1;         // multiplies x0_hat in mu_t (eq. 3)
  at::Tensor posterior_mean_coef2;         // multiplies x_t in mu_t (eq. 3)

  int Steps() const { return static_cast<int>(model_timesteps.size()); }
};

// Cosine schedule of Nichol & Dhariwal: alpha_bar(t) = f(t) / f(0),
// f(t) = cos^2(((t / T) + s) / (1 + s) * pi / 2), s = 0.008, beta clipped at 0.999.
Schedule CosineSchedule(int num_steps = kDiffusionSteps);

// Keeps `steps` evenly spaced timesteps of `base` (always the first and the last) and
// recomputes beta_t = 1 - alpha_bar_t / alpha_bar_prev so the marginals are unchanged.
// Throws std::invalid_argument unless 1 <= steps <= base.Steps().
Schedule Respace(const Schedule& base, int steps);

// The original timesteps (int64 [B]) for step indices t (int64 [B]).
at::Tensor ModelTimesteps(const Schedule& s, const at::Tensor& t);

// Eq. 1 in closed form: x_t = sqrt(alpha_bar_t) x0 + sqrt(1 - alpha_bar_t) noise.
// x0, noise [B, ...]; t int64 [B] step indices.
at::Tensor QSample(const Schedule& s, const at::Tensor& x0, const at::Tensor& t,
                   const at::Tensor& noise);

// Eq. 3: mu_t(x0_hat, x_t), differentiable in both. Shapes [B, ...]; t int64 [B].
at::Tensor PosteriorMean(const Schedule& s, const at::Tensor& x0_hat, const at::Tensor& x_t,
                         const at::Tensor& t);

// Eq. 3: beta_tilde_t for step indices t (int64 [B]) -> float64 [B] (0 at t = 0).
at::Tensor PosteriorVariance(const Schedule& s, const at::Tensor& t);
// beta_tilde_t for one step index.
double PosteriorVariance(const Schedule& s, int t);

// One ancestral step: x_{t-1} = mu + sqrt(beta_tilde_t) noise, the noise dropped at t = 0.
// mu [B, ...]; t int64 [B].
at::Tensor SampleFromPosterior(const Schedule& s, const at::Tensor& mu, const at::Tensor& t,
                               const at::Tensor& noise);

}  // namespace dip
