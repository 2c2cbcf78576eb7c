#pragma once
// The prepared motion dataset (dip prepare-data writes it into assets/data/): retargeted
// trials at 40 fps, cut on load into canonical 160-frame clips with a 20-frame stride.
#include <ATen/core/Tensor.h>

#include <string>
#include <vector>

#include "dip/motion/action.h"

namespace dip {

enum class Split { kTrain, kValidation, kAll };

struct ClipOptions {
  Split split = Split::kTrain;
  int frames = 160;        // S
  int stride = 20;         // frames between clip starts
  bool mirror = false;     // add the left/right mirror image of every clip
  std::vector<double> speeds = {1.0};  // time-scale factors (e.g. 0.9, 1.0, 1.1) applied before cutting
};

struct ClipSet {
  at::Tensor poses;    // [N, S, 69] canonical pose records (float32)
  at::Tensor labels;   // [N] int64, static_cast<int>(Action)
  std::vector<std::string> trials;    // source trial of each clip, e.g. "cmu/16_15"
  std::vector<std::string> subjects;  // subject of each clip (the split is by subject)
  int64_t Size() const { return poses.defined() ? poses.size(0) : 0; }
};

// Loads every dataset file under `dataset_dir` (assets/data by default) and cuts clips.
// Throws std::runtime_error naming the file for a missing, truncated or wrong-version file.
ClipSet LoadClips(const std::string& dataset_dir, const ClipOptions& options);

// assets/data under the shipped assets directory (DIP_ASSETS overrides the build default).
std::string DefaultDatasetDir();
std::string AssetDir();

}  // namespace dip
