#pragma once
// A training checkpoint: the prior (weights, config, normalisation), its EMA weights,
// the AdamW moments, both random generators and the step counters, in one safetensors
// file, so a run resumes exactly where it stopped.
#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "dip/model/motion_prior.h"

namespace dip {

constexpr const char* kCheckpointFormat = "dip-train-checkpoint";
constexpr int kCheckpointVersion = 1;

struct CheckpointData {
  std::map<std::string, at::Tensor> ema;        // EMA of the trained parameters, by name
  std::map<std::string, at::Tensor> optimizer;  // AdamW state ("m.*", "v.*")
  at::Tensor train_rng;                         // state of the trainer's generator (uint8)
  at::Tensor default_rng;                       // state of torch's default generator (dropout)
  nlohmann::json state = nlohmann::json::object();  // step, minutes, losses, options, ...
};

// Writes atomically (safetensors writes a .tmp file and renames it).
void SaveCheckpoint(const std::string& path, const MotionPrior& prior, const CheckpointData& data);

// Throws std::runtime_error naming the file when it is missing, truncated, of another
// format or version, or its tensors do not match its config.
MotionPrior LoadCheckpoint(const std::string& path, CheckpointData* data);

}  // namespace dip
