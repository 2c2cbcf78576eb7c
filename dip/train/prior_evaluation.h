#pragma once
// `dip eval-prior`: unguided samples of each action against held-out clips (the
// statistics of prior_metrics.h), and the ControlNet's hint error on held-out clips.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dip/data/motion_dataset.h"
#include "dip/model/motion_prior.h"
#include "dip/train/prior_metrics.h"

namespace dip {

struct EvalOptions {
  int samples_per_action = 32;
  int steps = 100;      // respaced sampling steps
  int batch = 16;
  uint64_t seed = 0;
  int hint_clips = 32;  // held-out clips for the hint error (0: skip)
};

struct ActionEval {
  Action action = Action::kLocomotion;
  int data_clips = 0;         // held-out clips of this action
  MotionStats samples, data;
  double pelvis_height_w1 = 0;  // Wasserstein-1 distance of the pelvis heights (m)
};

struct HintEval {
  std::string pattern;  // "pelvis waypoints", "history + goal pose", "random joint"
  int clips = 0;
  double mean_error = 0;  // m, mean distance of hinted joints to their hints
  double p95_error = 0;
};

struct EvalReport {
  std::vector<ActionEval> actions;
  std::vector<HintEval> hints;
  int steps = 0;
  double seconds = 0;
};

EvalReport EvaluatePrior(const MotionPrior& prior, const ClipSet& heldout, const EvalOptions& options);

// Markdown tables with the targets of issue 3 (skating and jerk within 1.5x of the data,
// fidelity >= 90 % for actions in the data, diversity > 0, hint error < 5 cm).
std::string ReportMarkdown(const EvalReport& report);
nlohmann::json ReportJson(const EvalReport& report);

}  // namespace dip
