#pragma once
// CPU training of the motion prior (section 3.3): the base denoiser on action-labelled
// clips, or (controlnet) the ControlNet branch with the base frozen, on hints drawn from
// the clip itself. AdamW, EMA weights, validation on held-out subjects, checkpoints that
// resume exactly, a wall-clock budget, and a clean stop on a NaN loss.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "dip/data/motion_dataset.h"
#include "dip/model/model_config.h"
#include "dip/train/hint_sampler.h"

namespace dip {

struct TrainProgress {
  int64_t step = 0;           // total steps so far (resumed runs count earlier steps)
  int64_t max_steps = 0;      // 0: bounded by time only
  double loss = 0;            // running mean of the training loss
  double val_loss = -1;       // last validation loss (EMA weights), -1 before the first
  double minutes = 0;         // this run
  double total_minutes = 0;   // all runs of this training
  double eta_minutes = 0;     // until the budget (steps or minutes) is spent
  double step_seconds = 0;    // running mean time of one step
  bool checkpointed = false;  // a checkpoint was written at this step
};

struct TrainOptions {
  bool controlnet = false;      // train the ControlNet branch of base_model
  std::string base_model;       // controlnet: the trained base weights
  ModelConfig model;            // base: the architecture (a resumed run keeps its own)
  std::string out;              // weights file (EMA), written at every checkpoint
  std::string checkpoint;       // training state; resumed from when it exists
  bool resume = true;

  int batch = 64;
  double lr = 2e-4;
  double weight_decay = 0.01;
  int warmup_steps = 500;
  double ema_decay = 0.999;
  double grad_clip = 1.0;
  double velocity_loss = 0.0;   // weight of the frame-to-frame difference loss
  double max_yaw_degrees = 0.0; // yaw augmentation (0: off)
  HintSamplerOptions hints;

  double max_minutes = 60.0;    // wall-clock budget of this run
  int64_t max_steps = 0;        // total step limit (0: none)
  double checkpoint_minutes = 5.0;
  int64_t validate_every = 250;
  int validation_batches = 4;
  uint64_t seed = 0;
  int threads = 2;              // torch threads for this (calling) thread

  nlohmann::json data_info = nlohmann::json::object();  // stored in the training summary
  std::function<void(const TrainProgress&)> on_progress;  // after every step
};

struct TrainResult {
  int64_t steps = 0;
  double minutes = 0;        // this run
  double total_minutes = 0;  // all runs
  double train_loss = 0;
  double val_loss = -1;
  bool nan_stop = false;     // stopped on a non-finite loss; last good checkpoint kept
  std::string stop_reason;
};

// Trains on `train` and validates on `validation` (may be empty). Throws
// std::runtime_error for unusable inputs (no clips, a bad base model or checkpoint).
TrainResult TrainPrior(const TrainOptions& options, const ClipSet& train, const ClipSet& validation);

}  // namespace dip
