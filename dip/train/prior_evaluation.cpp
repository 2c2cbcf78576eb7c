#include "dip/train/prior_evaluation.h"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <chrono>
#include <iomanip>
#include <sstream>

#include "dip/model/prior_sampling.h"
#include "dip/train/hint_sampler.h"

namespace dip {
namespace {

at::Tensor PelvisHeights(const at::Tensor& poses) {
  auto g = MeasureClips(poses);
  return g.joints.select(2, 0).select(-1, 2) - g.floor.view({-1, 1});
}

at::Tensor SampleMany(const MotionPrior& prior, Action action, const EvalOptions& o, at::Generator& gen) {
  std::vector<at::Tensor> out;
  for (int done = 0; done < o.samples_per_action; done += o.batch) {
    const int b = std::min(o.batch, o.samples_per_action - done);
    SampleRequest r;
    r.action = torch::full({b}, static_cast<int64_t>(action), torch::kLong);
    r.steps = o.steps;
    r.generator = gen;
    out.push_back(SampleMotion(prior, r));
  }
  return torch::cat(out, 0);
}

HintEval HintError(const MotionPrior& prior, const ClipSet& clips, const at::Tensor& idx, const std::string& name,
                   const at::Tensor& masks, const EvalOptions& o, at::Generator& gen) {
  HintEval h;
  h.pattern = name;
  h.clips = static_cast<int>(idx.size(0));
  std::vector<at::Tensor> errors;
  for (int64_t s = 0; s < idx.size(0); s += o.batch) {
    auto part = idx.slice(0, s, std::min<int64_t>(s + o.batch, idx.size(0)));
    auto poses = clips.poses.index_select(0, part);
    auto joints = ClipJoints(poses);
    JointHints hints;
    hints.mask = masks.index_select(0, torch::arange(s, s + part.size(0), torch::kLong));
    hints.positions = joints * hints.mask.unsqueeze(-1);
    SampleRequest r;
    r.action = clips.labels.index_select(0, part);
    r.hints = &hints;
    r.steps = o.steps;
    r.generator = gen;
    auto sampled = ClipJoints(SampleMotion(prior, r));
    auto err = (sampled - joints).norm(2, -1);  // [B, S, 22]
    errors.push_back(err.masked_select(hints.mask > 0));
  }
  auto all = torch::cat(errors).to(torch::kFloat64);
  if (all.numel() > 0) {
    h.mean_error = all.mean().item<double>();
    auto sorted = std::get<0>(all.sort());
    h.p95_error = sorted[static_cast<int64_t>(0.95 * (sorted.size(0) - 1))].item<double>();
  }
  return h;
}

std::string Num(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

}  // namespace

EvalReport EvaluatePrior(const MotionPrior& prior, const ClipSet& heldout, const EvalOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  EvalReport report;
  report.steps = o.steps;
  at::Generator gen = at::detail::createCPUGenerator(o.seed);
  for (int a = 0; a < kNumActions; ++a) {
    ActionEval e;
    e.action = static_cast<Action>(a);
    at::Tensor data;
    if (heldout.Size() > 0) {
      auto idx = heldout.labels.eq(a).nonzero().reshape({-1});
      e.data_clips = static_cast<int>(idx.size(0));
      if (e.data_clips > 0) data = heldout.poses.index_select(0, idx);
    }
    auto samples = SampleMany(prior, e.action, o, gen);
    e.samples = ComputeMotionStats(samples, e.action);
    if (e.data_clips > 0) {
      e.data = ComputeMotionStats(data, e.action);
      e.pelvis_height_w1 = Wasserstein1(PelvisHeights(samples), PelvisHeights(data));
    }
    report.actions.push_back(e);
  }
  if (prior.HasControlNet() && o.hint_clips > 0 && heldout.Size() > 0) {
    auto order = torch::randperm(heldout.Size(), gen, torch::kLong);
    auto idx = order.slice(0, 0, std::min<int64_t>(o.hint_clips, heldout.Size()));
    const int64_t n = idx.size(0);
    const int frames = static_cast<int>(heldout.poses.size(1));
    HintSamplerOptions hs;
    auto pelvis = PatternMask(HintPattern::kPelvisWaypoints, frames, frames - 10, 20, hs);
    auto history = PatternMask(HintPattern::kHistoryAndGoal, frames, frames - 20, 0, hs);
    report.hints.push_back(HintError(prior, heldout, idx, "pelvis waypoints", pelvis.expand({n, -1, -1}), o, gen));
    report.hints.push_back(HintError(prior, heldout, idx, "history + goal pose", history.expand({n, -1, -1}), o, gen));
    HintSamplerOptions random_joint;
    random_joint.p_none = random_joint.p_pelvis = random_joint.p_history_goal = 0;
    random_joint.p_random_joint = 1;
    auto rj = SampleTrainingHints(torch::zeros({n, frames, 22, 3}), random_joint, gen).mask;
    report.hints.push_back(HintError(prior, heldout, idx, "random joint", rj, o, gen));
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

std::string ReportMarkdown(const EvalReport& r) {
  std::ostringstream md;
  md << "| action | held-out clips | samples | skating ratio (samples / data) | jerk m/s^3 | pelvis height m "
        "| pelvis W1 m | penetration frames | root speed m/s | diversity m | fidelity |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& e : r.actions) {
    const bool d = e.data_clips > 0;
    auto pair = [&](double s, double dv, int digits) {
      return Num(s, digits) + " / " + (d ? Num(dv, digits) : std::string("-"));
    };
    md << "| " << ActionName(e.action) << " | " << e.data_clips << " | " << e.samples.clips << " | "
       << pair(e.samples.skating_ratio, e.data.skating_ratio, 3) << " | "
       << pair(e.samples.mean_jerk, e.data.mean_jerk, 1) << " | "
       << pair(e.samples.pelvis_height_mean, e.data.pelvis_height_mean, 2) << " (sd "
       << Num(e.samples.pelvis_height_std, 2) << ") | " << (d ? Num(e.pelvis_height_w1, 3) : "-") << " | "
       << pair(e.samples.penetration_frames, e.data.penetration_frames, 3) << " | "
       << pair(e.samples.root_speed, e.data.root_speed, 2) << " | " << pair(e.samples.diversity, e.data.diversity, 3)
       << " | " << pair(e.samples.fidelity, e.data.fidelity, 2) << " |\n";
  }
  md << "\n| target | action | value | pass |\n|---|---|---|---|\n";
  for (const auto& e : r.actions) {
    const std::string a(ActionName(e.action));
    if (e.data_clips == 0) {
      md << "| (no held-out " << a << " clips: not judged) | " << a << " | - | - |\n";
      continue;
    }
    auto ratio = [](double s, double d) { return d > 0 ? s / d : (s > 0 ? 1e9 : 1.0); };
    const double sk = ratio(e.samples.skating_ratio, e.data.skating_ratio);
    const double jk = ratio(e.samples.mean_jerk, e.data.mean_jerk);
    md << "| skating within 1.5x of data | " << a << " | " << Num(sk, 2) << "x | " << (sk <= 1.5 ? "yes" : "no") << " |\n"
       << "| jerk within 1.5x of data | " << a << " | " << Num(jk, 2) << "x | " << (jk <= 1.5 ? "yes" : "no") << " |\n"
       << "| action fidelity >= 90% | " << a << " | " << Num(100 * e.samples.fidelity, 0) << "% | "
       << (e.samples.fidelity >= 0.9 ? "yes" : "no") << " |\n"
       << "| diversity > 0 | " << a << " | " << Num(e.samples.diversity, 3) << " m | "
       << (e.samples.diversity > 0 ? "yes" : "no") << " |\n";
  }
  for (const auto& h : r.hints)
    md << "| hint error < 5 cm (" << h.pattern << ", " << h.clips << " clips) | all | "
       << Num(100 * h.mean_error, 1) << " cm (p95 " << Num(100 * h.p95_error, 1) << ") | "
       << (h.mean_error < 0.05 ? "yes" : "no") << " |\n";
  md << "\n" << r.steps << " sampling steps, " << Num(r.seconds, 0) << " s\n";
  return md.str();
}

nlohmann::json ReportJson(const EvalReport& r) {
  auto stats = [](const MotionStats& s) {
    return nlohmann::json{{"clips", s.clips},
                          {"skating_ratio", s.skating_ratio},
                          {"mean_jerk", s.mean_jerk},
                          {"pelvis_height_mean", s.pelvis_height_mean},
                          {"pelvis_height_std", s.pelvis_height_std},
                          {"pelvis_height_quantiles", s.pelvis_height_quantiles},
                          {"penetration_depth", s.penetration_depth},
                          {"penetration_frames", s.penetration_frames},
                          {"root_speed", s.root_speed},
                          {"diversity", s.diversity},
                          {"fidelity", s.fidelity}};
  };
  nlohmann::json j = {{"steps", r.steps}, {"seconds", r.seconds}, {"actions", nlohmann::json::array()},
                      {"hints", nlohmann::json::array()}};
  for (const auto& e : r.actions)
    j["actions"].push_back({{"action", std::string(ActionName(e.action))},
                            {"data_clips", e.data_clips},
                            {"samples", stats(e.samples)},
                            {"data", stats(e.data)},
                            {"pelvis_height_w1", e.pelvis_height_w1}});
  for (const auto& h : r.hints)
    j["hints"].push_back({{"pattern", h.pattern}, {"clips", h.clips}, {"mean_error", h.mean_error},
                          {"p95_error", h.p95_error}});
  return j;
}

}  // namespace dip
