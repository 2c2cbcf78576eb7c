// AdamW against LibTorch's own implementation, EMA, the hint sampler and yaw augmentation.
#include "tests/torch_doctest.h"

#include <ATen/CPUGeneratorImpl.h>

#include <cmath>

#include "dip/body/skeleton.h"
#include "dip/train/adamw.h"
#include "dip/train/augment.h"
#include "dip/train/ema.h"
#include "dip/train/hint_sampler.h"
#include "dip/train/synthetic_clips.h"

TEST_CASE("train: AdamW matches LibTorch's AdamW step for step") {
  torch::manual_seed(0);
  auto w = torch::randn({4, 3}).requires_grad_(true);
  auto w_ref = w.detach().clone().requires_grad_(true);
  auto target = torch::randn({4, 3});
  dip::AdamW ours({{"w", w}}, {1e-2, 0.9, 0.999, 1e-8, 0.05});
  torch::optim::AdamW ref({w_ref}, torch::optim::AdamWOptions(1e-2).weight_decay(0.05));
  for (int i = 0; i < 20; ++i) {
    ours.ZeroGrad();
    (w - target).pow(3).abs().sum().backward();
    ours.Step(1e-2);
    ref.zero_grad();
    (w_ref - target).pow(3).abs().sum().backward();
    ref.step();
  }
  CHECK(ours.StepCount() == 20);
  CHECK(torch::allclose(w, w_ref, 1e-5, 1e-6));
}

TEST_CASE("train: AdamW state round trips and gradients clip") {
  auto w = torch::ones({3}).requires_grad_(true);
  dip::AdamW opt({{"w", w}}, {});
  (w * 10).sum().backward();
  CHECK(opt.GradNorm() == doctest::Approx(std::sqrt(300.0)));
  opt.ClipGradNorm(1.0);
  CHECK(opt.GradNorm() == doctest::Approx(1.0).epsilon(1e-4));
  opt.Step(0.1);
  auto state = opt.State();
  REQUIRE(state.count("m.w"));
  auto w2 = torch::ones({3}).requires_grad_(true);
  dip::AdamW other({{"w", w2}}, {});
  other.LoadState(state, opt.StepCount());
  CHECK(torch::equal(other.State().at("v.w"), state.at("v.w")));
  state.erase("v.w");
  CHECK_THROWS_AS(other.LoadState(state, 1), std::runtime_error);
}

TEST_CASE("train: EMA warms up, swaps in and restores") {
  auto p = torch::zeros({2});
  std::vector<std::pair<std::string, at::Tensor>> params = {{"p", p}};
  dip::Ema ema(params, 0.999);
  p.fill_(1.0);
  ema.Update(params);  // decay min(0.999, 1/10) = 0.1
  CHECK(ema.State().at("p")[0].item<double>() == doctest::Approx(0.9));
  auto saved = ema.SwapInto(params);
  CHECK(p[0].item<double>() == doctest::Approx(0.9));
  dip::Ema::Restore(params, saved);
  CHECK(p[0].item<double>() == doctest::Approx(1.0));
}

TEST_CASE("train: hints come from the clip's joints with a 0/1 mask") {
  auto joints = torch::randn({64, 160, 22, 3});
  dip::HintSamplerOptions opt;
  auto hints = dip::SampleTrainingHints(joints, opt, at::detail::createCPUGenerator(1));
  REQUIRE(hints.mask.sizes() == torch::IntArrayRef({64, 160, 22}));
  CHECK(((hints.mask == 0) | (hints.mask == 1)).all().item<bool>());
  CHECK(torch::equal(hints.positions, joints * hints.mask.unsqueeze(-1)));
  // Every pattern shows up in 64 draws: empty, single joint, pelvis only, history.
  int empty = 0, single_joint = 0, history = 0;
  for (int i = 0; i < 64; ++i) {
    auto m = hints.mask[i];
    const auto joints_used = (m.sum(0) > 0).sum().item<int64_t>();
    if (m.sum().item<double>() == 0) ++empty;
    else if (joints_used == 1) ++single_joint;
    if (m.slice(0, 0, 10).sum().item<double>() == 10 * 22) ++history;
  }
  CHECK(single_joint > 5);
  CHECK(history > 5);
  CHECK(empty < 20);
  // Fixed patterns for evaluation.
  auto pelvis = dip::PatternMask(dip::HintPattern::kPelvisWaypoints, 160, 120, 20, opt);
  CHECK(pelvis.sum().item<double>() == 7);  // frames 0, 20, ..., 100 and 120
  CHECK(pelvis.select(1, dip::kPelvis).sum().item<double>() == 7);
  auto hist = dip::PatternMask(dip::HintPattern::kHistoryAndGoal, 160, 150, 0, opt);
  CHECK(hist.sum().item<double>() == 20 * 22);
  CHECK_THROWS_AS(dip::PatternMask(dip::HintPattern::kHistoryAndGoal, 160, 160, 0, opt), std::invalid_argument);
}

TEST_CASE("train: yaw augmentation rotates about the first pelvis position") {
  auto clips = dip::SyntheticClips(4, 160, 3);
  auto same = dip::RandomYaw(clips.poses, 0.0, at::detail::createCPUGenerator(0));
  CHECK(torch::equal(same, clips.poses));
  auto turned = dip::RandomYaw(clips.poses, M_PI, at::detail::createCPUGenerator(0));
  auto t0 = clips.poses.slice(2, 66, 69), t1 = turned.slice(2, 66, 69);
  // Heights and horizontal distances from the origin stay; the direction changes.
  CHECK(torch::allclose(t0.select(2, 2), t1.select(2, 2), 1e-5, 1e-5));
  CHECK(torch::allclose(t0.slice(2, 0, 2).norm(2, -1), t1.slice(2, 0, 2).norm(2, -1), 1e-4, 1e-4));
  CHECK((t0 - t1).abs().max().item<double>() > 0.05);
  CHECK(torch::equal(turned.slice(2, 3, 66), clips.poses.slice(2, 3, 66)));  // body-local joints untouched
}
