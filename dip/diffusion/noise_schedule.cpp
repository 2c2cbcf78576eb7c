#include "dip/diffusion/noise_schedule.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dip {
namespace {

// Fills every tensor of a schedule from its alpha_bar values (one per kept step).
Schedule FromAlphasCumprod(const std::vector<double>& abar, std::vector<int64_t> timesteps,
                           int num_train_steps) {
  const int64_t k = static_cast<int64_t>(abar.size());
  std::vector<double> betas(k), prev(k), var(k), c1(k), c2(k);
  for (int64_t i = 0; i < k; ++i) {
    prev[i] = i == 0 ? 1.0 : abar[i - 1];
    betas[i] = std::min(1.0 - abar[i] / prev[i], 0.999);
    const double alpha = 1.0 - betas[i];
    var[i] = betas[i] * (1.0 - prev[i]) / (1.0 - abar[i]);
    c1[i] = betas[i] * std::sqrt(prev[i]) / (1.0 - abar[i]);
    c2[i] = (1.0 - prev[i]) * std::sqrt(alpha) / (1.0 - abar[i]);
  }
  auto make = [](const std::vector<double>& v) {
    return torch::tensor(v, torch::TensorOptions().dtype(torch::kFloat64));
  };
  Schedule s;
  s.num_train_steps = num_train_steps;
  s.model_timesteps = std::move(timesteps);
  s.betas = make(betas);
  s.alphas_cumprod = make(abar);
  s.alphas_cumprod_prev = make(prev);
  s.posterior_variance = make(var);
  s.posterior_mean_coef1 = make(c1);
  s.posterior_mean_coef2 = make(c2);
  return s;
}

// coef[t] reshaped to [B, 1, 1, ...] so that it broadcasts against x [B, ...].
at::Tensor Gather(const at::Tensor& coef, const at::Tensor& t, const at::Tensor& like) {
  auto idx = t.to(torch::kLong).reshape({-1});
  if (idx.numel() != like.size(0))
    throw std::invalid_argument("diffusion: " + std::to_string(idx.numel()) +
                                " step indices for a batch of " + std::to_string(like.size(0)));
  auto v = coef.index_select(0, idx).to(like.scalar_type());
  std::vector<int64_t> shape(like.dim(), 1);
  shape[0] = like.size(0);
  return v.reshape(shape);
}

}  // namespace

Schedule CosineSchedule(int num_steps) {
  if (num_steps < 1) throw std::invalid_argument("CosineSchedule: num_steps must be >= 1");
  constexpr double kS = 0.008;
  auto f = [&](double t) {
    const double c = std::cos((t / num_steps + kS) / (1.0 + kS) * M_PI / 2.0);
    return c * c;
  };
  // beta_t = min(1 - abar(t+1)/abar(t), 0.999); alpha_bar_t is the running product.
  std::vector<double> abar(num_steps);
  double running = 1.0;
  for (int t = 0; t < num_steps; ++t) {
    const double beta = std::min(1.0 - f(t + 1) / f(t), 0.999);
    running *= 1.0 - beta;
    abar[t] = running;
  }
  std::vector<int64_t> timesteps(num_steps);
  for (int t = 0; t < num_steps; ++t) timesteps[t] = t;
  return FromAlphasCumprod(abar, std::move(timesteps), num_steps);
}

Schedule Respace(const Schedule& base, int steps) {
  const int k = base.Steps();
  if (steps < 1 || steps > k)
    throw std::invalid_argument("Respace: steps must be in [1, " + std::to_string(k) + "], got " +
                                std::to_string(steps));
  std::vector<int64_t> keep;
  for (int i = 0; i < steps; ++i) {
    const int64_t idx = steps == 1 ? k - 1 : std::llround(static_cast<double>(i) * (k - 1) / (steps - 1));
    if (keep.empty() || idx != keep.back()) keep.push_back(idx);
  }
  auto abar_all = base.alphas_cumprod.contiguous();
  const double* a = abar_all.data_ptr<double>();
  std::vector<double> abar;
  std::vector<int64_t> timesteps;
  for (int64_t idx : keep) {
    abar.push_back(a[idx]);
    timesteps.push_back(base.model_timesteps[idx]);
  }
  return FromAlphasCumprod(abar, std::move(timesteps), base.num_train_steps);
}

at::Tensor ModelTimesteps(const Schedule& s, const at::Tensor& t) {
  auto map = torch::tensor(s.model_timesteps, torch::TensorOptions().dtype(torch::kLong));
  return map.index_select(0, t.to(torch::kLong).reshape({-1})).to(t.device());
}

at::Tensor QSample(const Schedule& s, const at::Tensor& x0, const at::Tensor& t,
                   const at::Tensor& noise) {
  auto abar = Gather(s.alphas_cumprod, t, x0);
  return abar.sqrt() * x0 + (1.0 - abar).sqrt() * noise;
}

at::Tensor PosteriorMean(const Schedule& s, const at::Tensor& x0_hat, const at::Tensor& x_t,
                         const at::Tensor& t) {
  return Gather(s.posterior_mean_coef1, t, x0_hat) * x0_hat +
         Gather(s.posterior_mean_coef2, t, x_t) * x_t;
}

at::Tensor PosteriorVariance(const Schedule& s, const at::Tensor& t) {
  return s.posterior_variance.index_select(0, t.to(torch::kLong).reshape({-1}));
}

double PosteriorVariance(const Schedule& s, int t) {
  if (t < 0 || t >= s.Steps())
    throw std::invalid_argument("PosteriorVariance: step " + std::to_string(t) + " out of range");
  return s.posterior_variance[t].item<double>();
}

at::Tensor SampleFromPosterior(const Schedule& s, const at::Tensor& mu, const at::Tensor& t,
                               const at::Tensor& noise) {
  // beta_tilde_0 = 0, so the last step adds no noise.
  return mu + Gather(s.posterior_variance, t, mu).sqrt() * noise;
}

}  // namespace dip
