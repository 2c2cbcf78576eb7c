// The cosine schedule, the posterior of eq. 3, respacing and ancestral sampling.
#include "tests/torch_doctest.h"

#include <cmath>

#include "dip/diffusion/noise_schedule.h"
#include "dip/diffusion/sampler.h"

namespace {

torch::Tensor Steps(int64_t b, int64_t t) { return torch::full({b}, t, torch::kLong); }

}  // namespace

TEST_CASE("diffusion: cosine schedule is monotone and reaches noise") {
  auto s = dip::CosineSchedule(1000);
  REQUIRE(s.Steps() == 1000);
  auto abar = s.alphas_cumprod;
  CHECK(abar[0].item<double>() > 0.9999);
  CHECK(abar[999].item<double>() < 1e-4);
  CHECK((abar.slice(0, 1) < abar.slice(0, 0, 999)).all().item<bool>());
  CHECK(s.betas.max().item<double>() <= 0.999 + 1e-12);
  CHECK(s.model_timesteps.front() == 0);
  CHECK(s.model_timesteps.back() == 999);
}

TEST_CASE("diffusion: beta_tilde stays below 0.01 until about step 807") {
  // method.md: with the cosine schedule beta_tilde_t < 0.01 for t < 807.
  auto s = dip::CosineSchedule(1000);
  int first = -1;
  for (int t = 0; t < 1000; ++t)
    if (dip::PosteriorVariance(s, t) >= 0.01) {
      first = t;
      break;
    }
  CHECK(first >= 800);
  CHECK(first <= 815);
  CHECK(dip::PosteriorVariance(s, 0) == 0.0);
}

TEST_CASE("diffusion: posterior mean matches eq. 3 written out") {
  auto s = dip::CosineSchedule(1000);
  torch::manual_seed(1);
  auto x0 = torch::randn({3, 5, 7});
  auto xt = torch::randn({3, 5, 7});
  auto t = torch::tensor({0, 300, 999}, torch::kLong);
  auto mu = dip::PosteriorMean(s, x0, xt, t);
  for (int i = 0; i < 3; ++i) {
    const int64_t ti = t[i].item<int64_t>();
    const double ab = s.alphas_cumprod[ti].item<double>();
    const double ab_prev = ti == 0 ? 1.0 : s.alphas_cumprod[ti - 1].item<double>();
    const double beta = 1.0 - ab / ab_prev;
    const double c1 = std::sqrt(ab_prev) * beta / (1.0 - ab);
    const double c2 = std::sqrt(1.0 - beta) * (1.0 - ab_prev) / (1.0 - ab);
    auto expect = c1 * x0[i] + c2 * xt[i];
    CHECK(torch::allclose(mu[i], expect, 1e-5, 1e-5));
    const double var = (1.0 - ab_prev) / (1.0 - ab) * beta;
    CHECK(dip::PosteriorVariance(s, static_cast<int>(ti)) == doctest::Approx(var).epsilon(1e-9));
  }
  // At t = 0 the mean is x0_hat itself.
  CHECK(torch::allclose(mu[0], x0[0], 1e-5, 1e-5));
}

TEST_CASE("diffusion: the posterior step keeps the forward marginals") {
  // x_t ~ q(x_t | x0), x_{t-1} ~ N(mu_t(x0, x_t), beta_tilde_t) must be ~ q(x_{t-1} | x0).
  auto s = dip::Respace(dip::CosineSchedule(1000), 50);
  torch::manual_seed(2);
  const int64_t n = 200000;
  auto x0 = torch::full({n, 1}, 0.7f);
  for (int64_t step : {5, 25, 45}) {
    auto t = Steps(n, step);
    auto xt = dip::QSample(s, x0, t, torch::randn({n, 1}));
    auto prev = dip::SampleFromPosterior(s, dip::PosteriorMean(s, x0, xt, t), t, torch::randn({n, 1}));
    const double ab_prev = s.alphas_cumprod_prev[step].item<double>();
    CHECK(prev.mean().item<double>() == doctest::Approx(0.7 * std::sqrt(ab_prev)).epsilon(0.01));
    CHECK(prev.var().item<double>() == doctest::Approx(1.0 - ab_prev).epsilon(0.02));
  }
}

TEST_CASE("diffusion: respacing keeps the marginals of the kept steps") {
  auto base = dip::CosineSchedule(1000);
  for (int k : {50, 100, 1000}) {
    auto s = dip::Respace(base, k);
    REQUIRE(s.Steps() == k);
    CHECK(s.model_timesteps.front() == 0);
    CHECK(s.model_timesteps.back() == 999);
    for (int i = 0; i < k; i += 7) {
      const int64_t orig = s.model_timesteps[i];
      CHECK(s.alphas_cumprod[i].item<double>() == doctest::Approx(base.alphas_cumprod[orig].item<double>()));
    }
    auto t = torch::arange(k, torch::kLong);
    CHECK(dip::ModelTimesteps(s, t)[k - 1].item<int64_t>() == 999);
  }
  auto full = dip::Respace(base, 1000);
  CHECK(torch::allclose(full.betas, base.betas));
  CHECK(torch::allclose(full.posterior_variance, base.posterior_variance));
  CHECK_THROWS_AS(dip::Respace(base, 0), std::invalid_argument);
  CHECK_THROWS_AS(dip::Respace(base, 1001), std::invalid_argument);
}

TEST_CASE("diffusion: ancestral sampling with the exact denoiser recovers a Gaussian") {
  // Data x0 ~ N(m, sd^2): E[x0 | x_t] is known in closed form, so the sampler's output
  // distribution must match the data for any respacing.
  const double m = 1.5, sd = 0.4;
  auto base = dip::CosineSchedule(1000);
  for (int k : {50, 100}) {
    auto s = dip::Respace(base, k);
    auto abar_all = base.alphas_cumprod;
    dip::Denoiser exact = [&](const at::Tensor& xt, const at::Tensor& model_t) {
      auto ab = abar_all.index_select(0, model_t).to(torch::kFloat32).view({-1, 1});
      auto gain = ab.sqrt() * sd * sd / (ab * sd * sd + (1 - ab));
      return m + gain * (xt - ab.sqrt() * m);
    };
    dip::SampleOptions opts;
    opts.generator = at::detail::createCPUGenerator(7);
    int calls = 0;
    opts.on_step = [&](int, const at::Tensor&) { ++calls; };
    auto x = dip::SampleAncestral(s, exact, {20000, 1}, opts);
    CHECK(calls == k);
    CHECK(x.mean().item<double>() == doctest::Approx(m).epsilon(0.01));
    CHECK(x.std().item<double>() == doctest::Approx(sd).epsilon(0.05));
  }
}

TEST_CASE("diffusion: a constant denoiser is returned exactly and seeds repeat") {
  auto s = dip::Respace(dip::CosineSchedule(1000), 10);
  auto target = torch::randn({2, 4, 3});
  dip::Denoiser constant = [&](const at::Tensor&, const at::Tensor&) { return target; };
  CHECK(torch::equal(dip::SampleAncestral(s, constant, {2, 4, 3}), target));
  dip::Denoiser shrink = [](const at::Tensor& x, const at::Tensor&) { return 0.5 * x; };
  dip::SampleOptions a, b;
  a.generator = at::detail::createCPUGenerator(3);
  b.generator = at::detail::createCPUGenerator(3);
  CHECK(torch::equal(dip::SampleAncestral(s, shrink, {2, 4, 3}, a), dip::SampleAncestral(s, shrink, {2, 4, 3}, b)));
  CHECK_THROWS_AS(dip::SampleAncestral(s, shrink, {0, 3}), std::invalid_argument);
}
