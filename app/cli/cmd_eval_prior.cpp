// `dip eval-prior MODEL`: unguided samples of each action against held-out clips, and
// the ControlNet's hint error (see dip/train/prior_evaluation.h).
#include <CLI/CLI.hpp>
#include <torch/torch.h>

#include <fstream>
#include <iostream>
#include <memory>

#include "app/cli/command_registry.h"
#include "dip/data/motion_dataset.h"
#include "dip/model/motion_prior.h"
#include "dip/train/prior_evaluation.h"
#include "dip/train/synthetic_clips.h"

namespace dipcli {
namespace {

struct EvalArgs {
  std::string model;
  std::string data_dir;
  std::string json_out;
  std::string markdown_out;
  int synthetic = 0;
  int threads = 2;
  dip::EvalOptions eval;
};

int RunEval(const EvalArgs& a) {
  torch::set_num_threads(a.threads);
  auto prior = dip::MotionPrior::Load(a.model);
  dip::ClipSet heldout;
  if (a.synthetic > 0) {
    heldout = dip::SyntheticClips(a.synthetic, prior.Config().frames, 99);
    std::cerr << "dip eval-prior: SYNTHETIC held-out clips (a smoke test of the command)\n";
  } else {
    dip::ClipOptions opt;
    opt.split = dip::Split::kValidation;
    heldout = dip::LoadClips(a.data_dir.empty() ? dip::DefaultDatasetDir() : a.data_dir, opt);
  }
  std::cerr << "dip eval-prior: " << a.model << " (" << prior.Config().Summary() << "), "
            << heldout.Size() << " held-out clips, " << a.eval.samples_per_action << " samples per action, "
            << a.eval.steps << " steps\n";
  const auto report = dip::EvaluatePrior(prior, heldout, a.eval);
  const auto md = dip::ReportMarkdown(report);
  std::cout << md;
  if (!a.markdown_out.empty()) {
    std::ofstream out(a.markdown_out, std::ios::app);
    if (!out) throw std::runtime_error(a.markdown_out + ": cannot open for appending");
    out << md;
  }
  if (!a.json_out.empty()) {
    std::ofstream out(a.json_out);
    if (!out) throw std::runtime_error(a.json_out + ": cannot open for writing");
    out << dip::ReportJson(report).dump(2) << "\n";
  }
  return 0;
}

const CommandRegistrar kEvalPrior(
    "eval-prior", "Sample the motion prior unguided and compare with held-out clips (skating, jerk, ...)",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<EvalArgs>();
      sub.add_option("model", a->model, "Weights file")->required();
      sub.add_option("--data", a->data_dir, "Prepared dataset directory (default: assets/data)");
      sub.add_option("--samples", a->eval.samples_per_action, "Samples per action")->capture_default_str()
          ->check(CLI::PositiveNumber);
      sub.add_option("--steps", a->eval.steps, "Sampling steps (respaced)")->capture_default_str()
          ->check(CLI::Range(1, 1000));
      sub.add_option("--batch", a->eval.batch, "Sampling batch")->capture_default_str()->check(CLI::PositiveNumber);
      sub.add_option("--hint-clips", a->eval.hint_clips, "Held-out clips for the ControlNet hint error")
          ->capture_default_str();
      sub.add_option("--seed", a->eval.seed, "Random seed")->capture_default_str();
      sub.add_option("--threads", a->threads, "Torch threads")->capture_default_str()->check(CLI::PositiveNumber);
      sub.add_option("--json", a->json_out, "Write the full report as JSON");
      sub.add_option("--markdown", a->markdown_out, "Append the tables to this file");
      sub.add_option("--synthetic", a->synthetic, "Use N synthetic clips as held-out data (smoke test)");
      return [a]() { return RunEval(*a); };
    });

}  // namespace
}  // namespace dipcli
