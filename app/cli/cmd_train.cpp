// `dip train [--controlnet]`: trains the motion prior on the prepared dataset (CPU).
#include <CLI/CLI.hpp>
#include <torch/torch.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/cli/command_registry.h"
#include "dip/data/motion_dataset.h"
#include "dip/motion/action.h"
#include "dip/train/synthetic_clips.h"
#include "dip/train/trainer.h"

namespace dipcli {
namespace {

namespace fs = std::filesystem;

struct TrainArgs {
  dip::TrainOptions train;
  std::string data_dir;
  bool fresh = false;
  bool no_mirror = false;
  std::vector<double> speeds = {0.9, 1.0, 1.1};
  int synthetic = 0;
  double lr = -1;
};

std::string Clock(double minutes) {
  const int total = static_cast<int>(minutes * 60.0 + 0.5);
  std::ostringstream o;
  o << total / 3600 << ":" << std::setw(2) << std::setfill('0') << (total / 60) % 60 << ":" << std::setw(2)
    << std::setfill('0') << total % 60;
  return o.str();
}

// A one-line progress bar on a terminal; a line every 50 steps otherwise (logs).
class ProgressBar {
 public:
  void Show(const dip::TrainProgress& p) {
    if (!tty_ && p.step % 50 != 0 && !p.checkpointed) return;
    const double done = p.max_steps > 0 ? static_cast<double>(p.step) / p.max_steps
                                        : p.minutes / std::max(p.minutes + p.eta_minutes, 1e-9);
    const int width = 24, filled = static_cast<int>(std::min(1.0, done) * width);
    std::ostringstream o;
    o << "[" << std::string(filled, '#') << std::string(width - filled, '.') << "] step " << p.step;
    if (p.max_steps > 0) o << "/" << p.max_steps;
    o << std::fixed << std::setprecision(4) << "  loss " << p.loss;
    if (p.val_loss >= 0) o << "  val " << p.val_loss;
    o << std::setprecision(2) << "  " << p.step_seconds << " s/step  elapsed " << Clock(p.minutes) << "  ETA "
      << Clock(p.eta_minutes) << (p.checkpointed ? "  [checkpoint]" : "");
    std::cerr << (tty_ ? "\r" : "") << o.str() << (tty_ ? "\033[K" : "\n") << std::flush;
  }
  void Finish() {
    if (tty_) std::cerr << "\n";
  }

 private:
  bool tty_ = isatty(fileno(stderr)) != 0;
};

nlohmann::json Counts(const dip::ClipSet& set) {
  nlohmann::json j = nlohmann::json::object();
  for (int a = 0; a < dip::kNumActions; ++a) {
    const int64_t n = set.Size() ? set.labels.eq(a).sum().item<int64_t>() : 0;
    j[std::string(dip::ActionName(static_cast<dip::Action>(a)))] = n;
  }
  return j;
}

int RunTrain(TrainArgs& args) {
  auto& o = args.train;
  const auto models = fs::path(dip::AssetDir()) / "models";
  if (o.out.empty())
    o.out = (models / (o.controlnet ? "motion_prior.safetensors" : "motion_prior_base.safetensors")).string();
  if (o.controlnet && o.base_model.empty()) o.base_model = (models / "motion_prior_base.safetensors").string();
  if (o.checkpoint.empty())
    o.checkpoint = (fs::path(o.out).parent_path() / "checkpoints" /
                    (fs::path(o.out).stem().string() + ".ckpt.safetensors")).string();
  o.resume = !args.fresh;
  o.lr = args.lr > 0 ? args.lr : (o.controlnet ? 1e-4 : 2e-4);
  if (!fs::path(o.out).parent_path().empty()) fs::create_directories(fs::path(o.out).parent_path());
  fs::create_directories(fs::path(o.checkpoint).parent_path());

  dip::ClipSet train, val;
  if (args.synthetic > 0) {
    train = dip::SyntheticClips(args.synthetic, o.model.frames, o.seed + 1);
    val = dip::SyntheticClips(std::max(8, args.synthetic / 8), o.model.frames, o.seed + 2);
    std::cerr << "dip train: SYNTHETIC clips (smoke run; never ship these weights)\n";
  } else {
    const std::string dir = args.data_dir.empty() ? dip::DefaultDatasetDir() : args.data_dir;
    dip::ClipOptions copt;
    copt.mirror = !args.no_mirror;
    copt.speeds = args.speeds;
    train = dip::LoadClips(dir, copt);
    dip::ClipOptions vopt;
    vopt.split = dip::Split::kValidation;
    try {
      val = dip::LoadClips(dir, vopt);
    } catch (const std::runtime_error& e) {
      std::cerr << "dip train: warning: no validation clips (" << e.what() << ")\n";
    }
    o.data_info = {{"dataset", dir}, {"mirror", copt.mirror}, {"speeds", copt.speeds}};
  }
  o.data_info["train_clips"] = train.Size();
  o.data_info["validation_clips"] = val.Size();
  o.data_info["train_actions"] = Counts(train);
  o.data_info["validation_actions"] = Counts(val);
  o.data_info["synthetic"] = args.synthetic > 0;
  std::cerr << "dip train: " << (o.controlnet ? "ControlNet" : "base") << " stage, " << train.Size()
            << " training clips " << Counts(train).dump() << ", " << val.Size() << " validation clips\n";
  const auto train_counts = Counts(train);
  for (const auto& [action, n] : train_counts.items())
    if (n.get<int64_t>() == 0)
      std::cerr << "dip train: note: no '" << action << "' clips; that action relies on ControlNet hints and goal poses\n";
  std::cerr << "dip train: weights -> " << o.out << "\ndip train: checkpoint -> " << o.checkpoint
            << (o.resume && fs::exists(o.checkpoint) ? " (resuming)" : "") << "\n";

  ProgressBar bar;
  o.on_progress = [&](const dip::TrainProgress& p) { bar.Show(p); };
  const auto r = dip::TrainPrior(o, train, val);
  bar.Finish();
  std::cout << "steps " << r.steps << ", " << std::fixed << std::setprecision(1) << r.minutes << " min this run, "
            << r.total_minutes << " min in all, train loss " << std::setprecision(4) << r.train_loss
            << ", validation loss " << r.val_loss << "\n" << r.stop_reason << "\n";
  if (r.nan_stop) {
    std::cerr << "dip train: stopped on a non-finite loss; kept " << o.checkpoint << "\n";
    return 2;
  }
  std::cout << "wrote " << o.out << "\n";
  return 0;
}

const CommandRegistrar kTrain(
    "train", "Train the motion prior (base, or --controlnet) on the CPU; resumes from its checkpoint",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<TrainArgs>();
      auto& o = a->train;
      sub.add_flag("--controlnet", o.controlnet, "Train the ControlNet branch of --base (base frozen)");
      sub.add_option("--data", a->data_dir, "Prepared dataset directory (default: assets/data)");
      sub.add_option("--out", o.out, "Weights file (default: assets/models/motion_prior[_base].safetensors)");
      sub.add_option("--base", o.base_model, "Trained base weights for --controlnet");
      sub.add_option("--checkpoint", o.checkpoint, "Training state file (default: next to --out in checkpoints/)");
      sub.add_flag("--fresh", a->fresh, "Start over instead of resuming from the checkpoint");
      sub.add_option("--layers", o.model.layers, "Encoder layers")->capture_default_str();
      sub.add_option("--width", o.model.width, "Model width")->capture_default_str();
      sub.add_option("--ff", o.model.ff, "Feed-forward width")->capture_default_str();
      sub.add_option("--heads", o.model.heads, "Attention heads")->capture_default_str();
      sub.add_option("--frames-per-token", o.model.frames_per_token, "Frames per token (2: the network runs at 20 Hz)")
          ->capture_default_str();
      sub.add_option("--dropout", o.model.dropout, "Dropout")->capture_default_str();
      sub.add_option("--cond-dropout", o.model.cond_dropout, "Probability of the null action")->capture_default_str();
      sub.add_option("--batch", o.batch, "Batch size")->capture_default_str()->check(CLI::PositiveNumber);
      sub.add_option("--lr", a->lr, "Learning rate (default 2e-4 base, 1e-4 ControlNet)");
      sub.add_option("--weight-decay", o.weight_decay, "AdamW weight decay")->capture_default_str();
      sub.add_option("--warmup", o.warmup_steps, "Learning-rate warm-up steps")->capture_default_str();
      sub.add_option("--ema", o.ema_decay, "EMA decay of the shipped weights")->capture_default_str();
      sub.add_option("--velocity-loss", o.velocity_loss, "Weight of the frame-difference loss")->capture_default_str();
      sub.add_option("--yaw-degrees", o.max_yaw_degrees, "Random yaw augmentation, +- degrees")->capture_default_str();
      sub.add_flag("--no-mirror", a->no_mirror, "No left/right mirror augmentation");
      sub.add_option("--speeds", a->speeds, "Speed augmentation factors")->delimiter(',')->capture_default_str();
      sub.add_option("--max-minutes", o.max_minutes, "Wall-clock budget of this run")->capture_default_str();
      sub.add_option("--max-steps", o.max_steps, "Total step limit (0: none)")->capture_default_str();
      sub.add_option("--checkpoint-minutes", o.checkpoint_minutes, "Minutes between checkpoints")->capture_default_str();
      sub.add_option("--validate-every", o.validate_every, "Steps between validation losses")->capture_default_str();
      sub.add_option("--validation-batches", o.validation_batches, "Batches per validation")->capture_default_str();
      sub.add_option("--seed", o.seed, "Random seed")->capture_default_str();
      sub.add_option("--threads", o.threads, "Torch threads")->capture_default_str()->check(CLI::PositiveNumber);
      sub.add_option("--synthetic", a->synthetic, "Smoke run on N synthetic clips instead of the dataset");
      return [a]() { return RunTrain(*a); };
    });

}  // namespace
}  // namespace dipcli
