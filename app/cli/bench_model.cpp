// `dip bench model [SPEC...] [train] [batch=N] [threads=N]`: speed of the motion prior.
// SPEC is a weights file or an architecture "LxW[/F][+cn]" (layers x width, F frames per
// token, +cn with a ControlNet branch), randomly initialised. Reports forward and
// forward+backward-to-input at batch 1 and 8 on 1 and 2 threads, and the guided step of
// the implicit policy (one forward plus one forward+backward, batch 1, one thread).
// With `train`: one training step (AdamW, dropout on, batch 64 on 2 threads by default)
// on synthetic clips, the figure used to choose the model size.
#include <torch/torch.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli/bench_registry.h"
#include "dip/data/motion_dataset.h"
#include "dip/diffusion/noise_schedule.h"
#include "dip/model/motion_prior.h"
#include "dip/motion/features.h"
#include "dip/motion/pose_record.h"
#include "dip/train/adamw.h"
#include "dip/train/synthetic_clips.h"

namespace dipcli {
namespace {

constexpr double kGuidedStepBudgetMs = 30.0;

struct Spec {
  std::string label;
  std::unique_ptr<dip::MotionPrior> prior;
};

Spec MakeSpec(const std::string& text) {
  Spec s;
  s.label = text;
  if (std::filesystem::exists(text)) {
    s.prior = std::make_unique<dip::MotionPrior>(dip::MotionPrior::Load(text));
    s.label = std::filesystem::path(text).filename().string();
    return s;
  }
  std::smatch m;
  if (!std::regex_match(text, m, std::regex(R"((\d+)x(\d+)(?:/(\d+))?(\+cn)?)")))
    throw std::runtime_error("bench model: '" + text + "' is neither a weights file nor LxW[/F][+cn]");
  dip::ModelConfig c;
  c.layers = std::stoi(m[1]);
  c.width = std::stoi(m[2]);
  c.ff = 4 * c.width;
  if (m[3].matched) c.frames_per_token = std::stoi(m[3]);
  dip::FeatureNorm norm{torch::zeros({dip::kFeatureDim}), torch::ones({dip::kFeatureDim})};
  torch::manual_seed(0);
  s.prior = std::make_unique<dip::MotionPrior>(c, norm);
  if (m[4].matched) s.prior->AddControlNet();
  return s;
}

// The hints a synthesis sub-task gives: history frames in full, pelvis waypoints.
dip::JointHints SynthesisHints(int64_t b) {
  dip::JointHints h;
  h.positions = torch::randn({b, dip::kClipFrames, 22, 3});
  h.mask = torch::zeros({b, dip::kClipFrames, 22});
  h.mask.slice(1, 0, 10).fill_(1.0);
  h.mask.select(2, 0).slice(1, 10, dip::kClipFrames, 20).fill_(1.0);
  return h;
}

struct Row {
  std::string model;
  int64_t params = 0;
  int threads = 0, batch = 0;
  TimingStats forward, backward;
};

std::string Ms(const TimingStats& s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << s.median_ms << " (" << s.min_ms << "-" << s.max_ms << ")";
  return o.str();
}

void Latency(const Spec& spec, int repeats, std::vector<Row>* rows, std::vector<std::string>* notes) {
  auto& prior = *spec.prior;
  prior.SetTraining(false);
  prior.SetRequiresGrad(dip::PriorPart::kAll, false);
  const bool cn = prior.HasControlNet();
  for (int threads : {1, 2}) {
    torch::set_num_threads(threads);
    for (int64_t batch : {1, 8}) {
      auto x = torch::randn({batch, dip::kClipFrames, dip::kFeatureDim});
      auto t = torch::full({batch}, 500, torch::kLong);
      auto a = torch::zeros({batch}, torch::kLong);
      auto hints = SynthesisHints(batch);
      const dip::JointHints* h = cn ? &hints : nullptr;
      Row r{spec.label, prior.ParameterCount(dip::PriorPart::kAll), threads, static_cast<int>(batch), {}, {}};
      r.forward = TimeIt(repeats, [&] {
        torch::NoGradGuard g;
        prior.Predict(x, t, a, h);
      });
      r.backward = TimeIt(repeats, [&] {
        auto xi = x.clone().requires_grad_(true);
        prior.Predict(xi, t, a, h).square().sum().backward();
      });
      rows->push_back(r);
    }
  }
  // Guided step of the implicit policy: x0_hat(x_t) once, then x0_hat(mu_t) with gradients.
  torch::set_num_threads(1);
  auto x = torch::randn({1, dip::kClipFrames, dip::kFeatureDim});
  auto t = torch::full({1}, 500, torch::kLong);
  auto a = torch::zeros({1}, torch::kLong);
  auto hints = SynthesisHints(1);
  const dip::JointHints* h = cn ? &hints : nullptr;
  auto guided = TimeIt(repeats, [&] {
    {
      torch::NoGradGuard g;
      prior.Predict(x, t, a, h);
    }
    auto mu = x.clone().requires_grad_(true);
    prior.Predict(mu, t - 1, a, h).square().sum().backward();
  });
  std::ostringstream o;
  o << spec.label << ": guided step (1 forward + 1 forward+backward, batch 1, 1 thread"
    << (cn ? ", with ControlNet" : "") << "): " << Ms(guided) << " ms, budget " << kGuidedStepBudgetMs
    << " ms: " << (guided.median_ms <= kGuidedStepBudgetMs ? "fits" : "over");
  notes->push_back(o.str());
}

// One training step as dip train runs it: q_sample, forward with dropout, MSE, backward,
// clipping, AdamW.
void TrainStep(const Spec& spec, int batch, int threads, int repeats, std::vector<std::string>* notes) {
  auto& prior = *spec.prior;
  const bool cn = prior.HasControlNet();
  const auto part = cn ? dip::PriorPart::kControlNet : dip::PriorPart::kBase;
  prior.SetRequiresGrad(dip::PriorPart::kAll, false);
  prior.SetRequiresGrad(part, true);
  prior.SetTraining(true);
  torch::set_num_threads(threads);
  auto clips = dip::SyntheticClips(batch, dip::kClipFrames, 1);
  auto x0 = dip::PoseToFeatures(clips.poses);
  auto schedule = dip::CosineSchedule();
  auto hints = SynthesisHints(batch);
  dip::AdamW opt(prior.NamedParameters(part), {});
  auto stats = TimeIt(repeats, [&] {
    auto t = torch::randint(0, 1000, {batch}, torch::kLong);
    auto xt = dip::QSample(schedule, x0, t, torch::randn_like(x0));
    auto loss = torch::mse_loss(prior.Predict(xt, t, clips.labels, cn ? &hints : nullptr), x0);
    opt.ZeroGrad();
    loss.backward();
    opt.ClipGradNorm(1.0);
    opt.Step(1e-4);
  });
  prior.SetTraining(false);
  std::ostringstream o;
  o << spec.label << ": training step (" << (cn ? "ControlNet" : "base") << ", batch " << batch << ", "
    << threads << " threads, " << prior.ParameterCount(part) << " trained params): " << Ms(stats)
    << " ms; " << std::setprecision(3) << 3600.0 / (stats.median_ms / 1000.0) << " steps/hour";
  notes->push_back(o.str());
}

int RunModelBench(const BenchOptions& options) {
  std::vector<std::string> texts;
  bool train = false;
  int batch = 64, threads = 2;
  for (const auto& a : options.args) {
    if (a == "train") train = true;
    else if (a.rfind("batch=", 0) == 0) batch = std::stoi(a.substr(6));
    else if (a.rfind("threads=", 0) == 0) threads = std::stoi(a.substr(8));
    else texts.push_back(a);
  }
  if (texts.empty()) {
    const auto shipped = std::filesystem::path(dip::AssetDir()) / "models" / "motion_prior.safetensors";
    texts.push_back(std::filesystem::exists(shipped) ? shipped.string() : "6x128/2+cn");
  }
  std::vector<Row> rows;
  std::vector<std::string> notes;
  for (const auto& text : texts) {
    auto spec = MakeSpec(text);
    std::cerr << "bench model: " << spec.label << " (" << spec.prior->Config().Summary() << ")\n";
    if (train) TrainStep(spec, batch, threads, options.repeats, &notes);
    else Latency(spec, options.repeats, &rows, &notes);
  }
  std::ostringstream md;
  if (!rows.empty()) {
    md << "| model | params | threads | batch | forward ms | forward+backward to input ms |\n"
       << "|---|---|---|---|---|---|\n";
    for (const auto& r : rows)
      md << "| " << r.model << " | " << r.params << " | " << r.threads << " | " << r.batch << " | "
         << Ms(r.forward) << " | " << Ms(r.backward) << " |\n";
    md << "\n";
  }
  for (const auto& n : notes) md << "- " << n << "\n";
  md << "\nmedian (min-max) of " << options.repeats << " runs after one warm-up\n";
  std::cout << md.str();
  if (!options.markdown_out.empty()) {
    std::ofstream out(options.markdown_out, std::ios::app);
    if (!out) throw std::runtime_error(options.markdown_out + ": cannot open for appending");
    out << md.str();
  }
  return 0;
}

const BenchRegistrar kModelBench("model",
                                 "motion prior: forward / backward latency, guided step, training step",
                                 RunModelBench);

}  // namespace
}  // namespace dipcli
