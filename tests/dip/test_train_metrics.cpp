// The statistics of dip eval-prior on clips with known answers, and the evaluation run
// on a tiny random model.
#include "tests/torch_doctest.h"

#include <ATen/CPUGeneratorImpl.h>

#include <cmath>

#include "dip/body/skeleton.h"
#include "dip/math/rotations.h"
#include "dip/model/motion_prior.h"
#include "dip/model/prior_sampling.h"
#include "dip/motion/canonical.h"
#include "dip/motion/features.h"
#include "dip/motion/pose_record.h"
#include "dip/train/prior_evaluation.h"
#include "dip/train/prior_metrics.h"
#include "dip/train/synthetic_clips.h"

namespace {

// A rigid body in the rest pose standing upright, translated by trans [S, 3] (world).
torch::Tensor RigidClip(const torch::Tensor& trans, const torch::Tensor& orient_matrix) {
  const int64_t s = trans.size(0);
  auto pose = torch::zeros({s, 69}, torch::kFloat64);
  pose.slice(1, 0, 3) = dip::MatrixToAxisAngle(orient_matrix).expand({s, 3});
  pose.slice(1, 66, 69) = trans;
  return pose.to(torch::kFloat32);
}

torch::Tensor Upright() {
  const auto up = dip::BodyToWorldUpright();
  return torch::tensor(std::vector<double>(up.begin(), up.end()), torch::kFloat64).reshape({3, 3});
}

}  // namespace

TEST_CASE("metrics: a body sliding on the floor skates, one standing still does not") {
  const int s = 160;
  auto h = dip::RestPelvisHeight();
  auto t = torch::arange(s, torch::kFloat64);
  auto still = torch::zeros({s, 3}, torch::kFloat64);
  still.select(1, 2).fill_(h);
  auto slide = still.clone();
  slide.select(1, 1) = t * 0.04;  // 4 cm a frame = 1.6 m/s
  auto poses = torch::stack({RigidClip(still, Upright()), RigidClip(slide, Upright())});
  auto still_stats = dip::ComputeMotionStats(poses.slice(0, 0, 1), dip::Action::kLocomotion);
  auto slide_stats = dip::ComputeMotionStats(poses.slice(0, 1, 2), dip::Action::kLocomotion);
  CHECK(still_stats.skating_ratio == 0.0);
  CHECK(slide_stats.skating_ratio == doctest::Approx(1.0));
  CHECK(still_stats.mean_jerk == doctest::Approx(0.0).epsilon(1e-6));
  CHECK(slide_stats.root_speed == doctest::Approx(1.6).epsilon(1e-3));
  CHECK(std::abs(still_stats.pelvis_height_mean - h) < 0.03);
  CHECK(still_stats.penetration_frames == 0.0);
  CHECK(still_stats.fidelity == 0.0);  // standing still is not locomotion
  CHECK(slide_stats.fidelity == 1.0);
  auto both = dip::ComputeMotionStats(poses, dip::Action::kLocomotion);
  CHECK(both.diversity > 1.0);  // the sliding body ends 6 m away
}

TEST_CASE("metrics: sinking through the floor, sitting and lying are detected") {
  const int s = 160;
  const double h = dip::RestPelvisHeight();
  auto t = torch::arange(s, torch::kFloat64) / (s - 1);
  // Sinks 20 cm over the clip.
  auto sink = torch::zeros({s, 3}, torch::kFloat64);
  sink.select(1, 2) = h - 0.2 * t;
  auto sink_stats = dip::ComputeMotionStats(RigidClip(sink, Upright()).unsqueeze(0), dip::Action::kLocomotion);
  CHECK(sink_stats.penetration_frames > 0.8);
  CHECK(sink_stats.penetration_depth == doctest::Approx(0.1).epsilon(0.05));
  // "Sit": the pelvis lowers to 0.5 m above the floor (a rigid body, so the feet sink too:
  // only the pelvis height criterion is tested here).
  auto sit = torch::zeros({s, 3}, torch::kFloat64);
  sit.select(1, 2) = h - (h - 0.5) * t;
  auto sit_joints = dip::ClipJoints(RigidClip(sit, Upright()).unsqueeze(0));
  auto floor = torch::zeros({1});
  CHECK(dip::ActionFidelity(sit_joints, floor, dip::Action::kSit).item<bool>());
  auto stand = torch::zeros({s, 3}, torch::kFloat64);
  stand.select(1, 2).fill_(h);
  CHECK_FALSE(dip::ActionFidelity(dip::ClipJoints(RigidClip(stand, Upright()).unsqueeze(0)), floor,
                                  dip::Action::kSit).item<bool>());
  // Lying: the body rotated 90 degrees about the world x axis.
  auto lie_rot = dip::AxisAngleToMatrix(torch::tensor({M_PI / 2, 0.0, 0.0}, torch::kFloat64));
  auto lie = torch::zeros({s, 3}, torch::kFloat64);
  lie.select(1, 2).fill_(0.15);
  auto lie_joints = dip::ClipJoints(RigidClip(lie, torch::matmul(lie_rot, Upright())).unsqueeze(0));
  CHECK(dip::ActionFidelity(lie_joints, floor, dip::Action::kLie).item<bool>());
  auto stand_joints = dip::ClipJoints(RigidClip(lie, Upright()).unsqueeze(0));
  CHECK_FALSE(dip::ActionFidelity(stand_joints, floor, dip::Action::kLie).item<bool>());
}

TEST_CASE("metrics: Wasserstein-1 of shifted samples is the shift") {
  auto a = torch::randn({1000});
  CHECK(dip::Wasserstein1(a, a + 0.3) == doctest::Approx(0.3).epsilon(1e-6));
  CHECK(dip::Wasserstein1(a, a) == 0.0);
}

TEST_CASE("metrics: eval-prior runs on a tiny random model with a ControlNet") {
  dip::ModelConfig c;
  c.layers = 1;
  c.width = 16;
  c.ff = 32;
  c.heads = 2;
  c.frames_per_token = 2;
  auto clips = dip::SyntheticClips(6, 160, 8);
  torch::manual_seed(0);
  dip::FeatureNorm norm = dip::FeatureNorm::Fit(dip::PoseToFeatures(clips.poses));
  dip::MotionPrior prior(c, norm);
  prior.AddControlNet();
  dip::EvalOptions o;
  o.samples_per_action = 3;
  o.steps = 5;
  o.batch = 2;
  o.hint_clips = 2;
  auto report = dip::EvaluatePrior(prior, clips, o);
  REQUIRE(report.actions.size() == 3);
  for (const auto& e : report.actions) {
    CHECK(e.samples.clips == 3);
    CHECK(e.data_clips == 2);  // synthetic labels cycle over the actions
    CHECK(std::isfinite(e.samples.mean_jerk));
    CHECK(e.samples.diversity > 0);
  }
  REQUIRE(report.hints.size() == 3);
  for (const auto& h : report.hints) {
    CHECK(h.clips == 2);
    CHECK(h.mean_error > 0);  // an untrained branch does not follow the hints
  }
  auto md = dip::ReportMarkdown(report);
  CHECK(md.find("skating within 1.5x") != std::string::npos);
  CHECK(dip::ReportJson(report)["actions"].size() == 3);
  // Sampling is reproducible with a seeded generator.
  dip::SampleRequest r;
  r.action = torch::tensor({0, 2}, torch::kLong);
  r.steps = 4;
  r.generator = at::detail::createCPUGenerator(5);
  auto first = dip::SampleMotion(prior, r);
  r.generator = at::detail::createCPUGenerator(5);
  CHECK(torch::equal(first, dip::SampleMotion(prior, r)));
  CHECK(first.sizes() == torch::IntArrayRef({2, 160, 69}));
}
