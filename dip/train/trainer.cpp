#include "dip/train/trainer.h"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "dip/body/forward_kinematics.h"
#include "dip/diffusion/noise_schedule.h"
#include "dip/model/motion_prior.h"
#include "dip/motion/features.h"
#include "dip/train/adamw.h"
#include "dip/train/augment.h"
#include "dip/train/checkpoint.h"
#include "dip/train/ema.h"

namespace dip {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;

double MinutesSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count() / 60.0;
}

class Trainer {
 public:
  Trainer(const TrainOptions& options, const ClipSet& train, const ClipSet& validation)
      : o_(options), train_(train), val_(validation), rest_(SkeletonRestJoints()) {}

  TrainResult Run();

 private:
  void Start();
  at::Tensor Loss(const at::Tensor& poses, const at::Tensor& labels, at::Generator& gen, bool training);
  double Validate();
  void Save();
  nlohmann::json Summary() const;
  PriorPart Trained() const { return o_.controlnet ? PriorPart::kControlNet : PriorPart::kBase; }

  TrainOptions o_;
  const ClipSet& train_;
  const ClipSet& val_;
  at::Tensor rest_;
  std::unique_ptr<MotionPrior> prior_;
  std::unique_ptr<AdamW> opt_;
  std::unique_ptr<Ema> ema_;
  Schedule schedule_;
  at::Generator gen_;
  int64_t step_ = 0;
  double earlier_minutes_ = 0;  // from resumed runs
  double loss_mean_ = 0;
  double val_loss_ = -1;
  nlohmann::json val_history_ = nlohmann::json::array();
  nlohmann::json base_info_ = nlohmann::json::object();
  Clock::time_point start_;
};

void Trainer::Start() {
  if (train_.Size() == 0) throw std::runtime_error("training: no training clips");
  gen_ = at::detail::createCPUGenerator(o_.seed);
  const bool resume = o_.resume && !o_.checkpoint.empty() && std::filesystem::exists(o_.checkpoint);
  if (resume) {
    CheckpointData data;
    prior_ = std::make_unique<MotionPrior>(LoadCheckpoint(o_.checkpoint, &data));
    const auto& st = data.state;
    if (st.value("controlnet", false) != o_.controlnet)
      throw std::runtime_error(o_.checkpoint + ": checkpoint is of the " +
                               std::string(o_.controlnet ? "base" : "ControlNet") + " stage, not this one");
    step_ = st.value("step", int64_t{0});
    earlier_minutes_ = st.value("total_minutes", 0.0);
    loss_mean_ = st.value("loss_mean", 0.0);
    val_loss_ = st.value("val_loss", -1.0);
    val_history_ = st.value("val_history", nlohmann::json::array());
    base_info_ = st.value("base", nlohmann::json::object());
    prior_->SetRequiresGrad(PriorPart::kAll, false);
    prior_->SetRequiresGrad(Trained(), true);
    opt_ = std::make_unique<AdamW>(prior_->NamedParameters(Trained()), AdamWOptions{o_.lr, 0.9, 0.999, 1e-8, o_.weight_decay});
    ema_ = std::make_unique<Ema>(prior_->NamedParameters(Trained()), o_.ema_decay);
    try {
      opt_->LoadState(data.optimizer, st.value("optimizer_steps", step_));
      ema_->LoadState(data.ema, st.value("ema_updates", step_));
    } catch (const std::exception& e) {
      throw std::runtime_error(o_.checkpoint + ": " + e.what());
    }
    gen_.set_state(data.train_rng);
    at::Generator default_gen = at::detail::getDefaultCPUGenerator();  // shares the generator
    default_gen.set_state(data.default_rng);
  } else {
    torch::manual_seed(o_.seed);
    if (o_.controlnet) {
      if (o_.base_model.empty()) throw std::runtime_error("training the ControlNet needs a trained base model");
      prior_ = std::make_unique<MotionPrior>(MotionPrior::Load(o_.base_model));
      if (prior_->HasControlNet())
        throw std::runtime_error(o_.base_model + ": already has a ControlNet branch");
      base_info_ = prior_->TrainingInfo();
      prior_->AddControlNet();
    } else {
      torch::NoGradGuard no_grad;
      auto norm = FeatureNorm::Fit(PoseToFeatures(train_.poses));
      prior_ = std::make_unique<MotionPrior>(o_.model, norm);
    }
    prior_->SetRequiresGrad(PriorPart::kAll, false);
    prior_->SetRequiresGrad(Trained(), true);
    opt_ = std::make_unique<AdamW>(prior_->NamedParameters(Trained()), AdamWOptions{o_.lr, 0.9, 0.999, 1e-8, o_.weight_decay});
    ema_ = std::make_unique<Ema>(prior_->NamedParameters(Trained()), o_.ema_decay);
  }
  schedule_ = CosineSchedule(prior_->Config().diffusion_steps);
}

at::Tensor Trainer::Loss(const at::Tensor& poses_in, const at::Tensor& labels, at::Generator& gen, bool training) {
  const auto& cfg = prior_->Config();
  const int64_t b = poses_in.size(0);
  auto poses = training ? RandomYaw(poses_in, o_.max_yaw_degrees * kPi / 180.0, gen) : poses_in;
  at::Tensor x0, hints_pos;
  {
    torch::NoGradGuard no_grad;
    x0 = prior_->Norm().Normalize(PoseToFeatures(poses));
    if (o_.controlnet) hints_pos = ForwardKinematics(poses, rest_).joints;
  }
  auto action = labels;
  if (training && cfg.cond_dropout > 0)  // condition dropout: the null action
    action = torch::where(torch::rand({b}, gen) < cfg.cond_dropout, torch::full_like(labels, -1), labels);
  auto t = torch::randint(0, schedule_.Steps(), {b}, gen, torch::kLong);
  auto noise = torch::randn(x0.sizes(), gen, x0.options());
  auto x_t = QSample(schedule_, x0, t, noise);
  JointHints hints;
  if (o_.controlnet) hints = SampleTrainingHints(hints_pos, o_.hints, gen);
  auto x0_hat = prior_->Predict(x_t, ModelTimesteps(schedule_, t), action, o_.controlnet ? &hints : nullptr);
  auto loss = torch::mse_loss(x0_hat, x0);  // x0 prediction (eq. 2)
  if (training && o_.velocity_loss > 0) {
    auto vel = [](const at::Tensor& x) { return x.slice(1, 1) - x.slice(1, 0, -1); };
    loss = loss + o_.velocity_loss * torch::mse_loss(vel(x0_hat), vel(x0));
  }
  return loss;
}

double Trainer::Validate() {
  if (val_.Size() == 0) return -1;
  torch::NoGradGuard no_grad;
  auto gen = at::detail::createCPUGenerator(o_.seed + 7919);  // the same draws every time
  const int64_t n = std::min<int64_t>(val_.Size(), static_cast<int64_t>(o_.batch) * o_.validation_batches);
  auto order = torch::randperm(val_.Size(), gen, torch::kLong).slice(0, 0, n);
  auto params = prior_->NamedParameters(Trained());
  auto saved = ema_->SwapInto(params);
  prior_->SetTraining(false);
  double total = 0;
  int64_t count = 0;
  for (int64_t s = 0; s < n; s += o_.batch) {
    auto idx = order.slice(0, s, std::min<int64_t>(s + o_.batch, n));
    auto loss = Loss(val_.poses.index_select(0, idx), val_.labels.index_select(0, idx), gen, false);
    total += loss.item<double>() * idx.size(0);
    count += idx.size(0);
  }
  Ema::Restore(params, saved);
  return total / std::max<int64_t>(count, 1);
}

nlohmann::json Trainer::Summary() const {
  nlohmann::json j = {{"stage", o_.controlnet ? "controlnet" : "base"},
                      {"steps", step_},
                      {"minutes", earlier_minutes_ + MinutesSince(start_)},
                      {"train_loss", loss_mean_},
                      {"val_loss", val_loss_},
                      {"val_history", val_history_},
                      {"batch", o_.batch},
                      {"lr", o_.lr},
                      {"ema_decay", o_.ema_decay},
                      {"velocity_loss", o_.velocity_loss},
                      {"max_yaw_degrees", o_.max_yaw_degrees},
                      {"seed", o_.seed},
                      {"threads", o_.threads},
                      {"device", "cpu"},
                      {"data", o_.data_info}};
  if (o_.controlnet) j["base"] = base_info_;
  return j;
}

void Trainer::Save() {
  const double total = earlier_minutes_ + MinutesSince(start_);
  nlohmann::json state = {{"controlnet", o_.controlnet}, {"step", step_},
                          {"total_minutes", total},      {"loss_mean", loss_mean_},
                          {"val_loss", val_loss_},       {"val_history", val_history_},
                          {"optimizer_steps", opt_->StepCount()}, {"ema_updates", ema_->Updates()},
                          {"base", base_info_}};
  if (!o_.checkpoint.empty()) {
    CheckpointData data;
    data.ema = ema_->State();
    data.optimizer = opt_->State();
    data.train_rng = gen_.get_state();
    data.default_rng = at::detail::getDefaultCPUGenerator().get_state();
    data.state = state;
    prior_->SetTrainingInfo(Summary());
    SaveCheckpoint(o_.checkpoint, *prior_, data);
  }
  if (!o_.out.empty()) {  // the shipped weights are the EMA weights
    auto params = prior_->NamedParameters(Trained());
    auto saved = ema_->SwapInto(params);
    prior_->SetTrainingInfo(Summary());
    prior_->Save(o_.out);
    Ema::Restore(params, saved);
  }
}

TrainResult Trainer::Run() {
  torch::set_num_threads(std::max(1, o_.threads));
  start_ = Clock::now();
  Start();
  TrainResult result;
  Clock::time_point last_save = Clock::now();
  double step_seconds = 0;
  while (true) {
    if (o_.max_steps > 0 && step_ >= o_.max_steps) {
      result.stop_reason = "reached " + std::to_string(o_.max_steps) + " steps";
      break;
    }
    if (MinutesSince(start_) >= o_.max_minutes) {
      result.stop_reason = "time budget of " + std::to_string(o_.max_minutes) + " minutes spent";
      break;
    }
    const auto t0 = Clock::now();
    prior_->SetTraining(true);
    auto idx = torch::randint(0, train_.Size(), {o_.batch}, gen_, torch::kLong);
    auto loss = Loss(train_.poses.index_select(0, idx), train_.labels.index_select(0, idx), gen_, true);
    const double value = loss.item<double>();
    opt_->ZeroGrad();
    double grad_norm = value;
    if (std::isfinite(value)) {
      loss.backward();
      grad_norm = opt_->ClipGradNorm(o_.grad_clip);
    }
    if (!std::isfinite(value) || !std::isfinite(grad_norm)) {
      result.nan_stop = true;
      result.stop_reason = "non-finite loss at step " + std::to_string(step_ + 1) +
                           "; stopped, the last good checkpoint is kept";
      break;
    }
    const double warm = o_.warmup_steps > 0 ? std::min(1.0, (step_ + 1.0) / o_.warmup_steps) : 1.0;
    opt_->Step(o_.lr * warm);
    ema_->Update(prior_->NamedParameters(Trained()));
    ++step_;
    loss_mean_ = step_ == 1 ? value : 0.98 * loss_mean_ + 0.02 * value;
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    step_seconds = step_seconds == 0 ? secs : 0.9 * step_seconds + 0.1 * secs;

    TrainProgress p;
    if (o_.validate_every > 0 && step_ % o_.validate_every == 0) {
      val_loss_ = Validate();
      val_history_.push_back({step_, val_loss_});
    }
    if (MinutesSince(last_save) >= o_.checkpoint_minutes) {
      Save();
      last_save = Clock::now();
      p.checkpointed = true;
    }
    if (o_.on_progress) {
      p.step = step_;
      p.max_steps = o_.max_steps;
      p.loss = loss_mean_;
      p.val_loss = val_loss_;
      p.minutes = MinutesSince(start_);
      p.total_minutes = earlier_minutes_ + p.minutes;
      p.step_seconds = step_seconds;
      double eta = o_.max_minutes - p.minutes;
      if (o_.max_steps > 0) eta = std::min(eta, (o_.max_steps - step_) * step_seconds / 60.0);
      p.eta_minutes = std::max(0.0, eta);
      o_.on_progress(p);
    }
  }
  if (!result.nan_stop) {
    if (step_ > 0 && (val_history_.empty() || val_history_.back()[0].get<int64_t>() != step_)) {
      val_loss_ = Validate();
      if (val_loss_ >= 0) val_history_.push_back({step_, val_loss_});
    }
    Save();
  }
  result.steps = step_;
  result.minutes = MinutesSince(start_);
  result.total_minutes = earlier_minutes_ + result.minutes;
  result.train_loss = loss_mean_;
  result.val_loss = val_loss_;
  return result;
}

}  // namespace

TrainResult TrainPrior(const TrainOptions& options, const ClipSet& train, const ClipSet& validation) {
  Trainer trainer(options, train, validation);
  return trainer.Run();
}

}  // namespace dip
